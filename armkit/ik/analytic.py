r"""Closed-form IK for the arms that have one.

* Two-link planar arm (the course notes): with :math:`c_2 = (x^2 + y^2 - a_1^2 - a_2^2) /
  (2 a_1 a_2)`, :math:`q_2 = \operatorname{atan2}(\pm\sqrt{1 - c_2^2}, c_2)` and
  :math:`q_1 = \operatorname{atan2}(y, x) - \operatorname{atan2}(a_2 s_2, a_1 + a_2 c_2)`.
  Both elbows: ``"elbow_down"`` (q₂ > 0) and ``"elbow_up"`` (q₂ < 0), named for a target
  above the x axis, seen from +z.
* Three-link planar arm with end orientation φ: the two-link solution for the wrist point
  :math:`(x - a_3\cos φ,\ y - a_3 \sin φ)`, then :math:`q_3 = φ - q_1 - q_2`.
* Puma560-type 6R arm with a spherical wrist (standard DH, α = [π/2, 0, -π/2, π/2, -π/2, 0],
  a₁ = a₄ = a₅ = a₆ = 0, d₂ = d₅ = 0; Paul, *Robot Manipulators*, 1981; Corke, *RVC* §7.3.1).
  The wrist centre fixes q₁ (shoulder ``left``/``right``) and q₂, q₃ (a two-link problem,
  elbow ``up``/``down``); :math:`R_{36} = R_z(q_4) R_y(-q_5) R_z(q_6)` gives the wrist
  (``noflip``/``flip``): eight configurations named like ``"right-up-noflip"``.
* 6R arms with joints 2, 3, 4 parallel and axes 5, 6 meeting (the Universal Robots family),
  from any URDF: :class:`ThreeParallelSolver` reads the geometry off the model and solves by
  Paden-Kahan subproblems; eight configurations, named the same way.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from .._deprecation import by_keyword
from .._native import c_float64, kernel
from ..errors import InvalidInput, NotSupported
from ..models.dh import DHRobot
from ..models.model import KinematicModel, as_model
from ..spatial import SE3
from .copies import copies_within_limits
from .result import AnalyticSolution

_C = kernel("closedform")  # puma_rows and solve_rows, compiled when built
_TOL = 1e-9
pi = math.pi
_IDENTITY = SE3.identity()


def _wrap(a: float) -> float:
    return (a + pi) % (2.0 * pi) - pi


def _base_tool_free(dh: DHRobot, T: SE3 | np.ndarray) -> np.ndarray:
    """``base⁻¹ T tool⁻¹`` as a 4x4 array (T an SE3 or its 4x4 matrix)."""
    M = T._T if isinstance(T, SE3) else T
    if not _is_identity(dh.base):
        M = dh.base.inverse()._T @ M
    if not _is_identity(dh.tool):
        M = M @ dh.tool.inverse()._T
    return M


def _is_identity(T: SE3) -> bool:
    return T is _IDENTITY or T == _IDENTITY


def _two_link(x: float, y: float, a1: float, a2: float) -> list[tuple[str, float, float]]:
    c2 = (x * x + y * y - a1 * a1 - a2 * a2) / (2.0 * a1 * a2)
    if c2 > 1.0 + _TOL or c2 < -1.0 - _TOL:
        return []
    c2 = min(1.0, max(-1.0, c2))
    s2 = math.sqrt(1.0 - c2 * c2)
    out = []
    for name, s in (("elbow_down", s2), ("elbow_up", -s2)):
        q2 = math.atan2(s, c2)
        q1 = math.atan2(y, x) - math.atan2(a2 * s, a1 + a2 * c2)
        out.append((name, _wrap(q1), q2))
    if s2 == 0.0:  # stretched or folded: the two elbows coincide
        out = out[:1]
    return out


def _is_planar(dh: DHRobot, n: int) -> bool:
    return (
        dh.n == n
        and not dh.mdh
        and all(
            lk.joint == "R" and lk.alpha == 0 and lk.d == 0 and lk.offset == 0 and not lk.flip
            for lk in dh.links
        )
        and dh.tool.isclose(SE3.identity(), atol=0.0)
    )


def planar2(dh: DHRobot, T: SE3) -> list[AnalyticSolution]:
    """Both elbow solutions of a two-link planar arm reaching the position of ``T``.

    Only the position is used (a two-link arm cannot also set the orientation); it must lie in
    the arm's plane.
    """
    M = _base_tool_free(dh, T)
    x, y, z = M[0, 3], M[1, 3], M[2, 3]
    if abs(z) > 1e-9:
        return []
    a1, a2 = dh.links[0].a, dh.links[1].a
    return [AnalyticSolution(n, np.array([q1, q2])) for n, q1, q2 in _two_link(x, y, a1, a2)]


def planar3(dh: DHRobot, T: SE3) -> list[AnalyticSolution]:
    """Both elbow solutions of a three-link planar arm reaching position and heading of ``T``.

    ``T`` must lie in the arm's plane and rotate about its z axis only.
    """
    M = _base_tool_free(dh, T)
    if abs(M[2, 3]) > 1e-9 or abs(M[2, 2] - 1.0) > 1e-9:
        return []
    phi = math.atan2(M[1, 0], M[0, 0])
    a1, a2, a3 = (lk.a for lk in dh.links)
    xw, yw = M[0, 3] - a3 * math.cos(phi), M[1, 3] - a3 * math.sin(phi)
    return [
        AnalyticSolution(n, np.array([q1, q2, _wrap(phi - q1 - q2)]))
        for n, q1, q2 in _two_link(xw, yw, a1, a2)
    ]


_PUMA_ALPHA = (pi / 2, 0.0, -pi / 2, pi / 2, -pi / 2, 0.0)


def _is_puma(dh: DHRobot) -> bool:
    if dh.n != 6 or dh.mdh:
        return False
    L = dh.links
    return (
        all(lk.joint == "R" and lk.offset == 0 and not lk.flip for lk in L)
        and all(abs(lk.alpha - a) < 1e-12 for lk, a in zip(L, _PUMA_ALPHA, strict=True))
        and L[0].a == 0
        and L[3].a == 0
        and L[4].a == 0
        and L[5].a == 0
        and L[1].d == 0
        and L[4].d == 0
        and L[1].a != 0
    )


def puma_rows(
    dh: DHRobot, T: np.ndarray, packed: np.ndarray | None = None
) -> tuple[list[str], list[tuple[float, ...]]]:
    """Names and joint rows of the (up to) eight Puma560-type solutions for a 4x4 pose.

    The method is in the module docstring; ``T`` is the 4x4 matrix of the target. ``packed``
    is :func:`puma_constants` of ``dh``, when the caller keeps it (the fast form of
    :func:`rows_form` does).

    At a wrist singularity (q₅ = 0) only q₄ + q₆ is defined; q₄ is then 0. Angles are wrapped
    into one turn; :func:`solve_analytic` lists every 2π copy inside the joint limits. The C
    kernel (``native/closedform.cpp``) runs the same steps when compiled; this is its reference.
    """
    if _C is not None:
        return _C.puma_rows(puma_constants(dh) if packed is None else packed, c_float64(T))
    return _puma_rows_py(dh, T)


def puma_constants(dh: DHRobot) -> np.ndarray:
    """The constants ``native/closedform.cpp``'s puma_rows reads for ``dh``, as one array."""
    L = dh.links
    base, tool = not _is_identity(dh.base), not _is_identity(dh.tool)
    return np.concatenate(
        [
            [L[0].d, L[2].d, L[3].d, L[5].d, L[1].a, L[2].a, float(base), float(tool)],
            dh.base.inverse()._T.ravel(),
            dh.tool.inverse()._T.ravel(),
        ]
    )


