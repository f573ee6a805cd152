"""The optional compiled core: which kernels are in use, and how a module gets its kernel.

armkit's few hot loops also exist as compiled kernels, one submodule each of the extension
module ``armkit._core`` (sources in ``native/``, listed in ``native/core.cpp``, built by
``CMakeLists.txt`` when a C and C++ compiler are there). Each Python module that has a kernel
keeps its Python path, which is what runs without a compiler and what the tests compare the
kernel with. ``ARMKIT_NO_NATIVE=1`` in the environment makes armkit run the Python paths even
where the core is built (read at import).

An editable install (``pip install -e .``) builds the core once; when a file of ``native/``
changes afterwards, importing armkit raises :class:`~armkit.errors.NativeBuildError`, which says
what to run, instead of running a kernel older than its source.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from types import ModuleType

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
    """The files of ``native`` that differ from those ``core`` was built from (or are new)."""
    built: dict[str, str] = dict(core.sources)
    now = {f"native/{p.name}": p for p in native.iterdir() if p.is_file()}
    changed = [name for name in sorted(set(built) - set(now))]
    for name, path in sorted(now.items()):
        if built.get(name) != hashlib.sha256(path.read_bytes()).hexdigest():
            changed.append(name)
    return changed


def _load() -> ModuleType | None:
    if _DISABLED:
        return None
    try:
        from . import _core  # type: ignore[attr-defined]
    except ImportError:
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


def kernel(name: str) -> ModuleType | None:
    """The compiled kernel ``name`` (a submodule of ``armkit._core``), or None when not in use."""
    return None if _DISABLED or _CORE is None else getattr(_CORE, name)


def c_float64(x: np.ndarray) -> np.ndarray:
    """``x`` as the C-contiguous float64 array the kernels read (itself when it already is)."""
    return x if x.flags.c_contiguous and x.dtype == np.float64 else np.ascontiguousarray(x, float)


def compiled() -> tuple[str, ...]:
    """The kernels armkit uses in this process (none without the core or with ARMKIT_NO_NATIVE)."""
    if _DISABLED or _CORE is None:
        return ()
    return tuple(name for name, v in vars(_CORE).items() if isinstance(v, ModuleType))
