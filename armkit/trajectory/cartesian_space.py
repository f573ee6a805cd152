r"""Cartesian motion: straight lines and shortest-arc rotations, timed on one path parameter.

Between two poses the frame origin moves on the straight line and the rotation by slerp along
the shortest arc, both driven by one parameter :math:`s \in [0, 1]`. Ruckig times a single
scalar :math:`\sigma = s\,\ell` with
:math:`\ell = \max(|\Delta p| / v_{lin}, |\Delta\theta| / v_{ang})`
under the limits :math:`\dot\sigma \le 1`,
:math:`\ddot\sigma \le \min(a_{lin}/v_{lin}, a_{ang}/v_{ang})`,
:math:`\dddot\sigma \le \min(j_{lin}/v_{lin}, j_{ang}/v_{ang})`; since
:math:`|\Delta p| / \ell \le v_{lin}` (and likewise for the angle), every linear and angular
velocity, acceleration and jerk along the path stays within its own limit. Timing one scalar
keeps the motion on the line (multi-DoF phase synchronisation would fall back to time
synchronisation and bend it). The motion stops at each Cartesian waypoint, where the path
has a corner.

Every sample is then solved by IK warm-started from the previous sample
(:func:`armkit.ik.track.track_poses`), so the arm stays on one branch. Where a joint would
exceed its speed limit (near a singularity) the whole path is slowed down uniformly and
re-solved, and the result says so.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_scalar
from ..errors import InvalidInput, TrajectoryError
from ..ik.track import track_poses
from ..robot import Robot
from ..spatial import SE3
from ..spatial._math import skew, so3_log
from . import ruckig_
from .core import Piece, Trajectory, check_dt, hermite_evaluator, time_grid


@dataclass(frozen=True)
class CartesianTrajectory:
    """A timed Cartesian path and the joint trajectory that follows it.

    Attributes:
        t: Sample times [s].
        poses: One SE3 per sample (the commanded pose).
        joint: The :class:`Trajectory` in joint space (IK of every sample).
        position_error: (N,) IK position error per sample [m].
        rotation_error: (N,) IK rotation error per sample [rad].
        retimed: True if the path was slowed down to respect joint speed limits.
        slowdown: Factor by which the path's speed limits were divided (1 if not retimed).
        segments: Duration of each Cartesian segment [s].
    """

    t: np.ndarray
    poses: list[SE3] = field(repr=False)
    joint: Trajectory = field(repr=False)
    position_error: np.ndarray = field(repr=False)
    rotation_error: np.ndarray = field(repr=False)
    retimed: bool
    slowdown: float
    segments: tuple[float, ...]

    @property
    def duration(self) -> float:
        """Total duration [s]."""
        return float(self.t[-1])

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) commanded positions [m]."""
        return np.array([T._T[:3, 3] for T in self.poses])