def _puma_rows_py(dh: DHRobot, T: np.ndarray) -> tuple[list[str], list[tuple[float, ...]]]:
    L = dh.links
    d1, d3, d4, d6 = L[0].d, L[2].d, L[3].d, L[5].d
    a2, a3 = L[1].a, L[2].a
    M = _base_tool_free(dh, T)
    names: list[str] = []
    rows: list[tuple[float, ...]] = []
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = M.tolist()
    px -= d6 * r02
    py -= d6 * r12
    pz -= d6 * r22
    r2 = px * px + py * py - d3 * d3
    if r2 < -_TOL:
        return names, rows
    X0 = math.sqrt(max(r2, 0.0))
    Y = pz - d1
    Lw = math.hypot(a3, d4)
    gamma = math.atan2(d4, a3)
    atan2, cos, sin, hypot = math.atan2, math.cos, math.sin, math.hypot
    for shoulder, X in (("right", X0), ("left", -X0)):
        q1 = atan2(py, px) - atan2(-d3, X)
        c1, s1 = cos(q1), sin(q1)
        # M1 = Rz(-q1) R06, by rows
        m00, m01, m02 = c1 * r00 + s1 * r10, c1 * r01 + s1 * r11, c1 * r02 + s1 * r12
        m10, m12 = -s1 * r00 + c1 * r10, -s1 * r02 + c1 * r12
        # the arm plane is a two-link problem: link a2, then (a3, d4) turned by gamma
        elbows = _two_link(X, Y, a2, Lw)
        for _, q2, phi3 in elbows:
            q3 = _wrap(phi3 - gamma)
            # elbow above or below the shoulder-wrist line, in world terms
            ex, ey = a2 * cos(q2), a2 * sin(q2)
            up = (X * ey - Y * ex) * (1.0 if X >= 0 else -1.0) > 0
            elbow = "up" if up or len(elbows) == 1 else "down"
            q23 = q2 + q3
            c23, s23 = cos(q23), sin(q23)
            # R03 = Rz(q1) Ry(-q23), so R36 = Ry(q23) Rz(-q1) R06 = Ry(q23) M1
            R02 = c23 * m02 + s23 * r22
            R12 = m12
            R22 = -s23 * m02 + c23 * r22
            st = hypot(R02, R12)
            theta = atan2(st, R22)
            if st > 1e-12:
                phi = atan2(R12, R02)
                # third row of R36: R20 = -s23 m00 + c23 r20, R21 = -s23 m01 + c23 r21
                psi = atan2(-s23 * m01 + c23 * r21, s23 * m00 - c23 * r20)
            else:  # wrist singular: only phi + psi is defined
                phi = 0.0
                R00, R10 = c23 * m00 + s23 * r20, m10
                psi = atan2(R10, R00) if R22 > 0 else atan2(-R10, -R00)
            q1w, q2w = _wrap(q1), _wrap(q2)
            names.append(f"{shoulder}-{elbow}-noflip")
            rows.append((q1w, q2w, q3, _wrap(phi), -theta, _wrap(psi)))
            names.append(f"{shoulder}-{elbow}-flip")
            rows.append((q1w, q2w, q3, _wrap(phi + pi), theta, _wrap(psi + pi)))
    return names, rows


