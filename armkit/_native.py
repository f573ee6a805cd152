"""The optional C kernels: which are compiled, and how a module gets its kernel or None.

A few inner loops exist in C beside the Python module they speed up (the build compiles them
when a C compiler is there; see ``hatch_build.py``). Each such module keeps its Python loop,
which is the reference the tests compare the kernel with and the fallback when the kernel is
missing. ``ARMKIT_NO_NATIVE=1`` in the environment makes armkit use the Python loops even
where the kernels are compiled (read at import).
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

import numpy as np

#: Importable names of the kernels (the build's list, ``hatch_build.KERNELS``).
KERNELS = (
    "armkit.navigation._gridsearch",
    "armkit.ik._closedform",
    "armkit.collision._spheres",
    "armkit.ik._bank",
    "armkit.ik._cholesky",
)

_DISABLED = bool(os.environ.get("ARMKIT_NO_NATIVE"))


def kernel(name: str) -> ModuleType | None:
    """The compiled module ``name`` (one of ``KERNELS``), or None when it is not available."""
    if _DISABLED:
        return None
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


def c_float64(x: np.ndarray) -> np.ndarray:
    """``x`` as the C-contiguous float64 array the kernels read (itself when it already is)."""
    return x if x.flags.c_contiguous and x.dtype == np.float64 else np.ascontiguousarray(x, float)


def compiled() -> dict[str, bool]:
    """Each kernel's name and whether armkit uses its compiled version in this process."""
    return {name: kernel(name) is not None for name in KERNELS}
