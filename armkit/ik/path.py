"""Many IK requests: independent targets (``ik_batch``) and a path of poses (``ik_path``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._parallel import Progress, resolve_backend, run_chunks
from .._validation import as_array, as_scalar, as_seed
from ..errors import InvalidInput
from ..models.model import KinematicModel, as_model, worker_model
from ..spatial import SE3
from .analytic import closed_form_solver
from .numerical import solve_ik
from .path_result import IKPathResult
from .result import IKResult


def as_targets(poses: object, name: str) -> list[SE3]:
    """A non-empty sequence of SE3 poses, as a list.

    Raises:
        InvalidInput: A single SE3, not a sequence, empty, or an element that is not an SE3.
    """
    if isinstance(poses, SE3):
        raise InvalidInput(f"{name} must be a sequence of SE3 poses, got a single SE3")
    try:
        seq = list(poses)  # type: ignore[call-overload]
    except TypeError as e:
        raise InvalidInput(f"{name} must be a sequence of SE3 poses") from e
    if not seq:
        raise InvalidInput(f"{name} is empty")
    for k, T in enumerate(seq):
        if not isinstance(T, SE3):
            raise InvalidInput(f"{name}[{k}] must be an SE3, got {type(T).__name__}")
    return seq


def ik_batch(
    km: KinematicModel,
    targets: Sequence[SE3],
    q0: ArrayLike | None = None,
    *,
    backend: str | None = None,
    client: Any = None,
    chunk_size: int | None = None,
    workers: int | None = None,
    progress: bool = False,
    **kwargs: Any,
) -> list[IKResult]:
    """Solve many independent targets; the same options as :func:`solve_ik`.

    Each target is solved as :func:`solve_ik` would (closed form first where the model has
    one), target k with seed ``rng + k`` (``rng`` a seed, or a Generator that one seed is
    drawn from), so the results do not depend on
    where they are computed.

    Args:
        km: The model.
        targets: SE3 targets.
        q0: One (nq,) start for all, an (N, nq) array (one per target), or None.
        backend: ``"serial"`` (this process), ``"processes"`` (a pool of ``workers``
            processes) or ``"dask"`` (``client``, else the current one, else a
            ``LocalCluster`` closed afterwards); None: chosen by ``client`` and ``workers``
            (:func:`armkit._parallel.resolve_backend`, the rule of every batch call).
        client: A ``dask.distributed.Client``.
        chunk_size: Targets per chunk sent to a worker (default: 1,000 to 100,000; a plain
            pool of ``workers``, about 20 chunks per worker).
        workers: None, the back end's default (this process without ``backend``, one per
            core with one); 0, this process; N, N worker processes. Each worker rebuilds the
            model from its URDF; results come back in order.
        progress: Print a progress bar on stderr.
        **kwargs: Passed to :func:`solve_ik` (``rng`` seeds each target as ``rng + k`` when it
            is an int).

    Returns:
        One :class:`IKResult` per target, in order.

    Raises:
        InvalidInput: Bad targets, q0, options or back end (the message says which and what
            is allowed).
        NotSupported: ``backend="dask"`` without dask installed.
        SolverError: The workers could not start or died (e.g. a script without an
            ``if __name__ == "__main__":`` guard), or a chunk failed twice (its indices named);
            the call never hangs.
    """
    km = as_model(km)
    where = resolve_backend(backend, client, workers)
    if kwargs.get("analytic", True) is True:  # the solver once, shipped with each chunk
        kwargs["analytic"] = closed_form_solver(km) or False
    options, jobs = batch_jobs(km, targets, q0, kwargs)
    if backend is None and client is None and chunk_size is None:
        if not workers:  # this process, no chunks
            bar = Progress(len(jobs), progress)
            out = []
            for T, s, seed in jobs:
                out.append(solve_ik(km, SE3._trusted(T), s, **options, rng=seed))
                bar.update()
            return out
        chunk_size = max(1, len(jobs) // (workers * 20))  # a plain pool
    return run_chunks(
        ik_chunk,
        ik_rows(jobs, km.nq),
        {"model": km.init_args(), "options": options},
        backend=where,
        client=client,
        workers=workers,
        size=chunk_size,
        progress=progress,
        label="IK",
    )


def batch_jobs(
    km: KinematicModel, targets: Sequence[SE3], q0: object, kwargs: dict[str, Any]
) -> tuple[dict[str, Any], list[tuple[np.ndarray, Any, int]]]:
    """The options every target shares, and ``(T as a 4x4 array, q0 or None, seed)`` each.

    ``rng`` is a seed, None (0) or a Generator (one seed drawn from it): target k is solved
    with seed ``rng + k``, so
    the results do not depend on how the batch is split or where it runs. The shared options
    (the closed-form solver among them) are kept apart so that a back end ships them once
    per chunk, not once per target.

    Raises:
        InvalidInput: Bad targets, q0 or rng.
    """
    Ts = as_targets(targets, "targets")
    n = len(Ts)
    if q0 is None:
        starts: list[Any] = [None] * n
    else:
        arr = as_array(q0, "q0")
        if arr.ndim == 1:
            starts = [km.check_q(arr, "q0")] * n
        elif arr.shape == (n, km.nq):
            starts = [km.check_q(a, f"q0[{k}]") for k, a in enumerate(arr)]
        else:
            raise InvalidInput(f"q0 must be ({km.nq},) or ({n}, {km.nq}), got shape {arr.shape}")
    opts = dict(kwargs)
    base = as_seed(opts.pop("rng", None))
    return opts, [
        (T.as_matrix(), s, base + k) for k, (T, s) in enumerate(zip(Ts, starts, strict=True))
    ]


def ik_path(
    km: KinematicModel,
    poses: Sequence[SE3],
    q0: ArrayLike,
    *,
    jump_threshold: float = 0.5,
    **kwargs: Any,
) -> IKPathResult:
    """IK along a path of poses, each solve warm-started from the previous solution.

    The warm start keeps consecutive solutions on one IK branch. Each pose is first solved from
    the previous solution alone (no restarts); only if that fails are restarts allowed, and a
    change of more than ``jump_threshold`` in any joint between consecutive solutions is
    reported in ``jumps``.

    Args:
        km: The model.
        poses: The SE3 poses, in order.
        q0: (nq,) configuration to start from (near the first pose).
        jump_threshold: Largest joint change between consecutive poses not reported [rad or m].
        **kwargs: Passed to :func:`solve_ik`.

    Raises:
        InvalidInput: Bad ``km``, ``poses``, ``q0`` or ``jump_threshold`` (the message says which,
            and what is allowed).
    """
    km = as_model(km)
    Ts = as_targets(poses, "poses")
    thr = as_scalar(jump_threshold, "jump_threshold")
    if thr <= 0:
        raise InvalidInput(f"jump_threshold must be > 0, got {thr}")
    q = np.array(km.check_q(q0, "q0"))
    restarts = kwargs.pop("max_restarts", 100)
    results = []
    qs = np.empty((len(Ts), km.nq))
    jumps = []
    prev = q
    for k, T in enumerate(Ts):
        res = solve_ik(km, T, prev, max_restarts=0, **kwargs)
        if not res.success and restarts > 0:
            retry = solve_ik(km, T, prev, max_restarts=restarts, **kwargs)
            if (
                retry.success
                or retry.position_error + retry.rotation_error
                < res.position_error + res.rotation_error
            ):
                res = retry
        results.append(res)
        qs[k] = res.q
        d = res.q - prev
        if km.any_continuous:
            c = km.continuous
            d[c] = (d[c] + np.pi) % (2 * np.pi) - np.pi
        if k > 0 and float(np.max(np.abs(d))) > thr:
            jumps.append(k)
        prev = res.q
    return IKPathResult(
        q=qs,
        success=np.array([r.success for r in results]),
        results=tuple(results),
        jumps=tuple(jumps),
        jump_threshold=thr,
    )


def ik_rows(jobs: Sequence[tuple[Any, Any, int]], nq: int) -> Any:
    """IK jobs ``(T 4x4, q0 or None, seed)`` packed as one float array, a row each.

    Row: the 16 entries of T, a flag (1: q0 given), q0 (nq; zeros when not), the seed. Dask
    ships one array as one buffer, but a list of small arrays one by one, with a header each.
    """
    rows = np.zeros((len(jobs), 18 + nq))
    for k, (T, q0, seed) in enumerate(jobs):
        rows[k, :16] = np.asarray(T).ravel()
        if q0 is not None:
            rows[k, 16] = 1.0
            rows[k, 17 : 17 + nq] = q0
        rows[k, -1] = seed  # exact: seeds are ints far below 2**53
    return rows


def ik_chunk(init: dict[str, Any], rows: Any) -> list:
    """Solve one chunk of IK jobs packed by :func:`ik_rows`.

    ``init["options"]`` holds the :func:`~armkit.ik.solve_ik` options every job shares (the
    closed-form solver among them), shipped once per chunk.
    """
    km = worker_model(init["model"])
    options, nq = init["options"], km.nq
    out = []
    for row in rows:
        q0 = row[17 : 17 + nq].copy() if row[16] else None
        T = SE3._trusted(row[:16].reshape(4, 4).copy())
        out.append(solve_ik(km, T, q0, **options, rng=int(row[-1])))
    return out
