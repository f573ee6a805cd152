"""SE3: a rigid-body transform (rotation + translation) as a small immutable value."""

from __future__ import annotations

import math
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_matrix, as_points, as_scalar, as_vector, check_finite
from ..errors import InvalidInput
from . import _math
from .so3 import ORTHONORMAL_TOL, SO3, _as_rotation_matrix, _check_rotation

_BOTTOM = np.array([0.0, 0.0, 0.0, 1.0])


def _left_jacobian_terms(theta2: float) -> tuple[float, float, float]:
    """A = sin t / t, B = (1 - cos t) / t², C = (t - sin t) / t³, accurate for every t.

    B uses the half-angle form ``2 sin²(t/2) / t²`` (no cancellation); A and C use their
    Taylor series below t = 1e-2, where the direct forms lose digits.
    """
    if theta2 < 1e-4:
        t4 = theta2 * theta2
        A = 1.0 - theta2 / 6.0 + t4 / 120.0 - t4 * theta2 / 5040.0
        B = 0.5 - theta2 / 24.0 + t4 / 720.0 - t4 * theta2 / 40320.0
        C = 1.0 / 6.0 - theta2 / 120.0 + t4 / 5040.0 - t4 * theta2 / 362880.0
    else:
        t = math.sqrt(theta2)
        A = math.sin(t) / t
        h = math.sin(0.5 * t)
        B = 2.0 * h * h / theta2
        C = (t - math.sin(t)) / (theta2 * t)
    return A, B, C