def _batch_slerp(R0: np.ndarray, w: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``R0 exp(s w)`` for every s, (M, 3, 3), by Rodrigues' formula."""
    theta = float(np.linalg.norm(w))
    M = len(s)
    if theta < 1e-15:
        return np.broadcast_to(R0, (M, 3, 3)).copy()
    K = skew(w / theta)
    K2 = K @ K
    ang = s * theta
    E = (
        np.eye(3)[None]
        + np.sin(ang)[:, None, None] * K[None]
        + (1 - np.cos(ang))[:, None, None] * K2[None]
    )
    return R0[None] @ E


def cartesian(
    robot: Robot,
    q_start: ArrayLike,
    T_goal: SE3,
    *,
    max_linear_velocity: float,
    max_linear_acceleration: float,
    max_linear_jerk: float,
    max_angular_velocity: float,
    max_angular_acceleration: float,
    max_angular_jerk: float,
    waypoints: list[SE3] | None = None,
    dt: float = 0.001,
    frame: str | None = None,
    ik_tolerance: float = 1e-7,
    max_retime: int = 6,
    scene: Any = None,
) -> CartesianTrajectory:
    """A straight-line, shortest-arc Cartesian motion from the pose at ``q_start`` to ``T_goal``.

    Args:
        robot: The robot.
        q_start: (nq,) start configuration; the path starts at its FK.
        T_goal: Final pose of the frame.
        max_linear_velocity: Speed limit of the frame origin [m/s].
        max_linear_acceleration: Its acceleration limit [m/s²].
        max_linear_jerk: Its jerk limit [m/s³].
        max_angular_velocity: Angular speed limit [rad/s].
        max_angular_acceleration: Angular acceleration limit [rad/s²].
        max_angular_jerk: Angular jerk limit [rad/s³].
        waypoints: Poses to pass through (the motion stops at each: the path has corners).
        dt: Sampling period [s]; IK is solved at every sample.
        frame: Controlled frame (None: the tool frame).
        ik_tolerance: IK tolerance at every sample, on position [m] and rotation [rad].
        max_retime: How many times the path may be slowed down for joint speed limits.
        scene: Check every sample for collision with this scene (see below); None: no check.

    Returns:
        A :class:`CartesianTrajectory`.

    With ``scene`` (an :class:`armkit.Scene`; pass an empty one for self-collision only),
    every sample is checked for collision, and a motion that collides raises a
    :class:`TrajectoryError` naming the first sample's time and pair (``details`` has
    ``t``, ``index``, ``q`` and ``pairs``) instead of being returned.

    Raises:
        InvalidInput: Bad limits or poses.
        TrajectoryError: IK fails at some sample (the pose leaves the workspace or the limits
            block it), or joint speed limits cannot be met after ``max_retime`` slow-downs.
    """
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be a Robot, got {type(robot).__name__}")
    km = robot.model
    q0 = np.array(km.check_q(q_start, "q_start"))
    if not km.within_limits(q0):
        raise InvalidInput("q_start is outside the joint limits")
    lim = _limits(
        max_linear_velocity=max_linear_velocity,
        max_linear_acceleration=max_linear_acceleration,
        max_linear_jerk=max_linear_jerk,
        max_angular_velocity=max_angular_velocity,
        max_angular_acceleration=max_angular_acceleration,
        max_angular_jerk=max_angular_jerk,
    )
    dt = check_dt(dt)
    tol = as_scalar(ik_tolerance, "ik_tolerance")
    poses = _poses(robot.fk(q0, frame=frame), waypoints, T_goal)
    vlin, vang = lim["max_linear_velocity"], lim["max_angular_velocity"]
    # one path parameter s: its acceleration and jerk bounds are the tighter of the two
    a_s = min(lim["max_linear_acceleration"] / vlin, lim["max_angular_acceleration"] / vang)
    j_s = min(lim["max_linear_jerk"] / vlin, lim["max_angular_jerk"] / vang)
    qd_max = robot.velocity_limit
    slow = 1.0
    for _ in range(max_retime + 1):
        t, Ts, segs = _sample_path(poses, vlin, vang, a_s, j_s, slow, dt)
        Q, pe, re = _joint_path(km, t, Ts, q0, frame, tol)
        qd = np.gradient(Q, t, axis=0)
        ratio = float(np.max(np.abs(qd) / qd_max))  # qd_max is inf where the URDF gives none
        if ratio <= 1.0:
            break
        slow *= ratio * 1.05
    else:
        raise TrajectoryError(
            f"joint speed limits still exceeded after {max_retime} slow-downs (factor {slow:.3g}); "
            "the path passes too close to a singularity"
        )
    if scene is not None:
        _check_samples(robot, t, Q, scene)
    joint_traj = Trajectory(
        [Piece(0.0, float(t[-1]), hermite_evaluator(t, Q, qd))],
        dt,
        limits={"q": robot.qlim, "qd": qd_max},
        joint_names=robot.joint_names,
        info={"qdd_samples": np.gradient(qd, t, axis=0)},
    )
    return CartesianTrajectory(
        t=t,
        poses=[SE3._trusted(T.copy()) for T in Ts],
        joint=joint_traj,
        position_error=pe,
        rotation_error=re,
        retimed=slow != 1.0,
        slowdown=slow,
        segments=tuple(segs),
    )


def _limits(**given: float) -> dict[str, float]:
    """The Cartesian limits by name, each a positive number.

    Raises:
        InvalidInput: A limit that is not a number > 0.
    """
    out = {}
    for name, v in given.items():
        x = as_scalar(v, name)
        if x <= 0:
            raise InvalidInput(f"{name} must be > 0, got {x}")
        out[name] = x
    return out


def _poses(start: SE3, waypoints: list[SE3] | None, T_goal: SE3) -> list[SE3]:
    """The corners of the path: the start pose, the waypoints and the goal.

    Raises:
        InvalidInput: A waypoint or goal that is not an SE3.
    """
    if not isinstance(T_goal, SE3):
        raise InvalidInput(f"T_goal must be an SE3, got {type(T_goal).__name__}")
    poses = [start]
    for k, W in enumerate(waypoints or []):
        if not isinstance(W, SE3):
            raise InvalidInput(f"waypoints[{k}] must be an SE3, got {type(W).__name__}")
        poses.append(W)
    poses.append(T_goal)
    return poses


def _joint_path(
    km: Any, t: np.ndarray, Ts: Any, q0: np.ndarray, frame: str | None, tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Q, position errors, rotation errors): IK at every sample, warm-started.

    Raises:
        TrajectoryError: A sample whose IK error exceeds ``tol`` (the first is named).
    """
    Q, pe, re, _ = track_poses(
        km, Ts, q0, frame=frame, position_tolerance=tol, rotation_tolerance=tol
    )
    bad = np.flatnonzero((pe > tol) | (re > tol))
    if len(bad):
        k = int(bad[0])
        raise TrajectoryError(
            f"IK fails along the Cartesian path at t = {t[k]:.4g} s (sample {k}): error "
            f"{pe[k]:.3g} m / {re[k]:.3g} rad; the path leaves the workspace or the joint "
            "limits block it",
            details={"sample": k, "t": t[k], "pose": SE3._trusted(Ts[k].copy())},
        )
    return Q, pe, re


def _check_samples(robot: Robot, t: np.ndarray, Q: np.ndarray, scene: Any) -> None:
    """Raise at the first sample in collision (self or scene), with its time and pair."""
    hit = robot.in_collision_batch(Q, scene=scene)
    if hit.any():
        k = int(np.argmax(hit))
        pairs = robot.collisions(Q[k], scene=scene)
        raise TrajectoryError(
            f"the Cartesian motion is in collision at t = {t[k]:.4g} s (sample {k}): "
            f"{pairs[0] if pairs else 'self-collision'}",
            details={"t": float(t[k]), "index": k, "q": Q[k].copy(), "pairs": pairs},
        )


def _sample_path(
    poses: list[SE3], vlin: float, vang: float, a_s: float, j_s: float, slow: float, dt: float
) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """Sample times, (N, 4, 4) poses and segment durations of the piecewise path."""
    seg_ev: list[tuple[float, float, Any, float, SE3, SE3]] = []
    t0 = 0.0
    segs = []
    one = np.ones(1)
    for A, B in itertools.pairwise(poses):
        dp = float(np.linalg.norm(B._T[:3, 3] - A._T[:3, 3]))
        dth = float(np.linalg.norm(so3_log(A._T[:3, :3].T @ B._T[:3, :3])))
        ell = max(dp / vlin, dth / vang)
        if ell <= 1e-12:
            continue
        tr = ruckig_.state_to_state(
            np.zeros(1),
            np.zeros(1),
            np.zeros(1),
            ell * one,
            np.zeros(1),
            np.zeros(1),
            one / slow,
            a_s * one / slow**2,
            j_s * one / slow**3,
        )
        d = ruckig_.duration(tr)
        seg_ev.append((t0, d, ruckig_.evaluator(tr), ell, A, B))
        segs.append(d)
        t0 += d
    if not seg_ev:
        raise InvalidInput("the goal equals the start pose (and every waypoint): nothing to move")
    t = time_grid(t0, dt)
    Ts = np.empty((len(t), 4, 4))
    Ts[:, 3] = (0.0, 0.0, 0.0, 1.0)
    starts = np.array([s[0] for s in seg_ev])
    idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(seg_ev) - 1)
    for i, (ts, d, ev, ell, A, B) in enumerate(seg_ev):
        sel = idx == i
        tau = np.clip(t[sel] - ts, 0.0, d)
        sigma = ev(tau)[0][:, 0]
        s = np.clip(sigma / ell, 0.0, 1.0)
        p0, p1 = A._T[:3, 3], B._T[:3, 3]
        Ts[sel, :3, 3] = p0 + s[:, None] * (p1 - p0)
        R0 = A._T[:3, :3]
        w = so3_log(R0.T @ B._T[:3, :3])
        Ts[sel, :3, :3] = _batch_slerp(R0, w, s)
    return t, Ts, segs
