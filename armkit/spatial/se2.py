"""SE2: a planar pose (x, y, θ), shared by the mobile-robot module and planar arms."""

from __future__ import annotations

import math
from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_array, as_matrix, as_points, as_scalar, as_vector
from ..errors import InvalidInput
from . import _math
from .se3 import SE3


def wrap_angle(a: float | np.ndarray) -> float | np.ndarray:
    """Wrap angle(s) [rad] into [-π, π).

    Accepts a scalar (returns a float) or an array (returns an array of the same shape).

    Raises:
        InvalidInput: NaN/inf or non-numeric input.
    """
    if isinstance(a, (int, float)) and not isinstance(a, bool):
        v = float(a)
        if not math.isfinite(v):
            raise InvalidInput(f"angle must be finite, got {v}")
        return _math.wrap(v)
    arr = np.array(as_array(a, "angle"))
    if not np.all(np.isfinite(arr)):
        raise InvalidInput("angles must be finite; got NaN/inf")
    r = np.mod(arr + math.pi, _math.TWO_PI) - math.pi
    r = np.where(r >= math.pi, r - _math.TWO_PI, r)
    r = np.where((arr >= -math.pi) & (arr < math.pi), arr, r)  # in range: unchanged, exactly
    return r if r.ndim else float(r)