def puma(dh: DHRobot, T: SE3, packed: np.ndarray | None = None) -> list[AnalyticSolution]:
    """The (up to) eight solutions of a Puma560-type arm for pose ``T`` (see :func:`puma_rows`).

    ``packed``: :func:`puma_constants` of ``dh``, when the caller keeps it.
    """
    return _solutions(*puma_rows(dh, T._T, packed))


def _solutions(names: list[str], rows: list[tuple[float, ...]]) -> list[AnalyticSolution]:
    return [AnalyticSolution(n, np.array(r)) for n, r in zip(names, rows, strict=True)]


_PAR_TOL = 1e-9  # axes this close to parallel (|h_i x h_j|) count as parallel
_MIN_ANGLE = 1e-6  # axes that must not be parallel must be at least this far from it


# The UR-type solver works on 3-vectors as tuples of floats: for vectors this small, plain
# Python arithmetic is several times faster than numpy's per-call overhead.
_V3 = tuple[float, float, float]


def _dot(a: _V3, b: _V3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: _V3, b: _V3) -> _V3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _rodrigues_terms(k: _V3, v: _V3) -> tuple[_V3, _V3, _V3]:
    """(v - (k·v) k, k × v, (k·v) k): ``rot(k, θ) v = cos θ · a + sin θ · b + e``."""
    kv = _dot(k, v)
    e = (kv * k[0], kv * k[1], kv * k[2])
    return _sub(v, e), _cross(k, v), e


