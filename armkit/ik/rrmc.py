r"""Resolved-rate motion control (Whitney 1969; Corke, *RVC* §8.4): :math:`\dot q = J(q)^{-1} v`.

Each step asks for the spatial velocity that closes a fraction of the pose error per second,

.. math:: v = k \begin{bmatrix} p^* - p \\ \log(R^* R^\top) \end{bmatrix}
   \quad (\text{world axes, saturated at the speed limits}),

and maps it to joint rates with the damped pseudo-inverse
:math:`J^\top (J J^\top + \lambda^2 I)^{-1}`, where the damping grows as the manipulability
:math:`w` falls below a threshold :math:`w_0` (Nakamura & Hanafusa 1986):
:math:`\lambda^2 = \lambda_{max}^2 (1 - (w / w_0)^2)` for :math:`w < w_0`, else 0. The arm has
arrived when the position error is below ``position_tolerance`` [m] *and* the rotation error
below ``rotation_tolerance`` [rad], each in its own unit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from .._validation import as_scalar
from ..errors import InvalidInput
from ..models.model import KinematicModel, as_model
from ..spatial import SE3


@dataclass(frozen=True)
class RRMCStep:
    """One control step.

    Attributes:
        q: Configuration after the step.
        qd: Joint rates applied [rad/s or m/s].
        position_error: Distance to the goal before the step [m].
        rotation_error: Rotation angle to the goal before the step [rad].
        manipulability: Product of J's singular values before the step (Yoshikawa's measure
            for arms with six or more joints).
        damping: λ² used in the pseudo-inverse.
        at_limit: True if a joint limit shortened the step.
        arrived: Both errors are within their tolerances (before the step).
    """

    q: np.ndarray
    qd: np.ndarray
    position_error: float
    rotation_error: float
    manipulability: float
    damping: float
    at_limit: bool
    arrived: bool


@dataclass(frozen=True)
class RRMCResult:
    """A closed-loop run: histories are (N,) or (N, nq), one row per step.

    Attributes:
        t: Times [s].
        q: Configurations.
        position_error: [m].
        rotation_error: [rad].
        manipulability: Yoshikawa measure.
        arrived: True if the goal was reached.
        steps: Number of steps taken.
    """

    t: np.ndarray
    q: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    manipulability: np.ndarray
    arrived: bool
    steps: int


class ResolvedRateController:
    """Step a robot toward a goal pose with the resolved-rate law.

    Args:
        km: The model.
        goal: ``T_world_goal``.
        frame: Controlled frame (None: the tool frame).
        gain: Error fraction closed per second, k [1/s].
        dt: Control period [s].
        max_linear_speed: Saturation of the commanded linear speed [m/s].
        max_angular_speed: Saturation of the commanded angular speed [rad/s].
        position_tolerance: Arrival threshold on the position error [m].
        rotation_tolerance: Arrival threshold on the rotation error [rad].
        manipulability_threshold: w₀ below which damping starts.
        max_damping: λ²_max, reached at w = 0.

    Raises:
        InvalidInput: A non-positive gain, period, speed or tolerance, or a goal that is not SE3.
    """

    def __init__(
        self,
        km: KinematicModel,
        goal: SE3,
        *,
        frame: str | None = None,
        gain: float = 2.0,
        dt: float = 0.01,
        max_linear_speed: float = 0.5,
        max_angular_speed: float = 1.5,
        position_tolerance: float = 1e-3,
        rotation_tolerance: float = 1e-2,
        manipulability_threshold: float = 0.02,
        max_damping: float = 0.01,
    ):
        if not isinstance(goal, SE3):
            raise InvalidInput(f"goal must be an SE3, got {type(goal).__name__}")
        vals = {
            "gain": gain,
            "dt": dt,
            "max_linear_speed": max_linear_speed,
            "max_angular_speed": max_angular_speed,
            "position_tolerance": position_tolerance,
            "rotation_tolerance": rotation_tolerance,
        }
        v = {k: as_scalar(x, k) for k, x in vals.items()}
        for k, x in v.items():
            if x <= 0:
                raise InvalidInput(f"{k} must be > 0, got {x}")
        w0 = as_scalar(manipulability_threshold, "manipulability_threshold")
        lmax = as_scalar(max_damping, "max_damping")
        if w0 < 0 or lmax < 0:
            raise InvalidInput("manipulability_threshold and max_damping must be >= 0")
        self.km = km = as_model(km)
        self.goal = goal
        self.fid = km.frame_id(frame)
        self.gain, self.dt = v["gain"], v["dt"]
        self.vmax, self.wmax = v["max_linear_speed"], v["max_angular_speed"]
        self.tol_p, self.tol_r = v["position_tolerance"], v["rotation_tolerance"]
        self.w0, self.lmax = w0, lmax

    def step(self, q: ArrayLike) -> RRMCStep:
        """One control step from ``q``."""
        km = self.km
        qv = np.array(km.check_q(q))
        model, data, fid = km.model, km.data, self.fid
        pin.computeJointJacobians(model, data, qv)
        M = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED).reshape(6, -1)
        p, R = M.translation, M.rotation
        Tg = self.goal._T
        dp = Tg[:3, 3] - p
        dw = pin.log3(Tg[:3, :3] @ R.T)
        pe, re = float(np.linalg.norm(dp)), float(np.linalg.norm(dw))
        # product of J's singular values: Yoshikawa's sqrt(det(J Jᵀ)) for nv >= 6, and the
        # volume of the reachable velocity set for arms with fewer joints
        w = float(np.prod(np.linalg.svd(J, compute_uv=False)))
        arrived = pe <= self.tol_p and re <= self.tol_r
        if arrived:
            return RRMCStep(qv, np.zeros(km.nv), pe, re, w, 0.0, False, True)
        v = self.gain * dp
        om = self.gain * dw
        nv_, nw_ = float(np.linalg.norm(v)), float(np.linalg.norm(om))
        if nv_ > self.vmax:
            v *= self.vmax / nv_
        if nw_ > self.wmax:
            om *= self.wmax / nw_
        lam2 = self.lmax * (1.0 - (w / self.w0) ** 2) if w < self.w0 else 0.0
        JJt = J @ J.T
        JJt[np.diag_indices(6)] += lam2 + 1e-12
        qd = J.T @ np.linalg.solve(JJt, np.concatenate([v, om]))
        q_next = qv + qd * self.dt
        at_limit = not km.within_limits(q_next)
        if at_limit:  # shorten the step so every joint stays inside its range
            with np.errstate(divide="ignore", invalid="ignore"):
                room = np.where(
                    qd > 0, (km.upper - qv) / (qd * self.dt), (km.lower - qv) / (qd * self.dt)
                )
            room = np.where(np.isfinite(room) & (qd != 0), room, np.inf)
            frac = float(np.clip(np.min(room), 0.0, 1.0))
            qd = qd * frac
            q_next = np.clip(qv + qd * self.dt, km.lower, km.upper)
        return RRMCStep(q_next, qd, pe, re, w, lam2, at_limit, False)

    def run(self, q0: ArrayLike, max_steps: int = 2000) -> RRMCResult:
        """Step from ``q0`` until arrival or ``max_steps``; the histories include the start.

        Raises:
            InvalidInput: Bad ``q0`` or ``max_steps`` (the message says which, and what is allowed).
        """
        if not isinstance(max_steps, int) or max_steps < 1:
            raise InvalidInput(f"max_steps must be a positive integer, got {max_steps!r}")
        q = np.array(self.km.check_q(q0, "q0"))
        qs, pes, res, ws = [], [], [], []
        arrived = False
        k = 0
        for k in range(max_steps + 1):
            st = self.step(q)
            qs.append(q)
            pes.append(st.position_error)
            res.append(st.rotation_error)
            ws.append(st.manipulability)
            if st.arrived:
                arrived = True
                break
            if k == max_steps:
                break
            q = st.q
        n = len(qs)
        return RRMCResult(
            t=np.arange(n) * self.dt,
            q=np.array(qs),
            position_error=np.array(pes),
            rotation_error=np.array(res),
            manipulability=np.array(ws),
            arrived=arrived,
            steps=k,
        )
