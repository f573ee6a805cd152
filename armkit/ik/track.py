"""IK along a densely sampled pose path: one warm-started Gauss-Newton step per sample.

The poses of a sampled path move little from one sample to the next, so the previous
solution is within a step or two of the next one. This loop keeps everything that does not
change between samples (model, data, limits, the last FK and Jacobian) and is several times
cheaper per sample than independent :func:`~armkit.ik.solve_ik` calls. Limits are hard, as
there: a step that would cross one is replaced by the box-constrained QP solution.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..models.model import KinematicModel
from .qp import bounded_step


def track_poses(
    km: KinematicModel,
    targets: np.ndarray,
    q0: np.ndarray,
    *,
    frame: str | None = None,
    position_tolerance: float = 1e-7,
    rotation_tolerance: float = 1e-7,
    max_iterations: int = 30,
    damping: float = 1e-10,
    stop_on_failure: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Solve IK for each pose of ``targets`` (N, 4, 4) in order, warm-starting from the last.

    Returns:
        ``(Q, position_error, rotation_error, iterations)``: (N, nq) solutions inside the
        limits and, per sample, the final errors [m], [rad] (from the FK of the returned q)
        and the iterations used. With ``stop_on_failure``, the samples after the first one
        that misses a tolerance are not attempted (NaN configurations, infinite errors).
    """
    model, data = km.model, km.data
    fid = km.frame_id(frame)
    lo, hi = km.lower, km.upper
    n = km.nv
    cjj, upd, gfj, log6, jlog6 = (
        pin.computeJointJacobians,
        pin.updateFramePlacement,
        pin.getFrameJacobian,
        pin.log6,
        pin.Jlog6,
    )
    LOCAL = pin.LOCAL
    sqrt = math.sqrt
    N = len(targets)
    Q = np.empty((N, km.nq))
    pe_out = np.empty(N)
    re_out = np.empty(N)
    it_out = np.zeros(N, dtype=int)
    q = np.array(q0, dtype=float)
    one = n == 1
    # inverses of all targets at once: [Rᵀ, -Rᵀ p]
    Tinv = np.empty_like(targets)
    Rt = np.transpose(targets[:, :3, :3], (0, 2, 1))
    Tinv[:, :3, :3] = Rt
    Tinv[:, :3, 3] = -np.einsum("kij,kj->ki", Rt, targets[:, :3, 3])
    Tinv[:, 3] = (0.0, 0.0, 0.0, 1.0)
    SE3p = pin.SE3
    cjj(model, data, q)
    M = upd(model, data, fid)
    J = gfj(model, data, fid, LOCAL)
    if one:
        J = J.reshape(6, 1)
    D = damping * np.eye(n)
    q_prev = None
    for k in range(N):
        Mt_inv = SE3p(Tinv[k])
        it = 0
        if q_prev is not None:
            # linear predictor: the next solution is about q + (q - q_prev), second-order close
            xp = q + (q - q_prev)
            xpc = xp.clip(lo, hi)
            q_prev = q
            q = xpc
            cjj(model, data, q)
            M = upd(model, data, fid)
            J = gfj(model, data, fid, LOCAL)
            if one:
                J = J.reshape(6, 1)
        else:
            q_prev = q
        while True:
            Me = Mt_inv * M
            e = log6(Me).vector
            t = Me.translation
            w = e[3:]
            pe, re = sqrt(t.dot(t)), sqrt(w.dot(w))
            if (pe <= position_tolerance and re <= rotation_tolerance) or it >= max_iterations:
                break
            A = jlog6(Me) @ J
            H = A.T @ A
            H += D  # the errors here are tiny: a constant small damping suffices
            g = A.T @ e
            xc = bounded_step(H, g, q, lo, hi)
            q = xc
            it += 1
            cjj(model, data, q)
            M = upd(model, data, fid)
            J = gfj(model, data, fid, LOCAL)
            if one:
                J = J.reshape(6, 1)
        Q[k] = q
        pe_out[k], re_out[k] = pe, re
        if stop_on_failure and (pe > position_tolerance or re > rotation_tolerance):
            Q[k + 1 :] = np.nan  # the rest was not attempted
            pe_out[k + 1 :] = np.inf
            re_out[k + 1 :] = np.inf
            it_out[k] = it
            break
        it_out[k] = it
    return Q, pe_out, re_out, it_out