def _sub(a: _V3, b: _V3) -> _V3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


class ThreeParallelSolver:
    r"""Closed-form IK of 6R arms whose joints 2, 3, 4 are parallel and whose axes 5, 6 meet.

    The first axis must be perpendicular to the parallel ones. That is the Universal Robots
    family (UR3/UR5/UR10 and their e-series), whatever their URDF's frames. The geometry is
    read off the model at ``q = 0`` as the product of exponentials
    ``R_0T = rot(h₁, q₁) ⋯ rot(h₆, q₆) R_6T``, ``p_0T = p₀₁ + R₀₁ p₁₂ + ⋯ + R₀₆ p_6T`` (joint
    axes ``h_i`` and the vectors ``p`` between points on consecutive axes, after Elias & Wen,
    "IK-Geo: unified robot inverse kinematics using subproblem decomposition", 2022). With
    ``h`` the common direction of axes 2-4 and the point on axis 6 moved to where it meets
    axis 5:

    1. ``hᵀ R₀₁ᵀ p₁₆`` does not depend on q₂…q₆: q₁ from subproblem 4 (shoulder ``right`` /
       ``left``), with ``p₁₆ = p_0T - p₀₁ - R₀₆ p_6T``.
    2. ``hᵀ R₀₁ᵀ R₀₆ h₆ = hᵀ rot(h₅, q₅) h₆``: q₅ (wrist ``noflip`` / ``flip``).
    3. q₆ from subproblem 1, then ``q₂ + q₃ + q₄`` from the remaining rotation about h.
    4. The arm plane is a two-link problem for q₃ (elbow ``up`` / ``down``), then q₂; q₄
       closes the sum.

    Eight solutions for a generic reachable pose, named like ``"right-up-noflip"``; angles
    are wrapped to (-π, π]. The computation runs in a frame whose y axis is h and z axis h₁,
    where most subproblems reduce to ``A cos θ + B sin θ = C`` with precomputed A, B.
    """

    def __init__(self, h: np.ndarray, o: np.ndarray, p_tool: np.ndarray, R_tool: np.ndarray):
        # Work in a frame whose y axis is the parallel direction h and whose z axis is h1
        # (perpendicular to h; from_model checks): rotations about them are then plane
        # rotations, and most of the subproblems below reduce to a few scalar products.
        hp = h[1]
        Rc = np.array([np.cross(hp, h[0]), hp, h[0]])

        def v3(x: np.ndarray) -> _V3:
            return tuple(float(c) for c in Rc @ x)  # type: ignore[return-value]

        self.Rc = Rc
        self.s3 = 1.0 if h[2].dot(hp) > 0 else -1.0
        self.s4 = 1.0 if h[3].dot(hp) > 0 else -1.0
        p12, p23, p34 = o[1] - o[0], o[2] - o[1], o[3] - o[2]
        p4_6 = o[5] - o[3]  # p45 + p56, with o6 where axes 5 and 6 meet (on axis 5)
        self.p01, self.p12, self.p4_6 = v3(o[0]), v3(p12), v3(p4_6)
        self.p6T = v3(p_tool - o[5])
        self.K = R_tool.T @ Rc.T  # R06 in this frame is Rc R0T K
        self.delta = float(hp.dot(p12 + p23 + p34 + p4_6))
        self.h5, self.h6 = h5, h6 = v3(h[4]), v3(h[5])
        self._rot5_y = _rodrigues_terms(h5, (0.0, 1.0, 0.0))
        self._rot5_x = _rodrigues_terms(h5, (1.0, 0.0, 0.0))
        # q5: y·rot(h5, q5) h6 = d5 is A5 cos q5 + B5 sin q5 = d5 - C5 (subproblem 4)
        kp = _dot(h5, h6)
        self.A5 = h6[1] - h5[1] * kp
        self.B5 = _cross(h5, h6)[1]
        self.C5 = h5[1] * kp
        # q3: a·rot(y, t3) b = c3, with a, b the in-plane parts of p23, p34
        ax, _, az = v3(p23)
        bx, _, bz = v3(p34)
        self.a = (ax, az)
        self.b = (bx, bz)
        self.A3, self.B3 = ax * bx + az * bz, ax * bz - az * bx
        self.ab2 = ax * ax + az * az + bx * bx + bz * bz
        self._packed = np.array(  # the constants in the order native/closedform.cpp's ur_rows reads
            [
                *Rc.ravel(),
                *self.K.ravel(),
                *self.p01,
                *self.p6T,
                *self.h6,
                *(x for v in self._rot5_y for x in v),
                *(x for v in self._rot5_x for x in v),
                self.p12[0],
                self.p12[2],
                self.p4_6[0],
                self.p4_6[2],
                self.s3,
                self.s4,
                self.C5,
                self.A5,
                self.B5,
                self.A3,
                self.B3,
                self.ab2,
                ax,
                az,
                bx,
                bz,
                self.delta,
            ]
        )

    @classmethod
    def from_model(cls, km: KinematicModel, fid: int) -> ThreeParallelSolver | None:
        """The solver for frame ``fid`` of ``km``, or None if the arm is not of this type."""
        import pinocchio as pin

        model, data = km.model, km.data
        if model.nq != 6 or model.nv != 6 or list(model.parents) != [0, 0, 1, 2, 3, 4, 5]:
            return None
        if model.frames[fid].parentJoint != 6:
            return None
        q = np.zeros(6)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        h = np.empty((6, 3))
        o = np.empty((6, 3))
        scale = 1.0
        for i in range(6):
            col = pin.getJointJacobian(model, data, i + 1, pin.WORLD)[:, i]
            w = col[3:]
            o[i] = data.oMi[i + 1].translation
            if abs(math.sqrt(w.dot(w)) - 1.0) > 1e-9:
                return None  # not a revolute joint
            if np.abs(col[:3] + np.cross(w, o[i])).max() > 1e-9 * (1.0 + np.abs(o[i]).max()):
                return None  # the joint origin is not on its axis (not a plain revolute joint)
            h[i] = w
            scale = max(scale, float(np.abs(o[i]).max()))

        def cross_norm(i: int, j: int) -> float:
            return float(np.linalg.norm(np.cross(h[i], h[j])))

        if cross_norm(1, 2) > _PAR_TOL or cross_norm(1, 3) > _PAR_TOL:
            return None
        if min(cross_norm(4, 1), cross_norm(5, 4)) < _MIN_ANGLE:
            return None
        if abs(h[0].dot(h[1])) > _PAR_TOL:
            return None  # the shoulder axis must be perpendicular to the parallel axes
        # where axes 5 and 6 meet: o5 + s h5 = o6 + t h6
        n = np.cross(h[4], h[5])
        w0 = o[5] - o[4]
        if abs(w0.dot(n)) / np.linalg.norm(n) > 1e-9 * scale:
            return None  # axes 5 and 6 do not intersect
        s = np.cross(w0, h[5]).dot(n) / n.dot(n)
        o[5] = o[4] + s * h[4]
        T = data.oMf[fid]
        return cls(h, o, np.array(T.translation), np.array(T.rotation))

    def __call__(self, T: SE3) -> list[AnalyticSolution]:
        """Every solution for the frame pose ``T`` (SE3), inside the limits or not."""
        names, rows = self.solve_rows(T._T)
        if not rows:
            return []
        Q = pi - (pi - np.array(rows)) % (2.0 * pi)  # wrapped to (-π, π]
        return [AnalyticSolution(n, q) for n, q in zip(names, Q, strict=True)]

    def solve_rows(self, M: np.ndarray) -> tuple[list[str], list[tuple[float, ...]]]:
        """(names, joint rows) of every solution for the 4x4 pose ``M``; angles not wrapped.

        The subproblems of the class docstring, with every vector operation written out on
        floats. Rotations about the fixed
        axis h₅ of the fixed vectors x and y use precomputed Rodrigues terms
        ``rot(k, θ) v = cos θ (v - (k·v) k) + sin θ (k × v) + (k·v) k``, and subproblem 1
        is ``atan2(k · (p × q), p · q - (k·p)(k·q))``. The compiled kernel
        (``native/closedform.cpp``) runs the same steps when built; this is its reference.
        """
        if _C is not None:
            return _C.ur_rows(self._packed, c_float64(M))
        return self._solve_rows_py(M)

    def _solve_rows_py(self, M: np.ndarray) -> tuple[list[str], list[tuple[float, ...]]]:
        Rc = self.Rc
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = (Rc @ M[:3, :3] @ self.K).tolist()
        tx, ty, tz = (Rc @ M[:3, 3]).tolist()
        o0, o1, o2 = self.p01
        t0, t1, t2_ = self.p6T
        px = tx - o0 - (r00 * t0 + r01 * t1 + r02 * t2_)
        py = ty - o1 - (r10 * t0 + r11 * t1 + r12 * t2_)
        pz = tz - o2 - (r20 * t0 + r21 * t1 + r22 * t2_)
        k0, k1, k2 = self.h6
        h6w0 = r00 * k0 + r01 * k1 + r02 * k2
        h6w1 = r10 * k0 + r11 * k1 + r12 * k2
        (ya0, ya1, ya2), (yb0, yb1, yb2), (ye0, ye1, ye2) = self._rot5_y
        (xa0, xa1, xa2), (xb0, xb1, xb2), (xe0, xe1, xe2) = self._rot5_x
        p120, _, p122 = self.p12
        f0, f2 = self.p4_6[0], self.p4_6[2]
        s3, s4, C5, A5, B5 = self.s3, self.s4, self.C5, self.A5, self.B5
        A3, B3, ab2 = self.A3, self.B3, self.ab2
        ax, az = self.a
        bx, bz = self.b
        cos, sin, atan2 = math.cos, math.sin, math.atan2
        names: list[str] = []
        rows: list[tuple[float, ...]] = []
        # 1. p16 · rot(z, q1) y = δ:  -sin q1 px + cos q1 py = δ
        for shoulder, q1 in zip(("right", "left"), _cos_sin(py, -px, self.delta), strict=False):
            c1, s1 = cos(q1), sin(q1)
            # 2. y · rot(h5, q5) h6 = (R01 y) · (R06 h6), R01 y = (-s1, c1, 0)
            d5 = -s1 * h6w0 + c1 * h6w1 - C5
            u0, u1, u2 = -s1 * r00 + c1 * r10, -s1 * r01 + c1 * r11, -s1 * r02 + c1 * r12
            p1x = c1 * px + s1 * py - p120
            p1z = pz - p122
            for wrist, q5 in zip(("noflip", "flip"), _cos_sin(A5, B5, d5), strict=False):
                c5, s5 = cos(q5), -sin(q5)  # rotations by -q5
                v0 = c5 * ya0 + s5 * yb0 + ye0  # rot(h5, -q5) y
                v1 = c5 * ya1 + s5 * yb1 + ye1
                v2 = c5 * ya2 + s5 * yb2 + ye2
                # 3. rot(h6, q6) u = v: subproblem 1
                ku, kv = k0 * u0 + k1 * u1 + k2 * u2, k0 * v0 + k1 * v1 + k2 * v2
                num = k0 * (u1 * v2 - u2 * v1) + k1 * (u2 * v0 - u0 * v2) + k2 * (u0 * v1 - u1 * v0)
                den = u0 * v0 + u1 * v1 + u2 * v2 - ku * kv
                q6 = atan2(num, den)
                # rot(y, q234) = R01ᵀ R06 rot(h6, -q6) rot(h5, -q5): its action on x
                x0 = c5 * xa0 + s5 * xb0 + xe0
                x1 = c5 * xa1 + s5 * xb1 + xe1
                x2 = c5 * xa2 + s5 * xb2 + xe2
                c6, s6 = cos(q6), -sin(q6)
                kx = (1.0 - c6) * (k0 * x0 + k1 * x1 + k2 * x2)
                y0 = c6 * x0 + s6 * (k1 * x2 - k2 * x1) + kx * k0
                y1 = c6 * x1 + s6 * (k2 * x0 - k0 * x2) + kx * k1
                y2 = c6 * x2 + s6 * (k0 * x1 - k1 * x0) + kx * k2
                wx = r00 * y0 + r01 * y1 + r02 * y2
                wy = r10 * y0 + r11 * y1 + r12 * y2
                wz = r20 * y0 + r21 * y1 + r22 * y2
                q234 = atan2(-wz, c1 * wx + s1 * wy)  # after rot(z, -q1)
                # 4. the arm plane: rot(y, t2) (a + rot(y, t3) b) = d, in the x-z plane
                c, s = cos(q234), sin(q234)
                dx = p1x - (c * f0 + s * f2)
                dz = p1z - (-s * f0 + c * f2)
                c3 = 0.5 * (dx * dx + dz * dz - ab2)
                for elbow, t3 in zip(("up", "down"), _cos_sin(A3, B3, c3), strict=False):
                    c, s = cos(t3), sin(t3)
                    t2 = atan2(-dz, dx) - atan2(-(az - s * bx + c * bz), ax + c * bx + s * bz)
                    rows.append((q1, t2, s3 * t3, s4 * (q234 - t2 - t3), q5, q6))
                    names.append(f"{shoulder}-{elbow}-{wrist}")
        return names, rows


