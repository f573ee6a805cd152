"""SO3: a 3-D rotation as a small immutable value."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, overload

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_array, as_matrix, as_points, as_scalar, as_vector, check_finite
from ..errors import InvalidInput
from . import _math

if TYPE_CHECKING:
    from .se3 import SE3

#: Largest accepted ``max|RᵀR - I|`` and ``|det R - 1|`` for a matrix to count as a rotation.
ORTHONORMAL_TOL = 1e-9
#: With ``normalize=True``, inputs up to this far from orthonormal are projected onto SO(3).
NORMALIZE_TOL = 1e-2
#: Largest accepted ``| |q| - 1 |`` for a quaternion without ``normalize=True``.
QUATERNION_TOL = 1e-9

_PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
_CARDAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
#: The 12 Euler sequences; uppercase is intrinsic, lowercase extrinsic (as in scipy).
EULER_SEQUENCES = _PROPER + _CARDAN


def _check_rotation(R: np.ndarray, name: str, normalize: bool) -> np.ndarray:
    """Validate (and optionally project) a 3x3 rotation matrix; returns a fresh array."""
    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: inf errors, refused
        err_orth = float(np.max(np.abs(R.T @ R - np.eye(3))))
        det = float(np.linalg.det(R))
    if not (math.isfinite(err_orth) and math.isfinite(det)):
        err_orth, det = math.inf, math.nan
    if err_orth <= ORTHONORMAL_TOL and abs(det - 1.0) <= ORTHONORMAL_TOL:
        return np.array(R, dtype=float)
    if normalize:
        if err_orth <= NORMALIZE_TOL and det > 0.0:
            U, _, Vt = np.linalg.svd(R)
            Rn = U @ Vt
            if np.linalg.det(Rn) < 0.0:  # cannot happen for det > 0 near-orthonormal; guard anyway
                U[:, -1] *= -1.0
                Rn = U @ Vt
            return Rn
        raise InvalidInput(
            f"{name} is too far from a rotation to normalize: max|RᵀR - I| = {err_orth:.3g}, "
            f"det = {det:.6g}; normalize=True repairs max|RᵀR - I| <= {NORMALIZE_TOL:g} "
            "with det > 0"
        )
    raise InvalidInput(
        f"{name} is not a rotation matrix: max|RᵀR - I| = {err_orth:.3g}, det = {det:.12g} "
        f"(allowed: both within {ORTHONORMAL_TOL:g} of I and +1; pass normalize=True to repair "
        f"small drift)"
    )


def _parse_seq(seq: object) -> tuple[str, bool]:
    """Return (intrinsic lowercase axis sequence, was_extrinsic)."""
    if (
        not isinstance(seq, str)
        or len(seq) != 3
        or seq.upper() not in EULER_SEQUENCES
        or not (seq.isupper() or seq.islower())
    ):
        raise InvalidInput(
            f"Euler sequence must be one of {list(EULER_SEQUENCES)} (intrinsic, rotating axes) or "
            f"the same in lowercase (extrinsic, fixed axes), got {seq!r}"
        )
    if seq.isupper():
        return seq.lower(), False
    return seq[::-1], True


class SO3:
    """A rotation in 3-D, stored as an orthonormal 3x3 matrix. Immutable.

    ``R_a_b`` maps vectors in frame b into frame a: ``p_a = R_a_b @ p_b``; composition is ``@``.
    Build one with the class methods (:meth:`Rx`, :meth:`from_rpy`, :meth:`from_quaternion_wxyz`,
    ...); ``SO3()`` is the identity and ``SO3(R)`` is ``SO3.from_matrix(R)``.

    Conventions:
        * RPY: ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (ZYX, as in URDF).
        * Euler: intrinsic ZYZ by default, ``R = Rz(φ) @ Ry(θ) @ Rz(ψ)``; any of the 12 sequences
          by name, uppercase intrinsic (rotating axes), lowercase extrinsic (fixed axes).
        * Quaternions name their order (``wxyz`` / ``xyzw``); returned quaternions have ``w > 0``
          (for ``w == 0`` the first non-zero of x, y, z is positive).
        * Angles in radians.
    """

    __slots__ = ("_R",)
    _R: np.ndarray

    def __init__(self, matrix: ArrayLike | None = None, *, normalize: bool = False):
        if matrix is None:
            R = np.eye(3)
        else:
            R = _check_rotation(as_matrix(matrix, (3, 3), "R"), "R", normalize)
        R.flags.writeable = False
        object.__setattr__(self, "_R", R)

    @staticmethod
    def _trusted(R: np.ndarray) -> SO3:
        """Wrap an owned, valid 3x3 rotation matrix without checks (internal fast path).

        The array must not be shared: ``_R`` never leaves the object (accessors copy).
        """
        obj = _new(SO3)
        _set_R(obj, R)
        return obj

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"SO3 is immutable; cannot set {name!r}")

    def __reduce__(self):
        return (SO3, (np.array(self._R),))

    # ----------------------------------------------------------------- constructors
    @classmethod
    def identity(cls) -> SO3:
        """The identity rotation."""
        return cls._trusted(np.eye(3))

    @classmethod
    def from_matrix(cls, R: ArrayLike, normalize: bool = False) -> SO3:
        """Rotation from a 3x3 matrix.

        Args:
            R: 3x3 array-like.
            normalize: If True, a matrix that is nearly but not exactly orthonormal (e.g. after
                accumulated floating-point drift, or printed with few digits) is replaced by the
                nearest rotation matrix (SVD projection). Inputs farther than
                ``NORMALIZE_TOL`` from orthonormal, or with det <= 0, still raise.

        Raises:
            InvalidInput: Wrong shape, NaN/inf, or not a rotation (the measured ``max|RᵀR - I|``
                and det are in the message).
        """
        if R is None:
            raise InvalidInput("R must be a 3x3 rotation matrix, got None")
        return cls(R, normalize=normalize)

    @classmethod
    def Rx(cls, angle: float) -> SO3:
        """Rotation by ``angle`` [rad] about the x axis."""
        return cls._trusted(_math.elementary(0, as_scalar(angle, "angle")))

    @classmethod
    def Ry(cls, angle: float) -> SO3:
        """Rotation by ``angle`` [rad] about the y axis."""
        return cls._trusted(_math.elementary(1, as_scalar(angle, "angle")))

    @classmethod
    def Rz(cls, angle: float) -> SO3:
        """Rotation by ``angle`` [rad] about the z axis."""
        return cls._trusted(_math.elementary(2, as_scalar(angle, "angle")))

    @classmethod
    def from_rpy(cls, roll: float, pitch: float, yaw: float) -> SO3:
        """Rotation from roll-pitch-yaw angles [rad]: ``Rz(yaw) @ Ry(pitch) @ Rx(roll)``."""
        r = as_scalar(roll, "roll")
        p = as_scalar(pitch, "pitch")
        y = as_scalar(yaw, "yaw")
        cr, sr = math.cos(r), math.sin(r)
        cp, sp = math.cos(p), math.sin(p)
        cy, sy = math.cos(y), math.sin(y)
        R = np.array(
            [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ]
        )
        return cls._trusted(R)

    @classmethod
    def from_euler(cls, seq: str = "ZYZ", angles: object = None) -> SO3:
        """Rotation from three Euler angles [rad] about the axes named by ``seq``.

        Args:
            seq: One of the 12 sequences (``EULER_SEQUENCES``). Uppercase is intrinsic (each
                rotation about the already-rotated axes): ``"ZYZ"`` means
                ``Rz(a0) @ Ry(a1) @ Rz(a2)``. Lowercase is extrinsic (fixed axes, first rotation
                applied first): ``"xyz"`` means ``Rz(a2) @ Ry(a1) @ Rx(a0)``.
            angles: (3,) angles in the order of ``seq``.

        Raises:
            InvalidInput: Unknown sequence, or angles not three finite numbers.
        """
        intr, extrinsic = _parse_seq(seq)
        if angles is None:
            raise InvalidInput("from_euler needs angles: a (3,) array of radians")
        a = as_vector(angles, 3, "angles")
        if extrinsic:
            a = a[::-1]
        R = _math.elementary(_math._AXES[intr[0]], a[0])
        R = R @ _math.elementary(_math._AXES[intr[1]], a[1])
        R = R @ _math.elementary(_math._AXES[intr[2]], a[2])
        return cls._trusted(R)

    @classmethod
    def from_quaternion_wxyz(cls, q: ArrayLike, normalize: bool = False) -> SO3:
        """Rotation from a unit quaternion ``(w, x, y, z)``.

        Args:
            q: (4,) quaternion, scalar first.
            normalize: Accept a non-unit (non-zero) quaternion and divide by its norm.

        Raises:
            InvalidInput: Wrong shape, NaN, zero norm, or a norm off 1 by more than
                ``QUATERNION_TOL`` without ``normalize=True``.
        """
        qv = as_vector(q, 4, "quaternion")
        n = float(np.linalg.norm(qv))
        if n < 1e-12:
            raise InvalidInput("quaternion has zero norm; a rotation needs a non-zero quaternion")
        if not normalize and abs(n - 1.0) > QUATERNION_TOL:
            raise InvalidInput(
                f"quaternion norm is {n:.12g}, not 1 (allowed: within {QUATERNION_TOL:g}); "
                "pass normalize=True to scale it"
            )
        return cls._trusted(_math.matrix_from_quat_wxyz(qv / n))

    @classmethod
    def from_quaternion_xyzw(cls, q: ArrayLike, normalize: bool = False) -> SO3:
        """Rotation from a unit quaternion ``(x, y, z, w)`` (scalar last, as ROS and scipy)."""
        qv = as_vector(q, 4, "quaternion")
        return cls.from_quaternion_wxyz(qv[[3, 0, 1, 2]], normalize=normalize)

    @classmethod
    def from_angle_axis(cls, theta: float, axis: ArrayLike) -> SO3:
        """Rotation by ``theta`` [rad] about ``axis`` (any non-zero (3,) vector; it is normalized).

        Raises:
            InvalidInput: NaN, wrong shape or a zero axis.
        """
        th = math.remainder(as_scalar(theta, "theta"), _math.TWO_PI)
        ax = as_vector(axis, 3, "axis")
        with np.errstate(over="ignore"):
            n = float(np.linalg.norm(ax))
        if n < 1e-12 or not math.isfinite(n):
            raise InvalidInput(f"axis must be a non-zero finite (3,) vector, got {ax.tolist()}")
        return cls._trusted(_math.so3_exp(ax * (th / n)))

    @classmethod
    def exp(cls, w: ArrayLike) -> SO3:
        """Exponential map: the rotation of rotation vector ``w`` (axis · angle [rad]), (3,)."""
        return cls._trusted(_math.so3_exp(as_vector(w, 3, "rotation vector")))

    @classmethod
    def sample_uniform(cls, rng: np.random.Generator) -> SO3:
        """A rotation drawn uniformly (Haar measure) with the given numpy Generator.

        Raises:
            InvalidInput: Bad ``rng`` (the message says which, and what is allowed).
        """
        if not isinstance(rng, np.random.Generator):
            raise InvalidInput(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        q = rng.normal(size=4)
        return cls._trusted(_math.matrix_from_quat_wxyz(q / np.linalg.norm(q)))

    # ----------------------------------------------------------------- conversions
    def as_matrix(self) -> np.ndarray:
        """The 3x3 rotation matrix (a fresh, writable copy)."""
        return np.array(self._R)

    def as_rpy(self) -> np.ndarray:
        """Roll, pitch, yaw [rad] with ``R = Rz(yaw) Ry(pitch) Rx(roll)``; pitch in [-π/2, π/2].

        At pitch = ±π/2 (gimbal lock) only yaw ∓ roll is defined; roll is then 0.
        """
        ypr = _math.euler_from_quat_intrinsic(_math.quat_wxyz_from_matrix(self._R), "zyx")
        return ypr[::-1].copy()

    def as_euler(self, seq: str = "ZYZ") -> np.ndarray:
        """Euler angles [rad] in the order of ``seq`` (see :meth:`from_euler`).

        The middle angle lies in [0, π] for proper sequences (ZYZ, ...) and in [-π/2, π/2] for
        Cardan sequences (ZYX, ...); the outer angles in [-π, π). At a gimbal lock only the sum
        or difference of the outer angles is defined; the third angle is then 0.
        """
        intr, extrinsic = _parse_seq(seq)
        a = _math.euler_from_quat_intrinsic(_math.quat_wxyz_from_matrix(self._R), intr)
        return a[::-1].copy() if extrinsic else a

    def as_quaternion_wxyz(self) -> np.ndarray:
        """Unit quaternion ``(w, x, y, z)`` with ``w >= 0`` (canonical sign, see the class doc)."""
        return _math.quat_wxyz_from_matrix(self._R)

    def as_quaternion_xyzw(self) -> np.ndarray:
        """Unit quaternion ``(x, y, z, w)`` with ``w >= 0``."""
        return _math.quat_wxyz_from_matrix(self._R)[[1, 2, 3, 0]]

    def as_angle_axis(self) -> tuple[float, np.ndarray]:
        """``(theta, axis)``: angle in [0, π] [rad] and unit axis.

        For the identity the axis is undefined and ``[0, 0, 1]`` is returned. For θ = π both
        ``axis`` and ``-axis`` describe the rotation; the one with a positive first non-zero
        component is returned.
        """
        q = _math.quat_wxyz_from_matrix(self._R)
        v = q[1:]
        n = float(np.linalg.norm(v))
        if n < 1e-15:
            return 0.0, np.array([0.0, 0.0, 1.0])
        theta = 2.0 * math.atan2(n, q[0])
        return theta, v / n

    def log(self) -> np.ndarray:
        """Logarithm map: rotation vector (unit axis times angle in [0, π] [rad]), (3,)."""
        return _math.so3_log(self._R)

    def angle(self) -> float:
        """Rotation angle in [0, π] [rad] (the geodesic distance to the identity)."""
        return float(np.linalg.norm(_math.so3_log(self._R)))

    # ----------------------------------------------------------------- group operations
    def inverse(self) -> SO3:
        """The inverse rotation (the transpose)."""
        return SO3._trusted(np.array(self._R.T))

    @overload
    def __matmul__(self, other: SO3) -> SO3: ...
    @overload
    def __matmul__(self, other: SE3) -> SE3: ...
    @overload
    def __matmul__(self, other: np.ndarray) -> np.ndarray: ...
    def __matmul__(self, other):
        """Compose with an SO3 (or SE3), or rotate a (3,) point / an (N, 3) array of points."""
        if isinstance(other, SO3):
            return SO3._trusted(self._R @ other._R)
        if isinstance(other, _math.Transform):  # an SE3: its __rmatmul__ composes
            return NotImplemented
        pts, single = as_points(other, 3, "points")
        out = pts @ self._R.T
        return out[0] if single else out

    def interpolate(self, other: SO3, s: float) -> SO3:
        """Slerp: the rotation a fraction ``s`` in [0, 1] along the shortest arc to ``other``.

        Raises:
            InvalidInput: Bad ``other`` or ``s`` (the message says which, and what is allowed).
        """
        if not isinstance(other, SO3):
            raise InvalidInput(f"other must be an SO3, got {type(other).__name__}")
        s = as_scalar(s, "s")
        if not 0.0 <= s <= 1.0:
            raise InvalidInput(f"s must be in [0, 1], got {s}")
        d = _math.so3_log(self._R.T @ other._R)
        return SO3._trusted(self._R @ _math.so3_exp(s * d))

    # ----------------------------------------------------------------- comparison, display
    def isclose(self, other: SO3, atol: float = 1e-9) -> bool:
        """True if the rotation matrices agree to ``atol`` element-wise.

        Raises:
            InvalidInput: Bad ``other`` or ``atol`` (the message says which, and what is allowed).
        """
        if not isinstance(other, SO3):
            raise InvalidInput(f"other must be an SO3, got {type(other).__name__}")
        a = as_scalar(atol, "atol")
        if a < 0:
            raise InvalidInput(f"atol must be >= 0, got {a}")
        return bool(np.allclose(self._R, other._R, rtol=0.0, atol=a))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SO3):
            return NotImplemented
        return bool(np.array_equal(self._R, other._R))

    def __hash__(self) -> int:
        return hash(self._R.tobytes())

    def __repr__(self) -> str:
        r, p, y = self.as_rpy()
        return f"SO3.from_rpy(roll={r:.6g}, pitch={p:.6g}, yaw={y:.6g})"

    def __str__(self) -> str:
        return np.array2string(self._R, precision=4, suppress_small=True)


_new = object.__new__
_set_R = SO3._R.__set__  # type: ignore[misc,attr-defined]  # the slot's descriptor: fastest setter


def _as_rotation_matrix(R: object, name: str = "rotation") -> np.ndarray:
    """An SO3 or a 3x3 rotation matrix (validated) -> owned 3x3 array."""
    if isinstance(R, SO3):
        return R._R
    arr = check_finite(as_array(R, name), name)
    if arr.shape != (3, 3):
        raise InvalidInput(f"{name} must be an SO3 or a 3x3 rotation matrix, got shape {arr.shape}")
    return _check_rotation(arr, name, normalize=False)
