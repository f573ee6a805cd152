"""The optional compiled core: which kernels are in use, and how a module gets its kernel.

armkit's few hot loops also exist as compiled kernels, one submodule each of the extension
module ``armkit._core`` (sources in ``native/``, listed in ``native/core.cpp``, built by
``CMakeLists.txt`` when a C++ compiler is there). Each Python module that has a kernel
keeps its Python path, which is what runs without a compiler and what the tests compare the
kernel with. ``ARMKIT_NO_NATIVE=1`` in the environment makes armkit run the Python paths even
where the core is built (read at import).

An editable install (``pip install -e .``) builds the core once; when a file of ``native/``
changes afterwards, importing armkit raises :class:`~armkit.errors.NativeBuildError`, which says
what to run, instead of running a kernel older than its source.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from .errors import NativeBuildError

_DISABLED = bool(os.environ.get("ARMKIT_NO_NATIVE"))


def _checkout_sources() -> Path | None:
    """``native/`` of the source tree armkit is imported from, or None in an installed wheel."""
    root = Path(__file__).resolve().parents[1]
    here = root / "native"
    if (here / "core.cpp").is_file() and (root / "CMakeLists.txt").is_file():
        return here
    return None


def stale_sources(core: ModuleType, native: Path) -> list[str]:
    """The files of ``native`` that differ from those ``core`` was built from (or are new).

    A file whose size and modification time are those of the build is unchanged; any other
    is compared by its SHA-256 (so a checkout or ``touch`` that keeps the content is not
    stale). The first test costs a stat per file; hashlib loads only when a file's time or
    size moved.
    """
    built: dict[str, tuple[str, int, int]] = dict(core.sources)
    now = {f"native/{p.name}": p for p in native.iterdir() if p.is_file()}
    changed = sorted(set(built) - set(now))
    for name, path in sorted(now.items()):
        if name not in built:
            changed.append(name)
            continue
        digest, size, mtime = built[name]
        st = path.stat()
        if st.st_size == size and int(st.st_mtime) == mtime:
            continue
        import hashlib

        if hashlib.sha256(path.read_bytes()).hexdigest() != digest:
            changed.append(name)
    return sorted(changed)


def _load() -> ModuleType | None:
    if _DISABLED:
        return None
    try:
        from . import _core
    except ModuleNotFoundError:  # not built (no compiler, or ARMKIT_NO_NATIVE at install)
        return None
    except ImportError as e:  # built but does not load: say so, and run the Python paths
        warnings.warn(
            f"armkit's compiled core does not load ({e}); armkit runs its Python paths. "
            "Reinstall armkit (pip install -v shows the build) to get the kernels back.",
            RuntimeWarning,
            stacklevel=2,
        )
        return None
    native = _checkout_sources()
    if native is not None:
        changed = stale_sources(_core, native)
        if changed:
            raise NativeBuildError(
                "armkit's compiled core is older than its sources ("
                + ", ".join(changed)
                + " changed since it was built). Rebuild it with `pip install -e .` (add "
                "`--no-build-isolation` to reuse this environment's build tools), or set "
                "ARMKIT_NO_NATIVE=1 to run armkit's Python paths instead."
            )
    return _core


_CORE = _load()


def kernel(name: str) -> Any:
    """The compiled kernel ``name`` (a submodule of ``armkit._core``), or None when not in use.

    Typed ``Any``: the compiled module has no stubs; callers test it against None.
    """
    return None if _DISABLED or _CORE is None else getattr(_CORE, name)


def c_float64(x: np.ndarray) -> np.ndarray:
    """``x`` as the C-contiguous float64 array the kernels read (itself when it already is)."""
    return x if x.flags.c_contiguous and x.dtype == np.float64 else np.ascontiguousarray(x, float)


def compiled() -> tuple[str, ...]:
    """The kernels armkit uses in this process (none without the core or with ARMKIT_NO_NATIVE)."""
    if _DISABLED or _CORE is None:
        return ()
    return tuple(name for name, v in vars(_CORE).items() if isinstance(v, ModuleType))