def _cos_sin(A: float, B: float, C: float) -> list[float]:
    """The angles θ with ``A cos θ + B sin θ = C`` (none, one, or two)."""
    R = math.hypot(A, B)
    if R < 1e-12:
        return []
    c = C / R
    if c > 1.0 + _TOL or c < -1.0 - _TOL:
        return []
    phi = math.atan2(B, A)
    if c >= 1.0:
        return [phi]
    if c <= -1.0:
        return [phi + pi]
    a = math.acos(c)
    return [phi + a, phi - a]


def solver_for(
    dh: DHRobot | None, km: KinematicModel | None = None, frame: str | None = None
) -> Callable[[SE3], list[AnalyticSolution]]:
    """The closed-form solver of a robot: a function from a target pose to its solutions.

    Args:
        dh: The robot's DH table, if it has one (planar and Puma560-type solvers).
        km: The robot's model (the UR-type solver reads its geometry from it).
        frame: The frame to place on the target; None for the tool frame.

    Raises:
        NotSupported: The robot has no closed-form solver in armkit.
    """
    fid = None if km is None else km.frame_id(frame)
    if dh is not None and (km is None or fid == km.tool_frame_id):
        if _is_planar(dh, 2):
            return partial(planar2, dh)
        if _is_planar(dh, 3):
            return partial(planar3, dh)
        if _is_puma(dh):
            return partial(puma, dh, packed=puma_constants(dh))
    if km is not None and fid is not None:
        solver = ThreeParallelSolver.from_model(km, fid)
        if solver is not None:
            return solver
    name = "a URDF robot" if dh is None else f"{dh.name!r}"
    raise NotSupported(
        f"no closed-form IK for {name}; armkit has it for two- and three-link planar arms, "
        "Puma560-type 6R arms with a spherical wrist (DH robots) and 6R arms with joints 2-4 "
        "parallel and axes 5-6 meeting (Universal Robots type); use robot.ik(...) instead"
    )


