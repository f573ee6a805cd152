"""Coerce user input to float arrays of a known shape, or raise :class:`InvalidInput`.

Every public entry point validates through these helpers, so error messages look alike
everywhere: they name the argument, say what shape/value was expected and what was received.
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Sequence

import numpy as np

from .errors import InvalidInput


def _describe(x: object) -> str:
    if isinstance(x, np.ndarray):
        return f"array of shape {x.shape} and dtype {x.dtype}"
    return f"{type(x).__name__} {x!r}"[:200]


_REAL_KINDS = frozenset("biuf")  # bool, signed and unsigned integers, floats
_ComplexWarning = getattr(getattr(np, "exceptions", np), "ComplexWarning", Warning)


def as_array(x: object, name: str) -> np.ndarray:
    """Return ``x`` as a float64 array, raising :class:`InvalidInput` if it is not real numbers.

    Accepted: real numbers and (nested sequences or arrays of) bools, integers and floats;
    ``True``/``False`` count as 1 and 0, as in Python. Refused: strings and bytes (even
    ``"1.5"``, which NumPy would parse), complex numbers (NumPy would drop the imaginary part
    with only a warning), None, dicts and other objects, ragged nesting.

    Raises:
        InvalidInput: Not an array of real numbers (strings, objects, complex values).
    """
    if isinstance(x, (str, bytes, bytearray)):
        raise InvalidInput(f"{name} must be numeric (real numbers), got {_describe(x)}")
    try:
        arr = x if type(x) is np.ndarray else np.asarray(x)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"{name} must be numeric (real numbers), got {_describe(x)}") from e
    kind = arr.dtype.kind
    if kind == "f" and arr.dtype.itemsize == 8:
        return arr
    if kind in _REAL_KINDS:
        return arr.astype(float)
    if kind == "O" and all(
        isinstance(v, numbers.Real) and not isinstance(v, np.ndarray) for v in arr.flat
    ):  # e.g. a list mixing ints, floats and Fractions
        with warnings.catch_warnings():
            warnings.simplefilter("error", _ComplexWarning)
            try:
                return arr.astype(float)
            except (TypeError, ValueError, OverflowError, _ComplexWarning) as e:
                raise InvalidInput(
                    f"{name} must be numeric (real numbers), got {_describe(x)}"
                ) from e
    what = "complex numbers" if kind == "c" else _describe(x)
    raise InvalidInput(f"{name} must be numeric (real numbers), got {what}")


_SMALL = 32


def check_finite(arr: np.ndarray, name: str) -> np.ndarray:
    """Raise :class:`InvalidInput` if ``arr`` holds NaN or infinity.

    Raises:
        InvalidInput: An entry is NaN or infinite.
    """
    small = arr.size <= _SMALL  # math.isfinite over a few floats is ~8x faster than the ufunc
    if not (all(map(math.isfinite, arr.ravel().tolist())) if small else np.isfinite(arr).all()):
        bad = np.argwhere(~np.isfinite(arr))
        where = ", ".join(str(tuple(int(i) for i in b)) for b in bad[:5])
        raise InvalidInput(f"{name} must be finite; it has NaN/inf at index {where}")
    return arr


def as_scalar(x: object, name: str) -> float:
    """Return a finite Python float, raising :class:`InvalidInput` otherwise.

    Raises:
        InvalidInput: Not a real number (bools refused), or not finite.
    """
    if type(x) is float or type(x) is int:
        v = float(x)
    elif isinstance(x, numbers.Real) and not isinstance(x, bool):
        v = float(x)
    else:
        arr = as_array(x, name)
        if arr.size != 1 or arr.ndim > 1:
            raise InvalidInput(f"{name} must be a scalar, got {_describe(x)}")
        v = float(arr.reshape(()))
    if not math.isfinite(v):
        raise InvalidInput(f"{name} must be finite, got {v}")
    return v


def as_limit(x: object, name: str) -> float:
    """A positive limit: a number > 0, or ``math.inf`` for none.

    Raises:
        InvalidInput: Not a number, NaN, or not > 0.
    """
    if type(x) is float and x == math.inf:
        return x
    arr = as_array(x, name)
    if arr.ndim != 0 or not (float(arr) > 0.0):  # NaN fails the comparison
        raise InvalidInput(f"{name} must be a number > 0 (inf for no limit), got {_describe(x)}")
    return float(arr)


def as_vector(x: object, dim: int | None, name: str, *, finite: bool = True) -> np.ndarray:
    """Return ``x`` as a (dim,) float array (a copy), or raise :class:`InvalidInput`.

    Args:
        x: Array-like input.
        dim: Required length, or None for any length.
        name: Argument name used in error messages.
        finite: Also reject NaN/inf.

    Raises:
        InvalidInput: Bad ``x``, ``dim``, ``name`` or ``finite`` (the message says which, and what
            is allowed).
    """
    arr = as_array(x, name)
    if arr.ndim != 1 or (dim is not None and arr.shape[0] != dim):
        want = f"({dim},)" if dim is not None else "a 1-D array"
        raise InvalidInput(f"{name} must have shape {want}, got {_describe(x)}")
    if finite:
        check_finite(arr, name)
    return arr.copy() if arr is x else arr


def as_matrix(
    x: object, shape: Sequence[int | None], name: str, *, finite: bool = True
) -> np.ndarray:
    """Return ``x`` as a float array of the given shape (None = any size on that axis).

    Raises:
        InvalidInput: Bad ``x``, ``shape``, ``name`` or ``finite`` (the message says which, and what
            is allowed).
    """
    arr = as_array(x, name)
    if arr.ndim != len(shape) or any(
        s is not None and a != s for a, s in zip(arr.shape, shape, strict=True)
    ):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise InvalidInput(f"{name} must have shape {want}, got {_describe(x)}")
    if finite:
        check_finite(arr, name)
    return arr


def as_points(x: object, dim: int, name: str) -> tuple[np.ndarray, bool]:
    """Return (points as (N, dim), was_single) for a (dim,) point or an (N, dim) array.

    Raises:
        InvalidInput: Bad ``x``, ``dim`` or ``name`` (the message says which, and what is allowed).
    """
    arr = as_array(x, name)
    if arr.ndim == 1 and arr.shape[0] == dim:
        check_finite(arr, name)
        return arr[None, :], True
    if arr.ndim == 2 and arr.shape[1] == dim:
        check_finite(arr, name)
        return arr, False
    raise InvalidInput(
        f"{name} must be a ({dim},) point or an (N, {dim}) array, got {_describe(x)}"
    )


def as_count(x: object, name: str, most: int = 10_000) -> int:
    """An integer in ``[1, most]`` (a number of samples, candidates, steps).

    Raises:
        InvalidInput: Not an integer (bool excluded), or outside the range.
    """
    if not isinstance(x, (int, np.integer)) or isinstance(x, bool) or not 1 <= x <= most:
        raise InvalidInput(f"{name} must be an integer in [1, {most}], got {x!r:.80}")
    return int(x)


def check_choice(value: object, allowed: Sequence[str], name: str) -> str:
    """Return ``value`` if it is one of ``allowed`` strings, else raise :class:`InvalidInput`.

    Raises:
        InvalidInput: ``value`` is not one of ``allowed``.
    """
    if not isinstance(value, str) or value not in allowed:
        raise InvalidInput(f"{name} must be one of {list(allowed)}, got {value!r}")
    return value


def as_rng(rng: object) -> np.random.Generator:
    """A numpy Generator from a seed (int), a Generator (used as is) or None (seed 0).

    armkit never touches NumPy's global random state; None gives reproducible results.

    Raises:
        InvalidInput: Anything else.
    """
    if rng is None:
        return np.random.default_rng(0)
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_)):
        if rng < 0:
            raise InvalidInput(f"rng seed must be an integer >= 0, got {rng}")
        return np.random.default_rng(int(rng))
    raise InvalidInput(
        f"rng must be a seed (int), a numpy Generator or None, got {type(rng).__name__}"
    )


def as_seed(rng: object, name: str = "rng", default: int = 0) -> int:
    """An int seed >= 0, for work split into seeded parts; ``rng`` as every call takes it.

    Batches and maps seed part k with ``seed + k``: an int seed is used as is, None gives
    ``default`` (0, as :func:`as_rng`), and a Generator gives one seed drawn from it (so equal
    Generators give equal batches).

    Raises:
        InvalidInput: Not an int, a Generator or None (bools are refused), or negative.
    """
    if rng is None:
        return default
    if isinstance(rng, np.random.Generator):
        return int(rng.integers(0, 2**31 - 1))
    if not isinstance(rng, (int, np.integer)) or isinstance(rng, (bool, np.bool_)):
        raise InvalidInput(
            f"{name} must be an int seed (part k of the work uses seed + k), a numpy Generator "
            f"(one seed is drawn from it) or None (seed 0), got {rng!r:.80}"
        )
    if rng < 0:
        raise InvalidInput(f"{name} seed must be an integer >= 0, got {rng}")
    return int(rng)
