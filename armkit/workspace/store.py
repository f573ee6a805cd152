"""Map and checkpoint files: one writer per path, atomic writes, checksums, bounded reads.

A reachability map's HDF5 file (:mod:`armkit.workspace.reachability`) holds the map, the
progress of the run that computes it (its checkpoint) and a fingerprint of everything the
answer depends on. This module keeps such files honest:

* **One writer.** :class:`PathLock` holds an exclusive lock on ``<path>.lock`` (``flock`` on
  POSIX, ``msvcrt.locking`` on Windows; released by the system if the process dies), so a
  second process on the same path is refused at once, whether or not HDF5's own file
  locking is on.
* **Atomic writes.** :func:`write` writes a temporary file in the same directory, flushes
  and fsyncs it, and moves it over the old one with ``os.replace``: a kill at any moment
  leaves the old complete file or the new one, never a torn one.
* **Checksums.** Every file carries the SHA-256 of its arrays and attributes; :func:`read`
  recomputes it, so a damaged file is named as such.
* **Bounded reads.** Before an array is read, its declared size is checked against
  ``MAX_ARRAY_BYTES`` and against the bytes the file actually stores for it (deflate does
  not compress more than about 1032:1), so a small file cannot make the reader allocate
  gigabytes.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import StorageError

#: The map file format armkit writes (part of every fingerprint).
FORMAT = 2
#: The most bytes one array of a map file may declare (2 GiB).
MAX_ARRAY_BYTES = 2**31
#: Declared bytes per stored byte beyond which an array cannot be genuine (deflate's limit
#: is about 1032:1).
MAX_RATIO = 1100
_DIGEST = "sha256"


def _attr_value(v: Any) -> Any:
    """An HDF5 attribute as a plain Python value (for the checksum and the caller)."""
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray):
        return v.tolist()
    return v.item() if hasattr(v, "item") else v


def digest(arrays: dict[str, np.ndarray], attrs: dict[str, Any]) -> str:
    """SHA-256 of the arrays (name, dtype, shape, bytes) and the attributes, in name order.

    The attributes as :func:`read` returns them (plain Python values).
    """
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    plain = {k: v for k, v in attrs.items() if k != _DIGEST}
    h.update(json.dumps(plain, sort_keys=True, default=repr).encode())
    return h.hexdigest()


def _fsync_dir(directory: Path) -> None:
    if os.name != "posix":
        return
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write(path: Path, arrays: dict[str, np.ndarray], attrs: dict[str, Any]) -> None:
    """Write ``arrays`` and ``attrs`` to the HDF5 file ``path`` atomically, with a checksum.

    Raises:
        StorageError: The directory is not writable, the disk is full, or another system
            error (the message names it; the old file, if any, is left as it was).
    """
    import h5py

    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:12]}.tmp")
    try:
        with h5py.File(tmp, "w") as f:
            for name, a in arrays.items():
                f.create_dataset(name, data=a, compression="gzip", compression_opts=1)
            for k, v in attrs.items():
                f.attrs[k] = v
            stored = {k: _attr_value(v) for k, v in f.attrs.items()}  # as a reader sees them
            f.attrs[_DIGEST] = digest(arrays, stored)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    except OSError as e:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise StorageError(
            f"cannot write {str(path)!r}: {e.strerror or e} (check that the directory exists, "
            "is writable and has free space)"
        ) from e


def _check_size(path: Path, name: str, dset: Any) -> int:
    """The array's declared bytes; StorageError if over the cap or beyond what is stored."""
    declared = int(np.prod(dset.shape, dtype=np.int64)) * dset.dtype.itemsize
    if declared > MAX_ARRAY_BYTES:
        raise StorageError(
            f"{str(path)!r}: array {name!r} declares {declared:,} bytes, more than the "
            f"{MAX_ARRAY_BYTES:,} a map file may hold (armkit.workspace.store.MAX_ARRAY_BYTES); "
            "it is not a map armkit wrote"
        )
    stored = dset.id.get_storage_size()
    if declared > MAX_RATIO * max(stored, 1) and declared > 4096:
        raise StorageError(
            f"{str(path)!r}: array {name!r} declares {declared:,} bytes but the file stores "
            f"{stored:,} for it; the file is damaged or not a map armkit wrote: delete it"
        )
    return declared