class SE2:
    """A planar rigid transform / pose ``(x, y, θ)``. Immutable.

    ``θ`` is stored wrapped into [-π, π). ``T_a_b @ p_b`` maps points of frame b into frame a,
    as for SE3. Tangent vectors are ``[vx, vy, ω]`` (linear first).

    Args:
        x: Position x [m].
        y: Position y [m].
        theta: Heading [rad].
    """

    __slots__ = ("_theta", "_x", "_y")
    _x: float
    _y: float
    _theta: float

    def __init__(self, x: float = 0.0, y: float = 0.0, theta: float = 0.0):
        object.__setattr__(self, "_x", as_scalar(x, "x"))
        object.__setattr__(self, "_y", as_scalar(y, "y"))
        object.__setattr__(self, "_theta", _math.wrap(as_scalar(theta, "theta")))

    @classmethod
    def _trusted(cls, x: float, y: float, theta: float) -> SE2:
        obj = object.__new__(cls)
        object.__setattr__(obj, "_x", float(x))
        object.__setattr__(obj, "_y", float(y))
        object.__setattr__(obj, "_theta", _math.wrap(float(theta)))
        return obj

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"SE2 is immutable; cannot set {name!r}")

    def __reduce__(self):
        return (SE2, (self._x, self._y, self._theta))

    # ----------------------------------------------------------------- constructors
    @classmethod
    def identity(cls) -> SE2:
        """The identity pose (0, 0, 0)."""
        return cls._trusted(0.0, 0.0, 0.0)

    @classmethod
    def from_vector(cls, v: ArrayLike) -> SE2:
        """From a state vector ``[x, y, θ]``."""
        a = as_vector(v, 3, "pose vector [x, y, theta]")
        return cls._trusted(a[0], a[1], a[2])

    @classmethod
    def from_matrix(cls, T: ArrayLike) -> SE2:
        """From a 3x3 homogeneous matrix ``[[R, t], [0, 0, 1]]``.

        Raises:
            InvalidInput: Wrong shape, NaN, or a block that is not a rotation / bottom row not
                ``[0, 0, 1]`` (tolerance 1e-9).
        """
        M = as_matrix(T, (3, 3), "SE2 matrix")
        R = M[:2, :2]
        with np.errstate(over="ignore", invalid="ignore"):  # huge entries: refused below
            err = float(np.max(np.abs(R.T @ R - np.eye(2))))
            det = float(np.linalg.det(R))
        if not (math.isfinite(err) and math.isfinite(det)):
            err, det = math.inf, math.nan
        if err > 1e-9 or abs(det - 1.0) > 1e-9 or float(np.max(np.abs(M[2] - [0, 0, 1]))) > 1e-9:
            raise InvalidInput(
                f"not an SE2 matrix: max|RᵀR - I| = {err:.3g}, det = {det:.12g}, bottom row "
                f"{M[2].tolist()} (allowed: within 1e-9 of I, +1 and [0, 0, 1])"
            )
        return cls._trusted(M[0, 2], M[1, 2], math.atan2(R[1, 0], R[0, 0]))

    @classmethod
    def exp(cls, xi: ArrayLike) -> SE2:
        """Exponential map of ``[vx, vy, ω]``: constant-twist motion for unit time."""
        vx, vy, w = as_vector(xi, 3, "twist [vx, vy, omega]")
        if abs(w) < 1e-8:
            a = 1.0 - w * w / 6.0
            b = w / 2.0 - w**3 / 24.0
        else:
            a = math.sin(w) / w
            b = (1.0 - math.cos(w)) / w
        return cls._trusted(a * vx - b * vy, b * vx + a * vy, w)

    # ----------------------------------------------------------------- accessors
    @property
    def x(self) -> float:
        """Position x [m]."""
        return self._x

    @property
    def y(self) -> float:
        """Position y [m]."""
        return self._y

    @property
    def theta(self) -> float:
        """Heading [rad], in [-π, π)."""
        return self._theta

    @property
    def translation(self) -> np.ndarray:
        """``[x, y]`` [m]."""
        return np.array([self._x, self._y])

    def as_vector(self) -> np.ndarray:
        """``[x, y, θ]``."""
        return np.array([self._x, self._y, self._theta])

    def as_matrix(self) -> np.ndarray:
        """The 3x3 homogeneous matrix."""
        c, s = math.cos(self._theta), math.sin(self._theta)
        return np.array([[c, -s, self._x], [s, c, self._y], [0.0, 0.0, 1.0]])

    def to_se3(self):
        """The same pose in 3-D: translation ``(x, y, 0)``, rotation ``Rz(θ)``."""
        T = np.eye(4)
        c, s = math.cos(self._theta), math.sin(self._theta)
        T[:2, :2] = [[c, -s], [s, c]]
        T[0, 3], T[1, 3] = self._x, self._y
        return SE3._trusted(T)

    # ----------------------------------------------------------------- group operations
    def inverse(self) -> SE2:
        """The inverse transform."""
        c, s = math.cos(self._theta), math.sin(self._theta)
        return SE2._trusted(-(c * self._x + s * self._y), s * self._x - c * self._y, -self._theta)

    @overload
    def __matmul__(self, other: SE2) -> SE2: ...
    @overload
    def __matmul__(self, other: np.ndarray) -> np.ndarray: ...
    def __matmul__(self, other):
        """Compose with an SE2, or transform a (2,) point / an (N, 2) array of points."""
        c, s = math.cos(self._theta), math.sin(self._theta)
        if isinstance(other, SE2):
            return SE2._trusted(
                self._x + c * other._x - s * other._y,
                self._y + s * other._x + c * other._y,
                self._theta + other._theta,
            )
        pts, single = as_points(other, 2, "points")
        out = pts @ np.array([[c, s], [-s, c]]) + np.array([self._x, self._y])
        return out[0] if single else out

    def log(self) -> np.ndarray:
        """Logarithm map ``[vx, vy, ω]`` with ``SE2.exp(T.log()) == T``; ω in [-π, π)."""
        w = self._theta
        if abs(w) < 1e-8:
            a = 1.0 - w * w / 6.0
            b = w / 2.0 - w**3 / 24.0
        else:
            a = math.sin(w) / w
            b = (1.0 - math.cos(w)) / w
        det = a * a + b * b
        x, y = self._x, self._y
        return np.array([(a * x + b * y) / det, (-b * x + a * y) / det, w])

    # ----------------------------------------------------------------- comparison, display
    def isclose(self, other: SE2, atol: float = 1e-9) -> bool:
        """True if x, y agree to ``atol`` and the headings differ by at most ``atol`` (wrapped).

        Raises:
            InvalidInput: Bad ``other`` or ``atol`` (the message says which, and what is allowed).
        """
        if not isinstance(other, SE2):
            raise InvalidInput(f"other must be an SE2, got {type(other).__name__}")
        atol = as_scalar(atol, "atol")
        if atol < 0:
            raise InvalidInput(f"atol must be >= 0, got {atol}")
        return (
            abs(self._x - other._x) <= atol
            and abs(self._y - other._y) <= atol
            and abs(_math.wrap(self._theta - other._theta)) <= atol
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SE2):
            return NotImplemented
        return (self._x, self._y, self._theta) == (other._x, other._y, other._theta)

    def __hash__(self) -> int:
        return hash((self._x, self._y, self._theta))

    def __repr__(self) -> str:
        return f"SE2(x={self._x:.6g}, y={self._y:.6g}, theta={self._theta:.6g})"
