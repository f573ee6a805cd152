"""IK along a densely sampled pose path: one warm-started Gauss-Newton step per sample.

The poses of a sampled path move little from one sample to the next, so the previous
solution is within a step or two of the next one. This loop keeps everything that does not
change between samples (model, data, limits, the last FK and Jacobian) and is several times
cheaper per sample than independent :func:`~armkit.ik.solve_ik` calls. Limits are hard, as
there: a step that would cross one is replaced by the box-constrained QP solution.
"""

from __future__ import annotations

import math
from typing import Any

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
    fid = km.frame_id(frame)
    N = len(targets)
    Q = np.empty((N, km.nq))
    pe_out = np.empty(N)
    re_out = np.empty(N)
    it_out = np.zeros(N, dtype=int)
    Tinv = _inverses(targets)
    step = _Stepper(km, fid, damping)
    q = np.array(q0, dtype=float)
    q_prev = q
    M, J = step.linearize(q)
    for k in range(N):
        if k:  # linear predictor: the next solution is about q + (q - q_prev), second-order close
            q_prev, q = q, (q + (q - q_prev)).clip(km.lower, km.upper)
            M, J = step.linearize(q)
        Mt_inv = pin.SE3(Tinv[k])
        it = 0
        while True:
            Me = Mt_inv * M
            e = pin.log6(Me).vector
            t, w = Me.translation, e[3:]
            pe, re = math.sqrt(t.dot(t)), math.sqrt(w.dot(w))
            if (pe <= position_tolerance and re <= rotation_tolerance) or it >= max_iterations:
                break
            q = step.solve(q, Me, J, e)
            it += 1
            M, J = step.linearize(q)
        Q[k] = q
        pe_out[k], re_out[k] = pe, re
        it_out[k] = it
        if stop_on_failure and (pe > position_tolerance or re > rotation_tolerance):
            Q[k + 1 :] = np.nan  # the rest was not attempted
            pe_out[k + 1 :] = np.inf
            re_out[k + 1 :] = np.inf
            break
    return Q, pe_out, re_out, it_out


def _inverses(targets: np.ndarray) -> np.ndarray:
    """The inverses of (N, 4, 4) rigid transforms at once: ``[Rᵀ, -Rᵀ p]``."""
    Tinv = np.empty_like(targets)
    Rt = np.transpose(targets[:, :3, :3], (0, 2, 1))
    Tinv[:, :3, :3] = Rt
    Tinv[:, :3, 3] = -np.einsum("kij,kj->ki", Rt, targets[:, :3, 3])
    Tinv[:, 3] = (0.0, 0.0, 0.0, 1.0)
    return Tinv


class _Stepper:
    """The frame's pose and Jacobian at q, and the damped Gauss-Newton step inside the limits.

    The step minimises ``|e + A dq|² + damping |dq|²`` with ``A = Jlog6(T_target⁻¹ T) J``
    (the errors here are tiny: a constant small damping suffices), through the box QP
    :func:`~armkit.ik.qp.bounded_step` when it would cross a limit.
    """

    def __init__(self, km: KinematicModel, fid: int, damping: float):
        self.model, self.data, self.fid = km.model, km.data, fid
        self.lo, self.hi = km.lower, km.upper
        self.one = km.nv == 1
        self.D = damping * np.eye(km.nv)

    def linearize(self, q: np.ndarray) -> tuple[Any, np.ndarray]:
        """(the frame's placement, its LOCAL Jacobian (6, nv)) at q."""
        model, data, fid = self.model, self.data, self.fid
        pin.computeJointJacobians(model, data, q)
        M = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
        return M, (J.reshape(6, 1) if self.one else J)

    def solve(self, q: np.ndarray, Me: Any, J: np.ndarray, e: np.ndarray) -> np.ndarray:
        """The configuration after one step from q (``Me = T_target⁻¹ T(q)``, ``e = log6``)."""
        A = pin.Jlog6(Me) @ J
        H = A.T @ A
        H += self.D
        return bounded_step(H, A.T @ e, q, self.lo, self.hi)
