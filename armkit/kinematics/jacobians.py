r"""Geometric and analytical Jacobians, and their time derivative.

Rows are ordered ``[v; ω]``. ``reference="world"`` is the velocity of the frame origin in world
axes (Pinocchio ``LOCAL_WORLD_ALIGNED``, Corke's ``jacob0``); ``reference="local"`` the same
twist in the frame's own axes (Pinocchio ``LOCAL``, Corke's ``jacobe``).

The analytical Jacobian keeps the linear rows and maps the world angular velocity onto the
rates of an orientation representation, :math:`\dot\Gamma = B(\Gamma)^{-1} \omega`:

* ``"rpy"``: ZYX roll-pitch-yaw, ``R = Rz(y) Ry(p) Rx(r)``,
  :math:`B = [R_z R_y e_x,\; R_z e_y,\; e_z]`, singular at ``cos p = 0``.
* ``"euler"``: ZYZ Euler angles, ``R = Rz(φ) Ry(θ) Rz(ψ)``,
  :math:`B = [e_z,\; R_z(φ) e_y,\; R_z(φ) R_y(θ) e_z]`, singular at ``sin θ = 0``.
* ``"exp"``: the rotation vector ``r = log R``, :math:`B = J_l(r)` (left Jacobian of SO(3)),
  with :math:`J_l^{-1} = I - \tfrac12 [r]_\times + c(θ) [r]_\times^2`,
  :math:`c = \tfrac{1}{θ^2} - \tfrac{1 + \cos θ}{2 θ \sin θ}`;
  undefined at θ = π, where ``log`` jumps.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._validation import as_scalar, check_choice
from ..errors import SingularityError
from ..models.model import KinematicModel, as_model
from ..spatial import SO3
from ..spatial._math import skew, so3_log

Reference = Literal["world", "local"]
Representation = Literal["rpy", "euler", "exp"]

_REFS = {"world": pin.LOCAL_WORLD_ALIGNED, "local": pin.LOCAL}
_ndarray = np.ndarray
_F64 = np.dtype(np.float64)
_isfinite = math.isfinite
_frame_jacobian = pin.computeFrameJacobian
_LWA = pin.LOCAL_WORLD_ALIGNED
_LOCAL = pin.LOCAL
#: Default distance from a representation singularity (|det B| or π - θ) that raises.
SINGULARITY_TOL = 1e-6


def _ref(reference: str) -> pin.ReferenceFrame:
    rf = _REFS.get(reference) if isinstance(reference, str) else None
    if rf is None:
        check_choice(reference, list(_REFS), "reference")
    return rf


def jacobian(
    km: KinematicModel,
    q: ArrayLike,
    *positional: Any,
    frame: str | None = None,
    reference: Reference = "world",
) -> np.ndarray:
    """Geometric Jacobian (6, nv), rows ``[v; ω]``, so that ``[v; ω] = J(q) q̇``.

    Raises:
        InvalidInput: Bad ``q`` or ``reference``.
        FrameNotFound: Unknown frame.
    """
    if positional:
        frame, reference = by_keyword(
            positional, "jacobian", frame=(frame, None), reference=(reference, "world")
        )
    if km.__class__ is not KinematicModel:
        km = as_model(km)
    if not (
        q.__class__ is _ndarray
        and q.dtype is _F64
        and q.shape == km._shape
        and _isfinite(sum(q.tolist()))
    ):
        q = km.check_q(q)
    rf = _REFS.get(reference) if reference.__class__ is str else None
    if rf is None:
        rf = _ref(reference)
    fid = km.tool_frame_id if frame is None else km.frame_id(frame)
    J = _frame_jacobian(km.model, km.data, q, fid, rf)
    if km.nv == 1:  # eigenpy returns a 6x1 matrix as a (6,) vector; keep (6, nv) always
        J = J.reshape(6, 1)
    return J


def jacobian_batch(
    km: KinematicModel,
    Q: ArrayLike,
    *positional: Any,
    frame: str | None = None,
    reference: Reference = "world",
) -> np.ndarray:
    """Geometric Jacobians for each row of ``Q`` (N, nq), as an (N, 6, nv) array.

    Raises:
        InvalidInput: Bad ``Q`` or ``reference``.
        FrameNotFound: Unknown frame.
    """
    if positional:
        frame, reference = by_keyword(
            positional, "jacobian_batch", frame=(frame, None), reference=(reference, "world")
        )
    km = as_model(km)
    Qv = km.check_Q(Q)
    rf = _ref(reference)
    fid = km.frame_id(frame)
    model, data = km.model, km.data
    out = np.empty((Qv.shape[0], 6, km.nv))
    f = pin.computeFrameJacobian
    for i, qi in enumerate(Qv):
        out[i] = f(model, data, qi, fid, rf).reshape(6, -1)
    return out


def rate_matrix(R: np.ndarray, representation: str, tol: float = SINGULARITY_TOL) -> np.ndarray:
    """``B⁻¹`` for the orientation ``R``: maps world ω to the representation's rates.

    Raises:
        SingularityError: ``R`` is within ``tol`` of the representation's singularity.
        InvalidInput: Unknown representation, or ``R`` not a rotation matrix.
    """
    check_choice(representation, ["rpy", "euler", "exp"], "representation")
    R = SO3.from_matrix(R).as_matrix() if not isinstance(R, SO3) else R.as_matrix()
    tol = as_scalar(tol, "tol")
    if representation == "rpy":
        _, p, y = SO3._trusted(R).as_rpy()
        cp, sp, cy, sy = math.cos(p), math.sin(p), math.cos(y), math.sin(y)
        if abs(cp) < tol:
            raise SingularityError(
                f"RPY rates are undefined at pitch = {p:.6g} rad (cos(pitch) = {cp:.3g}, gimbal "
                f"lock at ±π/2); use representation='exp' or the geometric Jacobian",
                value=p,
            )
        B = np.array([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])
        return np.linalg.inv(B)
    if representation == "euler":
        phi, th, _ = SO3._trusted(R).as_euler("ZYZ")
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
        if abs(st) < tol:
            raise SingularityError(
                f"ZYZ Euler rates are undefined at theta = {th:.6g} rad (sin(theta) = {st:.3g}, "
                "singular at 0 and π); use representation='rpy' or 'exp'",
                value=th,
            )
        B = np.array([[0.0, -sf, cf * st], [0.0, cf, sf * st], [1.0, 0.0, ct]])
        return np.linalg.inv(B)
    if representation == "exp":
        r = so3_log(R)
        theta = float(np.linalg.norm(r))
        if math.pi - theta < tol:
            raise SingularityError(
                f"rotation-vector rates are undefined at angle {theta:.6g} rad (log R jumps at "
                "π); use representation='rpy' or the geometric Jacobian",
                value=theta,
            )
        K = skew(r)
        if theta < 1e-4:
            c = 1.0 / 12.0 + theta * theta / 720.0
        else:
            c = 1.0 / (theta * theta) - (1.0 + math.cos(theta)) / (2.0 * theta * math.sin(theta))
        return np.eye(3) - 0.5 * K + c * (K @ K)
    check_choice(representation, ["rpy", "euler", "exp"], "representation")
    raise AssertionError("unreachable")  # pragma: no cover


def jacobian_analytical(
    km: KinematicModel,
    q: ArrayLike,
    representation: Representation = "rpy",
    *positional: Any,
    frame: str | None = None,
    tol: float = SINGULARITY_TOL,
) -> np.ndarray:
    """Analytical Jacobian (6, nv) for an orientation representation.

    Rows 0-2 are the world linear velocity (as the geometric Jacobian), rows 3-5 the rates of
    the representation's angles (see the module docstring).

    Raises:
        SingularityError: At a representation singularity (the message names it).
        InvalidInput: Bad ``q`` or representation.
        FrameNotFound: Unknown frame.
    """
    if positional:
        frame, tol = by_keyword(
            positional, "jacobian_analytical", frame=(frame, None), tol=(tol, SINGULARITY_TOL)
        )
    km = as_model(km)
    qv = km.check_q(q)
    check_choice(representation, ["rpy", "euler", "exp"], "representation")
    fid = km.frame_id(frame)
    J = pin.computeFrameJacobian(km.model, km.data, qv, fid, pin.LOCAL_WORLD_ALIGNED).reshape(6, -1)
    R = km.data.oMf[fid].rotation
    J[3:] = rate_matrix(np.array(R), representation, tol) @ J[3:]
    return J


def jacobian_dot(
    km: KinematicModel,
    q: ArrayLike,
    qd: ArrayLike,
    *positional: Any,
    frame: str | None = None,
    reference: Reference = "world",
) -> np.ndarray:
    """Time derivative ``dJ/dt`` (6, nv) of :func:`jacobian` along joint velocity ``qd``.

    Raises:
        InvalidInput: Bad ``q``, ``qd`` or ``reference``.
        FrameNotFound: Unknown frame.
    """
    if positional:
        frame, reference = by_keyword(
            positional, "jacobian_dot", frame=(frame, None), reference=(reference, "world")
        )
    km = as_model(km)
    qv = km.check_q(q)
    vd = km.check_q(qd, "qd")
    rf = _ref(reference)
    fid = km.frame_id(frame)
    model, data = km.model, km.data
    pin.computeJointJacobiansTimeVariation(model, data, qv, vd)
    pin.updateFramePlacement(model, data, fid)
    return pin.getFrameJacobianTimeVariation(model, data, fid, rf).reshape(6, -1)