def closed_form_solver(km: KinematicModel) -> Callable[[SE3], list[AnalyticSolution]] | None:
    """The closed-form solver of a model's tool frame, or None (cached on the model).

    DH-based solvers use ``km.dh`` (set when the model came from a DH table); the UR-type
    solver reads the geometry off the model itself.
    """
    cache = km.cache
    key = ("analytic.closed_form", km.tool_frame_id)
    if key not in cache:
        try:
            cache[key] = solver_for(km.dh, km)
        except NotSupported:
            cache[key] = None
    return cache[key]


#: A closed-form solver in its fast form: 4x4 pose -> (names, joint rows as float tuples).
RowsSolver = Callable[[np.ndarray], tuple[list[str], list[tuple[float, ...]]]]


def closed_form_rows(km: KinematicModel) -> RowsSolver | None:
    """The fast form of :func:`closed_form_solver` (the rows, no wrapping), or None; cached.

    ``solve_ik`` uses it: the UR-type and Puma solvers produce their rows directly, the planar
    ones through their list form.
    """
    cache = km.cache
    key = ("analytic.closed_form_rows", km.tool_frame_id)
    if key not in cache:
        solver = closed_form_solver(km)
        cache[key] = None if solver is None else rows_form(solver)
    return cache[key]


def rows_form(solver: Callable[[SE3], list[AnalyticSolution]]) -> RowsSolver:
    """The fast form of a closed-form solver (armkit's own, or any pose -> solutions)."""
    if isinstance(solver, ThreeParallelSolver):
        return solver.solve_rows
    if isinstance(solver, partial) and solver.func is puma:
        (dh,) = solver.args
        packed = solver.keywords.get("packed")
        return partial(puma_rows, dh, packed=puma_constants(dh) if packed is None else packed)
    return partial(_rows_of, solver)


