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
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..errors import InvalidInput, NotSupported
from ..models.dh import DHRobot
from ..spatial import SE3
from .result import AnalyticSolution

_TOL = 1e-9
pi = math.pi
_IDENTITY = SE3.identity()


def _wrap(a: float) -> float:
    return (a + pi) % (2.0 * pi) - pi


def _base_tool_free(dh: DHRobot, T: SE3) -> np.ndarray:
    """``base⁻¹ T tool⁻¹`` as a 4x4 array."""
    M = T._T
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


def puma(dh: DHRobot, T: SE3) -> list[AnalyticSolution]:
    """The (up to) eight solutions of a Puma560-type arm for pose ``T`` (see module docstring).

    At a wrist singularity (q₅ = 0) only q₄ + q₆ is defined; q₄ is then 0. Joints whose range
    exceeds ±π (the Puma's q₄ and q₆) also reach each solution shifted by 2π; those copies
    are not listed.
    """
    L = dh.links
    d1, d3, d4, d6 = L[0].d, L[2].d, L[3].d, L[5].d
    a2, a3 = L[1].a, L[2].a
    M = _base_tool_free(dh, T)
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = M.tolist()
    px -= d6 * r02
    py -= d6 * r12
    pz -= d6 * r22
    r2 = px * px + py * py - d3 * d3
    if r2 < -_TOL:
        return []
    X0 = math.sqrt(max(r2, 0.0))
    Y = pz - d1
    Lw = math.hypot(a3, d4)
    gamma = math.atan2(d4, a3)
    atan2, cos, sin, hypot = math.atan2, math.cos, math.sin, math.hypot
    out: list[AnalyticSolution] = []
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
            out.append(
                AnalyticSolution(
                    f"{shoulder}-{elbow}-noflip",
                    np.array([q1w, q2w, q3, _wrap(phi), -theta, _wrap(psi)]),
                )
            )
            out.append(
                AnalyticSolution(
                    f"{shoulder}-{elbow}-flip",
                    np.array([q1w, q2w, q3, _wrap(phi + pi), theta, _wrap(psi + pi)]),
                )
            )
    return out


def solver_for(dh: DHRobot | None) -> Callable[[DHRobot, SE3], list[AnalyticSolution]]:
    """The closed-form solver matching a DH table.

    Raises:
        NotSupported: The robot has no closed-form solver in armkit.
    """
    if dh is not None:
        if _is_planar(dh, 2):
            return planar2
        if _is_planar(dh, 3):
            return planar3
        if _is_puma(dh):
            return puma
    name = "a URDF robot" if dh is None else f"{dh.name!r}"
    raise NotSupported(
        f"no closed-form IK for {name}; armkit has it for two- and three-link planar arms and "
        "Puma560-type 6R arms with a spherical wrist (DH robots); use robot.ik(...) instead"
    )


def solve_analytic(
    dh: DHRobot | None, T: object, lower: np.ndarray, upper: np.ndarray, within_limits: bool = True
) -> list[AnalyticSolution]:
    """Every closed-form solution for ``T`` (SE3), optionally only those inside the limits.

    Raises:
        NotSupported: No closed-form solver for this robot.
        InvalidInput: ``T`` is not an SE3.
    """
    solver = solver_for(dh)
    if not isinstance(T, SE3):
        raise InvalidInput(f"target must be an SE3, got {type(T).__name__}")
    sols = solver(dh, T)  # type: ignore[arg-type]
    if not within_limits:
        return sols
    return [s for s in sols if np.all(s.q >= lower) and np.all(s.q <= upper)]
