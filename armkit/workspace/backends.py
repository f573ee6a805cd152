"""Many independent requests on an existing engine: this process, a process pool, or Dask.

:func:`run_chunks` cuts the work into chunks (1,000 to 100,000 requests each, so that the
cost of shipping a chunk and rebuilding nothing is small against solving it), runs
``fn(init, chunk)`` for each chunk on the chosen back end and returns the results in order:

* ``"serial"``: in this process, one chunk after another;
* ``"processes"``: ``concurrent.futures.ProcessPoolExecutor`` (spawned workers);
* ``"dask"``: a ``dask.distributed`` client -- the one passed in, else the current one, else a
  ``LocalCluster`` sized to the machine that is closed afterwards (a client the user passed is
  never closed). Dask retries a failed chunk once (``retries=1``) and reschedules the chunks of
  a worker that dies.

A chunk that fails twice is reported with the indices of its requests
(:class:`~armkit.errors.SolverError`); an :class:`~armkit.errors.ArmkitError` (bad input) is
raised as it is. Workers rebuild the robot from its URDF text once per
worker process (:func:`worker_model`), not once per chunk. No scheduler, queue or server is
written here; Dask is an optional extra (``pip install armkit[distributed]``), imported only
when that back end is asked for.
"""

from __future__ import annotations

import hashlib
import os
import uuid
from collections.abc import Callable, Sequence
from typing import Any

from ..errors import ArmkitError, InvalidInput, NotSupported, SolverError

BACKENDS = ("serial", "processes", "dask")
#: Requests per chunk: at least, at most.
CHUNK_MIN, CHUNK_MAX = 1_000, 100_000

_MODELS: dict[str, Any] = {}  # in each worker: the models rebuilt so far, by URDF digest

#: Dask settings of the LocalClusters armkit makes itself. A worker's event loop wakes every
#: 20 ms for its tick, every 10 ms for its statistical profiler and every 0.1-0.5 s for its
#: monitors; each wake-up takes the GIL from the solve running beside it, and together they
#: cost a Python-heavy IK chunk about a quarter of its speed (benchmarks/reachability.py).
#: Without a dashboard nobody reads what they measure.
QUIET_WORKERS = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "2s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "2s",
}


def worker_model(init: dict[str, Any]) -> Any:
    """The kinematic model described by ``init`` (``KinematicModel.init_args``).

    Built once per process and reused by every chunk that process runs.
    """
    from ..models.model import KinematicModel

    key = hashlib.sha1(repr(sorted(init.items())).encode()).hexdigest()
    km = _MODELS.get(key)
    if km is None:
        km = _MODELS[key] = KinematicModel(**init)
    return km


def ik_rows(jobs: Sequence[tuple[Any, Any, int]], nq: int) -> Any:
    """IK jobs ``(T 4x4, q0 or None, seed)`` packed as one float array, a row each.

    Row: the 16 entries of T, a flag (1: q0 given), q0 (nq; zeros when not), the seed. Dask
    ships one array as one buffer, but a list of small arrays one by one, with a header each
    (measured: that cost more than the closed-form solves themselves).
    """
    import numpy as np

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
    from ..ik.numerical import solve_ik
    from ..spatial import SE3

    km = worker_model(init["model"])
    options, nq = init["options"], km.nq
    out = []
    for row in rows:
        q0 = row[17 : 17 + nq].copy() if row[16] else None
        T = SE3._trusted(row[:16].reshape(4, 4).copy())
        out.append(solve_ik(km, T, q0, **options, rng=int(row[-1])))
    return out


def reach_chunk(init: dict[str, Any], requests: Sequence[int]) -> list:
    """Reachability of one chunk of map requests: (reached, best manipulability or NaN).

    Request k is voxel i = k // N, rotation j = k % N (N rotations): the tool at
    ``rotations[j]`` at the centre of voxel i of the n^3 grid (as
    :func:`~armkit.workspace.reachability.voxel_centers`), solved with seed ``rng + k``. A
    chunk is these integers, not the poses, so it costs 8 bytes a request to ship.

    Where the robot has a closed form its answer is exact and immediate: reached if some
    solution lies inside the limits (the best manipulability among them). Otherwise the
    numerical IK decides (``options``: ``max_restarts`` bounds what an unreachable pose
    costs).
    """
    import math

    import numpy as np

    from ..ik.copies import copy_within_limits
    from ..ik.numerical import solve_ik
    from ..kinematics.measures import manipulability
    from ..spatial import SE3

    km = worker_model(init["model"])
    solver = init["analytic"]  # the robot's closed-form solver (a rebuilt model has no DH)
    rotations, options, base = init["rotations"], init["options"], int(init["rng"])
    n, res, ext = int(init["n"]), float(init["resolution"]), float(init["extent"])
    out = []
    for k in requests:
        i, j = divmod(int(k), len(rotations))
        centre = (np.array(np.unravel_index(i, (n, n, n)), dtype=float) + 0.5) * res - ext
        pose = SE3._trusted_rt(rotations[j], centre)
        if solver is not None:  # one copy per solution: the copies share their kinematics
            qs = [c for s in solver(pose) if (c := copy_within_limits(km, s.q)) is not None]
        else:
            res_ik = solve_ik(km, pose, None, **{**options, "rng": base + int(k)})
            qs = [res_ik.q] if res_ik.success else []
        best = max((float(manipulability(km, q)) for q in qs), default=math.nan)
        out.append((bool(qs), best))
    return out


