"""Many independent requests on an existing engine: this process, a process pool, or Dask.

The execution layer under every batch call (``Robot.fk_batch``, ``Robot.ik_batch``,
``ik_batch``, reachability maps): it knows chunks, not robots. Each chunk function lives
beside its domain (FK in :mod:`armkit.kinematics.forward`, IK in :mod:`armkit.ik.path`,
reachability in :mod:`armkit.workspace.backends`).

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
raised as it is. Workers rebuild the robot from its URDF text once per worker process
(:func:`armkit.models.model.worker_model`), not once per chunk. No scheduler, queue or server
is written here; Dask is an optional extra (``pip install armkit[distributed]``), imported only
when that back end is asked for.
"""

from __future__ import annotations

import os
import sys
import threading
import time
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from .errors import ArmkitError, InvalidInput, NotSupported, SolverError

BACKENDS = ("serial", "processes", "dask")
#: Requests per chunk: at least, at most.
CHUNK_MIN, CHUNK_MAX = 1_000, 100_000

#: Dask settings of the LocalClusters armkit makes itself. A worker's event loop wakes for
#: its tick, its statistical profiler and its monitors; each wake-up takes the GIL from the
#: solve running beside it, which slows a Python-heavy IK chunk (benchmarks/RESULTS.md).
#: Without a dashboard nobody reads what they measure.
QUIET_WORKERS = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "2s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "2s",
}


class Progress:
    """A one-line progress bar on stderr (no dependency)."""

    def __init__(self, total: int, enabled: bool, label: str = "IK"):
        self.total, self.enabled, self.label, self.done = total, enabled, label, 0
        self.t0 = time.perf_counter()
        self.last = -1

    def update(self, k: int = 1) -> None:
        if not self.enabled:
            return
        self.done += k
        pct = int(100 * self.done / self.total)
        if pct != self.last:
            self.last = pct
            bar = "#" * (pct // 4)
            rate = self.done / max(time.perf_counter() - self.t0, 1e-9)
            sys.stderr.write(
                f"\r{self.label} {self.done}/{self.total} [{bar:<25}] {pct:3d}% {rate:.0f}/s"
            )
            sys.stderr.flush()
        if self.done >= self.total:
            sys.stderr.write("\n")


@contextmanager
def main_without_phantom_file() -> Iterator[None]:
    """Hide ``__main__.__file__`` while workers spawn when it names no file (``python - <``).

    A spawned worker re-runs the parent's ``__main__`` from ``__main__.__file__``; for a script
    read on standard input that is ``"<stdin>"``, which cannot be read, and every worker dies.
    The workers need nothing from ``__main__`` (their functions live in armkit), and without a
    ``__file__`` spawn does not try, as in an interactive session. Restored on exit.
    """
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    phantom = (
        isinstance(path, str)
        and getattr(main, "__spec__", None) is None
        and not (os.path.isfile(path))
    )
    if not phantom:
        yield
        return
    del main.__file__  # type: ignore[union-attr]
    try:
        yield
    finally:
        main.__file__ = path  # type: ignore[union-attr]


def resolve_backend(backend: str | None, client: Any, workers: int | None) -> str:
    """The back end a batch call runs on, from its ``backend``, ``client`` and ``workers``.

    ``workers`` means the same in every batch call: None, the back end's default (this
    process when no back end is named, one worker per core for ``"processes"`` and
    ``"dask"``); 0, this process; N >= 1, N worker processes (``"processes"`` when no back end
    is named). Without ``backend``: ``"dask"`` with a ``client``, ``"processes"`` with
    ``workers >= 1``, else ``"serial"``.

    Raises:
        InvalidInput: ``workers`` is not None or an integer in [0, 1024], or contradicts the back
            end (``workers=0`` with workers to start, ``workers >= 1`` with ``"serial"``).
    """
    if workers is not None and (
        not isinstance(workers, int) or isinstance(workers, bool) or not 0 <= workers <= 1024
    ):
        raise InvalidInput(
            f"workers must be None (the default), 0 (this process) or a number of worker "
            f"processes up to 1024, got {workers!r:.80}"
        )
    if backend is None:
        return "dask" if client is not None else "processes" if workers else "serial"
    if workers == 0 and backend != "serial":
        raise InvalidInput(f"workers=0 runs in this process; backend={backend!r} starts workers")
    if workers and backend == "serial":
        raise InvalidInput(f"workers={workers} needs a back end with workers, not 'serial'")
    return backend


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
    backend = resolve_backend(backend, client, workers)
    n_workers = workers or os.cpu_count() or 1
    step = chunk_size(len(items), n_workers if backend != "serial" else 1, size)
    step = -(-step // align) * align
    chunks = [items[k : k + step] for k in range(0, len(items), step)]
    starts = [k * step for k in range(len(chunks))]
    bar = Progress(len(items), progress, label)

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

    out: list[Any] = [None] * len(chunks)
    try:
        with ProcessPoolExecutor(
            min(workers, len(chunks)), mp_context=mp.get_context("spawn"), initializer=watch_parent
        ) as pool:
            with main_without_phantom_file():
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
    own: Any = None  # the client this call made, if any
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
            made = own.cluster  # the LocalCluster made above
            own.close()
            made.close()