def _rows_of(
    solver: Callable[[SE3], list[AnalyticSolution]], M: np.ndarray
) -> tuple[list[str], list[tuple[float, ...]]]:
    sols = solver(SE3._trusted(M))
    return [s.name for s in sols], [tuple(s.q.tolist()) for s in sols]


def solve_analytic(
    km: KinematicModel,
    T: object,
    dh: DHRobot | None = None,
    within_limits: bool = True,
    *positional: Any,
    frame: str | None = None,
) -> list[AnalyticSolution]:
    """Every closed-form solution for ``T`` (SE3), optionally only those inside the limits.

    With ``within_limits`` (the default), each solution is given in joint coordinates inside
    the limits: every 2π copy of it that lies inside them (joints whose range is wider than
    one turn, or shifted past ±π, can give several; see
    :func:`armkit.ik.copies.copies_within_limits`), and none when some joint has no copy
    inside. Without it, the solver's own angles (wrapped into one turn) are returned.

    ``dh`` defaults to the model's own table (``km.dh``); for the tool frame with that table,
    the model's cached solver (:func:`closed_form_solver`) is used.

    Raises:
        NotSupported: No closed-form solver for this robot.
        InvalidInput: ``T`` is not an SE3.
    """
    if positional:
        (frame,) = by_keyword(positional, "solve_analytic", frame=(frame, None))
    km = as_model(km)
    if dh is not None and not isinstance(dh, DHRobot):
        raise InvalidInput(f"dh must be a DHRobot or None, got {type(dh).__name__}")
    dh = km.dh if dh is None else dh
    solver = None
    if dh is km.dh and km.frame_id(frame) == km.tool_frame_id:
        solver = closed_form_solver(km)
    if solver is None:
        solver = solver_for(dh, km, frame)  # raises NotSupported if there is none
    if not isinstance(T, SE3):
        raise InvalidInput(f"target must be an SE3, got {type(T).__name__}")
    sols = solver(T)
    if not within_limits:
        return sols
    return [AnalyticSolution(s.name, q) for s in sols for q in copies_within_limits(km, s.q)]