def read(path: Path, names: tuple[str, ...]) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """(arrays, attrs) of the HDF5 file ``path``, every array checked against its checksum.

    Raises:
        StorageError: The file cannot be read, is not an HDF5 file, lacks an array in
            ``names``, declares arrays too large for what it stores (or more than
            ``MAX_ARRAY_BYTES`` in all), or its checksum does not match (a torn or damaged
            file); the message says to delete it.
    """
    import h5py

    try:
        with h5py.File(path, "r", locking=False) as f:
            missing = [n for n in names if n not in f or not isinstance(f[n], h5py.Dataset)]
            if missing:
                raise StorageError(
                    f"{str(path)!r} is not a reachability map armkit wrote (it has no "
                    f"{missing} arrays); delete it or pass another path"
                )
            sets = {n: d for n, d in f.items() if isinstance(d, h5py.Dataset)}
            total = sum(_check_size(path, n, d) for n, d in sets.items())
            if total > MAX_ARRAY_BYTES:
                raise StorageError(
                    f"{str(path)!r} declares {total:,} bytes of arrays, more than the "
                    f"{MAX_ARRAY_BYTES:,} a map file may hold"
                )
            arrays = {n: np.array(d) for n, d in sets.items()}
            attrs = {_attr_value(k): _attr_value(v) for k, v in f.attrs.items()}
        stored = attrs.pop(_DIGEST, None)
        intact = stored == digest(arrays, attrs)
    except StorageError:
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError, IndexError) as e:
        raise StorageError(
            f"cannot read {str(path)!r} ({type(e).__name__}: {e}); it is damaged or not an "
            "HDF5 map: delete it and compute the map again"
        ) from e
    if not intact:
        what = "has no checksum" if stored is None else "fails its checksum"
        raise StorageError(
            f"{str(path)!r} {what}: it is torn, damaged or not a map armkit wrote (format "
            f"{FORMAT}); delete it (or pass overwrite=True to reachability_map) and compute "
            "the map again"
        )
    return arrays, attrs


class PathLock:
    """An exclusive lock on ``<path>.lock`` for as long as the ``with`` block runs.

    Raises:
        StorageError: Another process holds it, or the lock file cannot be made (the
            directory does not exist or is not writable): before any work starts.
    """

    def __init__(self, path: Path):
        self.path = path.with_name(path.name + ".lock")
        self._fd: int | None = None

    def __enter__(self) -> PathLock:
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as e:
            raise StorageError(
                f"cannot create the lock file {str(self.path)!r}: {e.strerror or e} (the "
                "directory must exist and be writable)"
            ) from e
        try:
            _lock(fd)
        except OSError:
            holder = ""
            with contextlib.suppress(OSError):
                os.lseek(fd, 0, os.SEEK_SET)
                holder = os.read(fd, 32).decode(errors="replace").strip()
            os.close(fd)
            raise StorageError(
                f"another process (pid {holder or '?'}) is computing a map at "
                f"{str(self.path)[:-5]!r}; wait for it, or choose another path"
            ) from None
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, str(os.getpid()).encode())
        self._fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                _unlock(self._fd)
            os.close(self._fd)
            self._fd = None


if sys.platform == "win32":  # pragma: no cover - Windows
    import msvcrt

    def _lock(fd: int) -> None:
        os.lseek(fd, 0, os.SEEK_SET)
        msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)

    def _unlock(fd: int) -> None:
        os.lseek(fd, 0, os.SEEK_SET)
        msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)

else:
    import fcntl

    def _lock(fd: int) -> None:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)

    def _unlock(fd: int) -> None:
        fcntl.flock(fd, fcntl.LOCK_UN)


@contextlib.contextmanager
def locked(path: Path | None) -> Iterator[None]:
    """:class:`PathLock` on ``path``, or nothing when there is no path."""
    if path is None:
        yield
        return
    with PathLock(path):
        yield