class SE3(_math.Transform):
    """A rigid-body transform, stored as a 4x4 homogeneous matrix. Immutable.

    ``T_a_b`` maps points in frame b into frame a: ``p_a = T_a_b @ p_b``; composition with ``@``
    cancels the inner frame: ``T_world_tool = T_world_base @ T_base_tool``.

    Twists and tangent vectors are ordered ``xi = [v; ω]`` (linear first, as in Pinocchio's
    ``Motion.vector``). Translations in metres, angles in radians.
    ``SE3()`` is the identity; ``SE3(T)`` is ``SE3.from_matrix(T)``.
    """

    __slots__ = ("_T",)
    _T: np.ndarray

    def __init__(self, matrix: ArrayLike | None = None, *, normalize: bool = False):
        if matrix is None:
            T = np.eye(4)
        else:
            T = _validated(matrix, normalize)
        T.flags.writeable = False
        object.__setattr__(self, "_T", T)

    @staticmethod
    def _trusted(T: np.ndarray) -> SE3:
        """Wrap an owned, valid 4x4 homogeneous matrix without checks (internal fast path).

        The array must not be shared: ``_T`` never leaves the object (accessors copy), which is
        what keeps an SE3 immutable.
        """
        obj = _new(SE3)
        _set_T(obj, T)
        return obj

    @classmethod
    def _trusted_rt(cls, R: np.ndarray, t: np.ndarray) -> SE3:
        T = np.empty((4, 4))
        T[:3, :3] = R
        T[:3, 3] = t
        T[3] = _BOTTOM
        return cls._trusted(T)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"SE3 is immutable; cannot set {name!r}")

    def __reduce__(self):
        return (SE3, (np.array(self._T),))

    # ----------------------------------------------------------------- constructors
    @classmethod
    def identity(cls) -> SE3:
        """The identity transform."""
        return cls._trusted(np.eye(4))

    @classmethod
    def from_matrix(cls, T: ArrayLike, normalize: bool = False) -> SE3:
        """Transform from a 4x4 homogeneous matrix ``[[R, t], [0, 0, 0, 1]]``.

        Args:
            T: 4x4 array-like.
            normalize: Project a nearly orthonormal rotation block onto SO(3) (see
                :meth:`SO3.from_matrix`); the bottom row must still be exactly ``[0, 0, 0, 1]``.

        Raises:
            InvalidInput: Wrong shape, NaN/inf, bottom row not ``[0, 0, 0, 1]``, or a rotation
                block that is not a rotation.
        """
        obj = _new(SE3)
        M = _validated(T, normalize)
        M.flags.writeable = False
        _set_T(obj, M)
        return obj

    @classmethod
    def from_rotation_translation(
        cls, rotation: object = None, translation: ArrayLike | None = None
    ) -> SE3:
        """Transform from a rotation (SO3 or 3x3 matrix) and a translation (3,) [m].

        Either may be omitted (identity rotation, zero translation).
        """
        R = np.eye(3) if rotation is None else _as_rotation_matrix(rotation)
        t = np.zeros(3) if translation is None else as_vector(translation, 3, "translation")
        return cls._trusted_rt(R, t)

    @classmethod
    def Trans(cls, x: float | object, y: float | None = None, z: float | None = None) -> SE3:
        """Pure translation, ``SE3.Trans(x, y, z)`` or ``SE3.Trans([x, y, z])`` [m].

        Raises:
            InvalidInput: Bad ``x``, ``y`` or ``z`` (the message says which, and what is allowed).
        """
        if y is None and z is None:
            t = as_vector(x, 3, "translation")
        elif y is None or z is None:
            raise InvalidInput("Trans takes x, y, z as three numbers or one (3,) vector")
        else:
            t = np.array([as_scalar(x, "x"), as_scalar(y, "y"), as_scalar(z, "z")])
        T = np.eye(4)
        T[:3, 3] = t
        return cls._trusted(T)

    @classmethod
    def Rx(cls, angle: float) -> SE3:
        """Pure rotation by ``angle`` [rad] about x."""
        return cls._trusted_rt(SO3.Rx(angle)._R, np.zeros(3))

    @classmethod
    def Ry(cls, angle: float) -> SE3:
        """Pure rotation by ``angle`` [rad] about y."""
        return cls._trusted_rt(SO3.Ry(angle)._R, np.zeros(3))

    @classmethod
    def Rz(cls, angle: float) -> SE3:
        """Pure rotation by ``angle`` [rad] about z."""
        return cls._trusted_rt(SO3.Rz(angle)._R, np.zeros(3))

    @classmethod
    def from_xyz_rpy(cls, xyz: ArrayLike, rpy: object) -> SE3:
        """Transform from a translation [m] and roll-pitch-yaw [rad], as a URDF ``<origin>``.

        The rotation is ``Rz(yaw) Ry(pitch) Rx(roll)``.
        """
        r = as_vector(rpy, 3, "rpy")
        return cls._trusted_rt(SO3.from_rpy(r[0], r[1], r[2])._R, as_vector(xyz, 3, "xyz"))

    @classmethod
    def exp(cls, xi: ArrayLike) -> SE3:
        """Exponential map of a twist ``xi = [v; ω]`` (6,): the screw motion for unit time.

        ``R = exp([ω]x)``, ``t = V(ω) v`` with ``V = I + B [ω]x + C [ω]x²``.
        """
        x = as_vector(xi, 6, "twist")
        v, w = x[:3], x[3:]
        if max(abs(float(c)) for c in x) > 1e150:  # |ω|², V v would overflow
            raise InvalidInput(
                f"twist components must be below 1e150 in magnitude, got {x.tolist()}"
            )
        A, B, C = _left_jacobian_terms(float(w @ w))
        K = _math.skew(w)
        K2 = K @ K
        R = np.eye(3) + A * K + B * K2
        V = np.eye(3) + B * K + C * K2
        return cls._trusted_rt(R, V @ v)

    @classmethod
    def sample_uniform(cls, rng: np.random.Generator, translation_scale: float = 1.0) -> SE3:
        """Uniform rotation, translation uniform in ``[-scale, scale]³`` [m].

        Raises:
            InvalidInput: ``rng`` not a numpy Generator, or a scale not in [0, 1e150].
        """
        translation_scale = as_scalar(translation_scale, "translation_scale")
        if not 0.0 <= translation_scale <= 1e150:
            raise InvalidInput(
                f"translation_scale must be in [0, 1e150] m, got {translation_scale}"
            )
        R = SO3.sample_uniform(rng)._R
        return cls._trusted_rt(R, rng.uniform(-translation_scale, translation_scale, 3))

    @classmethod
    def from_pin(cls, M: Any) -> SE3:
        """From a ``pinocchio.SE3``.

        Raises:
            InvalidInput: Bad ``M`` (the message says which, and what is allowed).
        """
        try:
            T = np.array(M.homogeneous, dtype=float)
        except AttributeError as e:
            raise InvalidInput(f"expected a pinocchio.SE3, got {type(M).__name__}") from e
        return cls._trusted(T)

    # ----------------------------------------------------------------- accessors
    @property
    def rotation(self) -> SO3:
        """The rotation part as an SO3."""
        return SO3._trusted(np.array(self._T[:3, :3]))

    @property
    def translation(self) -> np.ndarray:
        """The translation part, (3,) [m] (a fresh copy)."""
        return np.array(self._T[:3, 3])

    def as_matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix (a fresh, writable copy)."""
        return np.array(self._T)

    def as_xyz_rpy(self) -> tuple[np.ndarray, np.ndarray]:
        """``(xyz, rpy)``: translation [m] and roll-pitch-yaw [rad] (see :meth:`SO3.as_rpy`)."""
        return self.translation, self.rotation.as_rpy()

    def to_pin(self) -> Any:
        """As a ``pinocchio.SE3`` (imports pinocchio)."""
        import pinocchio as pin

        return pin.SE3(np.array(self._T[:3, :3]), np.array(self._T[:3, 3]))

    # ----------------------------------------------------------------- group operations
    def inverse(self) -> SE3:
        """The inverse transform ``[[Rᵀ, -Rᵀ t], [0, 1]]``."""
        (r00, r01, r02, x), (r10, r11, r12, y), (r20, r21, r22, z), _ = self._T.tolist()
        return SE3._trusted(
            np.array(
                [
                    [r00, r10, r20, -(r00 * x + r10 * y + r20 * z)],
                    [r01, r11, r21, -(r01 * x + r11 * y + r21 * z)],
                    [r02, r12, r22, -(r02 * x + r12 * y + r22 * z)],
                    [0.0, 0.0, 0.0, 1.0],
                ]
            )
        )

    def __rmatmul__(self, other: object) -> SE3:
        """``R @ T`` for an SO3 ``R``: a rotation is a transform with zero translation."""
        if not isinstance(other, SO3):
            return NotImplemented
        T = self._T
        return SE3._trusted_rt(other._R @ T[:3, :3], other._R @ T[:3, 3])

    @overload
    def __matmul__(self, other: SE3) -> SE3: ...
    @overload
    def __matmul__(self, other: np.ndarray) -> np.ndarray: ...
    def __matmul__(self, other):
        """Compose with an SE3 (or SO3), or transform a (3,) point / an (N, 3) array of points."""
        if other.__class__ is SE3:
            return SE3._trusted(self._T @ other._T)
        if other.__class__ is _ndarray and other.shape == (3,) and other.dtype is _F64:
            x, y, z = other.tolist()
            if math.isfinite(x + y + z):  # (else the array path says what is wrong)
                (r00, r01, r02, tx), (r10, r11, r12, ty), (r20, r21, r22, tz), _ = self._T.tolist()
                out = [
                    r00 * x + r01 * y + r02 * z + tx,
                    r10 * x + r11 * y + r12 * z + ty,
                    r20 * x + r21 * y + r22 * z + tz,
                ]
                if math.isfinite(out[0] + out[1] + out[2]):
                    return np.array(out)
        if isinstance(other, SE3):
            return SE3._trusted(self._T @ other._T)
        if isinstance(other, SO3):
            return SE3._trusted_rt(self._T[:3, :3] @ other._R, self._T[:3, 3])
        pts, single = as_points(other, 3, "points")
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            out = pts @ self._T[:3, :3].T + self._T[:3, 3]
        if not np.isfinite(out).all():
            raise InvalidInput(
                "the transformed points overflow (values near 1e308); points must be finite "
                "and small enough for their image to be finite too"
            )
        return out[0] if single else out

    def log(self) -> np.ndarray:
        """Logarithm map: the twist ``[v; ω]`` (6,); ``SE3.exp(T.log()) == T``, ``|ω|`` in [0, π].

        ``ω`` is the rotation vector of R (through its unit quaternion), ``v = V⁻¹ t`` with
        ``V⁻¹ = I - ½[ω]x + D [ω]x²``, ``D = (1 - (θ/2) cot(θ/2)) / θ²`` (series below
        θ = 0.01), computed on floats (:func:`armkit.spatial._math.se3_log_floats`).
        """
        return np.array(_math.se3_log_floats(self._T))

    def adjoint(self) -> np.ndarray:
        """The 6x6 adjoint ``[[R, [t]x R], [0, R]]``, mapping twists ``[v; ω]`` from b to a."""
        R = self._T[:3, :3]
        Ad = np.zeros((6, 6))
        Ad[:3, :3] = R
        Ad[3:, 3:] = R
        Ad[:3, 3:] = _math.skew(self._T[:3, 3]) @ R
        return Ad

    def interpolate(self, other: SE3, s: float) -> SE3:
        """Pose a fraction ``s`` in [0, 1] of the way to ``other``.

        Translation moves on the straight line, rotation by slerp along the shortest arc
        (the geodesic of R³ × SO(3)); ``s = 0`` gives ``self``, ``s = 1`` gives ``other``.

        Raises:
            InvalidInput: Bad ``other`` or ``s`` (the message says which, and what is allowed).
        """
        if not isinstance(other, SE3):
            raise InvalidInput(f"other must be an SE3, got {type(other).__name__}")
        s = as_scalar(s, "s")
        if not 0.0 <= s <= 1.0:
            raise InvalidInput(f"s must be in [0, 1], got {s}")
        R0 = self._T[:3, :3]
        d = _math.so3_log(R0.T @ other._T[:3, :3])
        R = R0 @ _math.so3_exp(s * d)
        t = (1.0 - s) * self._T[:3, 3] + s * other._T[:3, 3]
        return SE3._trusted_rt(R, t)

    # ----------------------------------------------------------------- comparison, display
    def isclose(self, other: SE3, atol: float = 1e-9) -> bool:
        """True if the homogeneous matrices agree to ``atol`` element-wise.

        Raises:
            InvalidInput: Bad ``other`` or ``atol`` (the message says which, and what is allowed).
        """
        if not isinstance(other, SE3):
            raise InvalidInput(f"other must be an SE3, got {type(other).__name__}")
        return bool(np.allclose(self._T, other._T, rtol=0.0, atol=_tolerance(atol)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SE3):
            return NotImplemented
        return bool(np.array_equal(self._T, other._T))

    def __hash__(self) -> int:
        return hash(self._T.tobytes())

    def __repr__(self) -> str:
        def fmt(a: np.ndarray) -> str:  # 6 significant digits; round-off below 1e-12 shown as 0
            return ", ".join(f"{0.0 if abs(v) < 1e-12 else v:.6g}" for v in a)

        return f"SE3(xyz=[{fmt(self._T[:3, 3])}], rpy=[{fmt(self.rotation.as_rpy())}])"

    def __str__(self) -> str:
        return np.array2string(self._T, precision=4, suppress_small=True)


_new = object.__new__
_set_T = SE3._T.__set__  # type: ignore[misc,attr-defined]  # the slot's descriptor: fastest setter
_ndarray = np.ndarray
_F64 = np.dtype(np.float64)


def as_se3(value: object, name: str) -> SE3:
    """``value`` as an SE3: an SE3 itself, a 4x4 homogeneous matrix, or None (the identity).

    Raises:
        InvalidInput: Anything else (the message starts with ``name``).
    """
    if value is None:
        return SE3.identity()
    if isinstance(value, SE3):
        return value
    try:
        return SE3.from_matrix(value)  # type: ignore[arg-type]  # anything: it validates
    except InvalidInput as e:
        raise InvalidInput(f"{name} must be an SE3 or a 4x4 homogeneous matrix: {e}") from e


def _tolerance(atol: object) -> float:
    a = as_scalar(atol, "atol")
    if a < 0:
        raise InvalidInput(f"atol must be >= 0, got {a}")
    return a


def _validated(matrix: object, normalize: bool) -> np.ndarray:
    """An owned, checked 4x4 homogeneous matrix from user input (see ``from_matrix``).

    A float64 (4, 4) array that is rigid within ``ORTHONORMAL_TOL`` is accepted by the float
    kernel :func:`armkit.spatial._math.is_rigid` (the same criteria as the array path);
    anything else goes through the array path, which repairs (``normalize``) or
    raises with the measured errors.
    """
    if matrix.__class__ is _ndarray and matrix.shape == (4, 4) and matrix.dtype is _F64:
        rigid = _math.is_rigid(matrix, ORTHONORMAL_TOL)
        if rigid:
            out = matrix.copy()
            if rigid == 2:
                out[3] = _BOTTOM
            return out
    if matrix is None:
        raise InvalidInput("homogeneous matrix must be a 4x4 array, got None")
    return _check_homogeneous(as_matrix(matrix, (4, 4), "homogeneous matrix"), normalize)


def _check_homogeneous(T: np.ndarray, normalize: bool) -> np.ndarray:
    check_finite(T, "homogeneous matrix")
    if float(np.max(np.abs(T[3] - _BOTTOM))) > ORTHONORMAL_TOL:
        raise InvalidInput(
            f"homogeneous matrix must have bottom row [0, 0, 0, 1] (within {ORTHONORMAL_TOL:g}), "
            f"got {T[3].tolist()}"
        )
    out = np.array(T, dtype=float)
    out[3] = _BOTTOM
    out[:3, :3] = _check_rotation(T[:3, :3], "rotation block of the homogeneous matrix", normalize)
    return out