def fk_chunk(init: dict[str, Any], rows: Sequence[Any]) -> list:
    """FK of one chunk of configurations (vectorised): a list of 4x4 arrays."""
    import numpy as np

    from ..kinematics import fk_batch

    km = worker_model(init["model"])
    return list(fk_batch(km, np.asarray(rows), init["frame"]))


def chunk_size(n: int, workers: int, requested: int | None = None) -> int:
    """Requests per chunk.

    ``requested``, else about four chunks per worker within [CHUNK_MIN, CHUNK_MAX] (a batch
    smaller than CHUNK_MIN is one chunk).

    Raises:
        InvalidInput: A requested size that is not a positive integer.
    """
    if requested is not None:
        if not isinstance(requested, int) or isinstance(requested, bool) or requested < 1:
            raise InvalidInput(f"chunk_size must be a positive integer, got {requested!r}")
        return requested
    return max(CHUNK_MIN, min(CHUNK_MAX, -(-n // (4 * max(1, workers)))))


def run_chunks(
    fn: Callable[[dict[str, Any], Sequence[Any]], list[Any]],
    items: Sequence[Any],
    init: dict[str, Any],
    *,
    backend: str = "serial",
    client: Any = None,
    workers: int | None = None,
    size: int | None = None,
    progress: bool = False,
    label: str = "batch",
    on_chunk: Callable[[int, list[Any]], None] | None = None,
    align: int = 1,
) -> list[Any]:
    """``fn(init, chunk)`` over chunks of ``items`` on a back end; the results in order.

    ``on_chunk(first, result)`` is called in this process as each chunk finishes, in any
    order, with the index of the chunk's first item (checkpoints). ``align``: chunk sizes
    are made a multiple of it (so that a chunk never splits a group of that many items).

    Raises:
        InvalidInput: An unknown back end, a ``fn`` that is not callable, ``items`` that are
            not a sequence, or bad ``workers``/``size``/``align``.
        NotSupported: ``backend="dask"`` without dask installed.
        SolverError: A chunk failed twice (its request indices are in the message), or the
            worker processes could not start.
    """
    if not callable(fn):
        raise InvalidInput(f"fn must be a function fn(init, chunk), got {type(fn).__name__}")
    if (
        not hasattr(items, "__len__")
        or not hasattr(items, "__getitem__")
        or isinstance(items, (str, bytes, dict))
    ):
        raise InvalidInput(f"items must be a sequence (list or array), got {type(items).__name__}")
    if not isinstance(align, int) or isinstance(align, bool) or not 1 <= align <= 10**9:
        raise InvalidInput(f"align must be a positive integer, got {align!r:.80}")
    if on_chunk is not None and not callable(on_chunk):
        raise InvalidInput(f"on_chunk must be a function or None, got {type(on_chunk).__name__}")
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise InvalidInput(f"backend must be one of {BACKENDS}, got {backend!r:.80}")
    if client is not None and backend != "dask":
        raise InvalidInput("client= is a Dask client: use it with backend='dask'")
    if workers is not None and (
        not isinstance(workers, int) or isinstance(workers, bool) or not 1 <= workers <= 1024
    ):
        raise InvalidInput(f"workers must be an integer in [1, 1024], got {workers!r}")
    n_workers = workers or os.cpu_count() or 1
    step = chunk_size(len(items), n_workers if backend != "serial" else 1, size)
    step = -(-step // align) * align
    chunks = [items[k : k + step] for k in range(0, len(items), step)]
    starts = [k * step for k in range(len(chunks))]
    from ..ik.path import _Progress

    bar = _Progress(len(items), progress, label)

    def done(k: int, result: list[Any]) -> None:
        if on_chunk is not None:
            on_chunk(starts[k], result)

    if backend == "serial":
        out = []
        for k, c in enumerate(chunks):
            try:
                out.append(fn(init, c))
            except ArmkitError:
                raise  # bad input, said as such
            except Exception:  # as the other back ends: once more, then reported
                try:
                    out.append(fn(init, c))
                except Exception as again:
                    raise _failed(k, starts, chunks, again) from again
            done(k, out[-1])
            bar.update(len(c))
    elif backend == "processes":
        out = _processes(fn, chunks, starts, init, n_workers, bar, done)
    else:
        out = _dask(fn, chunks, starts, init, client, workers, bar, label, done)
    return [r for part in out for r in part]


def _failed(k: int, starts: list[int], chunks: list, error: BaseException) -> SolverError:
    a, b = starts[k], starts[k] + len(chunks[k]) - 1
    return SolverError(
        f"chunk {k} (requests {a}..{b}) failed twice: {type(error).__name__}: {error}",
        solver="run_chunks",
        details={"chunk": k, "indices": (a, b), "error": repr(error)},
    )


def watch_parent() -> None:
    """In a worker process: end it as soon as the process that started it ends.

    A worker blocked in a long chunk would otherwise outlive a parent killed by ``kill -9``
    (an orphan, computing for nobody). A daemon thread waits on the parent's sentinel
    (``multiprocessing.parent_process``), which the system closes however the parent ends.
    """
    import multiprocessing as mp
    import threading

    parent = mp.parent_process()
    if parent is None:
        return

    def watch() -> None:
        parent.join()
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="armkit-parent-watch").start()


def _processes(fn, chunks, starts, init, workers, bar, done) -> list:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from ..ik.path import _main_without_phantom_file

    out: list[Any] = [None] * len(chunks)
    try:
        with ProcessPoolExecutor(
            min(workers, len(chunks)), mp_context=mp.get_context("spawn"), initializer=watch_parent
        ) as pool:
            with _main_without_phantom_file():
                futures = [pool.submit(fn, init, c) for c in chunks]
            for k, fut in enumerate(futures):
                try:
                    out[k] = fut.result()
                except (BrokenProcessPool, ArmkitError):
                    raise  # a dead pool, or bad input said as such
                except Exception:  # a failing chunk is tried once more
                    try:
                        out[k] = pool.submit(fn, init, chunks[k]).result()
                    except BrokenProcessPool:
                        raise
                    except Exception as again:
                        raise _failed(k, starts, chunks, again) from again
                done(k, out[k])
                bar.update(len(chunks[k]))
    except BrokenProcessPool as e:
        raise SolverError(
            "the worker processes died before finishing (a script that starts worker "
            "processes, backend='processes' or workers=N, must do so under "
            '`if __name__ == "__main__":`, since spawned workers import the script again); '
            "use backend='serial' (or workers=0) to run in this process",
            solver="run_chunks",
            details=e,
        ) from e
    return out


def _dask(fn, chunks, starts, init, client, workers, bar, label, done) -> list:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError as e:
        raise NotSupported(
            "backend='dask' needs dask.distributed: pip install 'armkit[distributed]'"
        ) from e
    own = None
    if client is None:
        try:
            from distributed import get_client

            client = get_client()
        except ValueError:  # no client in this process: a LocalCluster for this call
            import dask

            n = workers or os.cpu_count() or 1
            with dask.config.set(QUIET_WORKERS):
                cluster = LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None
                )
            client = own = Client(cluster)
    elif not isinstance(client, Client):
        raise InvalidInput(f"client must be a dask.distributed Client, got {type(client).__name__}")
    try:
        tag = f"armkit-{label}-{uuid.uuid4().hex[:8]}"
        futures = client.map(
            fn,
            [init] * len(chunks),
            chunks,
            key=[f"{tag}-{k}" for k in range(len(chunks))],
            retries=1,
            pure=False,
        )
        index = {f.key: k for k, f in enumerate(futures)}
        out: list[Any] = [None] * len(chunks)
        for fut in as_completed(futures, loop=client.loop):
            k = index[fut.key]
            try:
                out[k] = fut.result()
            except Exception as e:
                for f in futures:
                    f.cancel()
                if isinstance(e, ArmkitError):
                    raise  # bad input, said as such
                raise _failed(k, starts, chunks, e) from e
            done(k, out[k])
            bar.update(len(chunks[k]))
        return out
    finally:
        if own is not None:
            cluster = own.cluster
            own.close()
            cluster.close()
