"""Small numerical kernels shared by the pose types (no validation; callers validate)."""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def skew(v: np.ndarray) -> np.ndarray:
    """Return the 3x3 skew-symmetric matrix ``[v]x`` with ``[v]x @ u == cross(v, u)``."""
    x, y, z = float(v[0]), float(v[1]), float(v[2])
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def so3_exp(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula ``exp([w]x)``, with Taylor series near zero.

    An angle beyond 1e6 rad (where the rotation is fixed only to about 1e-10 rad by the
    float) is first reduced modulo 2π, so that |w|² cannot overflow.
    """
    x, y, z = float(w[0]), float(w[1]), float(w[2])
    theta = math.hypot(x, y, z)
    if theta > 1e6:
        w = np.array([x, y, z]) * (math.remainder(theta, TWO_PI) / theta)
    theta2 = float(w @ w)
    theta = math.sqrt(theta2)
    K = skew(w)
    if theta < 1e-4:
        # sin(t)/t and (1-cos t)/t^2 by their series; error O(t^6) < 1e-24.
        A = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0
        B = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0
    else:
        A = math.sin(theta) / theta
        h = math.sin(0.5 * theta)
        B = 2.0 * h * h / theta2  # (1 - cos t) / t² without cancellation
    return np.eye(3) + A * K + B * (K @ K)


def quat_wxyz_from_matrix(R: np.ndarray) -> np.ndarray:
    """Shepperd's method: the unit quaternion of a rotation matrix, canonical sign (see SO3)."""
    r00, r01, r02 = R[0]
    r10, r11, r12 = R[1]
    r20, r21, r22 = R[2]
    tr = r00 + r11 + r22
    if tr >= r00 and tr >= r11 and tr >= r22:
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        q = np.array([0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s])
    elif r00 >= r11 and r00 >= r22:
        s = 2.0 * math.sqrt(max(1.0 + r00 - r11 - r22, 0.0))
        q = np.array([(r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s])
    elif r11 >= r22:
        s = 2.0 * math.sqrt(max(1.0 + r11 - r00 - r22, 0.0))
        q = np.array([(r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s])
    else:
        s = 2.0 * math.sqrt(max(1.0 + r22 - r00 - r11, 0.0))
        q = np.array([(r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s])
    q /= math.sqrt(float(q @ q))
    return canonical_quat_wxyz(q)


def canonical_quat_wxyz(q: np.ndarray) -> np.ndarray:
    """Canonical sign of a unit quaternion: w > 0, or if w == 0, first non-zero of x, y, z > 0."""
    if q[0] < 0.0:
        return -q
    if q[0] == 0.0:
        for c in q[1:]:
            if c != 0.0:
                return -q if c < 0.0 else q
    return q


def matrix_from_quat_wxyz(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = (float(c) for c in q)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return np.array(
        [
            [1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy)],
            [2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx)],
            [2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy)],
        ]
    )


def so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector of R (angle in [0, π]) via the quaternion, accurate near 0 and near π."""
    q = quat_wxyz_from_matrix(R)  # w >= 0
    v = q[1:]
    n = math.sqrt(float(v @ v))
    if n < 1e-8:
        # theta = 2 atan2(n, w) ~ 2 n / w; factor 2 atan2(n,w)/n -> 2/w (1 - n^2/(3 w^2))
        w = q[0]
        return (2.0 / w) * (1.0 - n * n / (3.0 * w * w)) * v
    theta = 2.0 * math.atan2(n, q[0])
    return (theta / n) * v


def wrap(a: float) -> float:
    """Wrap one angle into [-π, π); angles already in range are returned unchanged."""
    if -math.pi <= a < math.pi:
        return a
    r = (a + math.pi) % TWO_PI - math.pi
    if r >= math.pi:  # rounding of the modulo can land exactly on +π
        r -= TWO_PI
    return r


_AXES = {"x": 0, "y": 1, "z": 2}


def elementary(axis: int, angle: float) -> np.ndarray:
    """Rotation matrix about a coordinate axis (0 = x, 1 = y, 2 = z)."""
    c, s = math.cos(angle), math.sin(angle)
    if axis == 0:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == 1:
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_from_quat_intrinsic(q_wxyz: np.ndarray, seq: str) -> np.ndarray:
    """Intrinsic Euler angles (seq of 3 lowercase axis letters, applied left to right).

    Uses the quaternion method of Bernardes & Viollet, "Quaternion to Euler angles conversion:
    A direct, general and computationally efficient method", PLoS ONE 17(11), 2022. The method
    is written for the extrinsic sequence (i, j, k); intrinsic "ABC" equals extrinsic "CBA" with
    the angles reversed. At a gimbal lock (middle angle 0/π for proper, ±π/2 for Cardan
    sequences) only a sum or difference of the outer angles is defined; the third angle is then
    set to zero.
    """
    # extrinsic axes: i applied first
    i, j, k = _AXES[seq[2]], _AXES[seq[1]], _AXES[seq[0]]
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2
    w = q_wxyz[0]
    qi, qj, qk = q_wxyz[1 + i], q_wxyz[1 + j], q_wxyz[1 + k]
    if symmetric:
        a, b, c, d = w, qi, qj, qk * sign
    else:
        a, b, c, d = w - qj, qi + qk * sign, qj + w, qk * sign - qi
    hcd = math.hypot(c, d)
    hab = math.hypot(a, b)
    theta2 = 2.0 * math.atan2(hcd, hab)
    half_sum = math.atan2(b, a)
    half_diff = math.atan2(d, c)
    tiny = 1e-14
    if hcd < tiny:  # middle angle at its first singular value: only theta1 + theta3 is defined
        half_diff = half_sum
    elif hab < tiny:  # second singular value: only theta3 - theta1 is defined
        half_sum = half_diff
    theta1 = half_sum - half_diff  # about axis i (applied first, extrinsic)
    theta3 = half_sum + half_diff
    if not symmetric:
        theta3 *= sign
        theta2 -= math.pi / 2.0
    # intrinsic order: (k, j, i) angles = (theta3, theta2, theta1)
    # the middle angle is already in [0, π] (proper) or [-π/2, π/2] (Cardan)
    return np.array([wrap(theta3), theta2, wrap(theta1)])


# --------------------------------------------------------------------------- float kernels
# The pose types' hot calls (from_matrix, log, transforming a point) on plain Python floats:
# for 3x3 and 4x4 matrices, scalar arithmetic costs less than NumPy's per-call overhead.


def is_rigid(T: np.ndarray, tol: float) -> int:
    """Whether a (4, 4) float64 array is a rigid transform: 0 no, 1 yes, 2 yes (bottom row).

    2 means rigid but with a bottom row only within ``tol`` of [0, 0, 0, 1], not exactly it
    (the caller sets it). Rigid means: finite; bottom row within ``tol`` of [0, 0, 0, 1];
    ``max|RᵀR - I| <= tol`` (the six distinct entries of the symmetric RᵀR) and
    ``|det R - 1| <= tol``. 0 says only "not accepted here": the caller's array path then
    decides and words the error.
    """
    (r00, r01, r02, t0), (r10, r11, r12, t1), (r20, r21, r22, t2), (b0, b1, b2, b3) = T.tolist()
    # every test is written "within tol", which NaN fails: no separate finiteness pass
    if not (
        math.isfinite(t0 + t1 + t2)
        and abs(b0) <= tol
        and abs(b1) <= tol
        and abs(b2) <= tol
        and abs(b3 - 1.0) <= tol
        and abs(r00 * r00 + r10 * r10 + r20 * r20 - 1.0) <= tol
        and abs(r01 * r01 + r11 * r11 + r21 * r21 - 1.0) <= tol
        and abs(r02 * r02 + r12 * r12 + r22 * r22 - 1.0) <= tol
        and abs(r00 * r01 + r10 * r11 + r20 * r21) <= tol
        and abs(r00 * r02 + r10 * r12 + r20 * r22) <= tol
        and abs(r01 * r02 + r11 * r12 + r21 * r22) <= tol
    ):
        return 0
    det = (
        r00 * (r11 * r22 - r12 * r21)
        - r01 * (r10 * r22 - r12 * r20)
        + r02 * (r10 * r21 - r11 * r20)
    )
    if not abs(det - 1.0) <= tol:
        return 0
    return 1 if b0 == 0.0 and b1 == 0.0 and b2 == 0.0 and b3 == 1.0 else 2


def se3_log_floats(T: np.ndarray) -> list[float]:
    """``[v; ω]`` of a rigid 4x4 transform, on floats (see ``SE3.log`` for the formulas).

    ω from the unit quaternion (Shepperd's method, w >= 0), accurate near 0 and near π;
    ``v = V⁻¹ t = t - ½ ω × t + D ω × (ω × t)`` with ``D = (1 - (θ/2) cot(θ/2)) / θ²``.
    """
    (r00, r01, r02, tx), (r10, r11, r12, ty), (r20, r21, r22, tz), _ = T.tolist()
    tr = r00 + r11 + r22
    sqrt = math.sqrt
    if tr >= r00 and tr >= r11 and tr >= r22:
        s = 2.0 * sqrt(max(1.0 + tr, 0.0))
        qw, qx, qy, qz = 0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s
    elif r00 >= r11 and r00 >= r22:
        s = 2.0 * sqrt(max(1.0 + r00 - r11 - r22, 0.0))
        qw, qx, qy, qz = (r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s
    elif r11 >= r22:
        s = 2.0 * sqrt(max(1.0 + r11 - r00 - r22, 0.0))
        qw, qx, qy, qz = (r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s
    else:
        s = 2.0 * sqrt(max(1.0 + r22 - r00 - r11, 0.0))
        qw, qx, qy, qz = (r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s
    norm = sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    if qw < 0.0 or (qw == 0.0 and (qx or qy or qz) < 0.0):  # canonical sign, as SO3's
        norm = -norm
    qw, qx, qy, qz = qw / norm, qx / norm, qy / norm, qz / norm
    n = sqrt(qx * qx + qy * qy + qz * qz)
    if n < 1e-8:
        f = (2.0 / qw) * (1.0 - n * n / (3.0 * qw * qw))
    else:
        f = 2.0 * math.atan2(n, qw) / n
    wx, wy, wz = f * qx, f * qy, f * qz
    theta2 = wx * wx + wy * wy + wz * wz
    if theta2 < 1e-4:
        D = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0
    else:
        half = 0.5 * sqrt(theta2)
        D = (1.0 - half * math.cos(half) / math.sin(half)) / theta2
    cx, cy, cz = wy * tz - wz * ty, wz * tx - wx * tz, wx * ty - wy * tx  # ω × t
    ccx, ccy, ccz = wy * cz - wz * cy, wz * cx - wx * cz, wx * cy - wy * cx  # ω × (ω × t)
    return [
        tx - 0.5 * cx + D * ccx,
        ty - 0.5 * cy + D * ccy,
        tz - 0.5 * cz + D * ccz,
        wx,
        wy,
        wz,
    ]


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) unit vectors on the Fibonacci lattice.

    The golden-angle spiral, whose points cover equal areas of the sphere to within O(1/n)
    (González 2010).
    """
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = math.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z * z)
    return np.c_[r * np.cos(phi), r * np.sin(phi), z]


class Transform:
    """Marker base of the poses an SO3 composes with on its left (``R @ T``).

    ``SO3.__matmul__`` leaves such an operand to its ``__rmatmul__`` (``SE3`` is one), so that
    ``so3`` need not import ``se3``, which imports it.
    """

    __slots__ = ()
