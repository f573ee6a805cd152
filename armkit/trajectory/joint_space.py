"""Joint-space trajectories: Ruckig-timed (jerk-limited) and the classic teaching profiles."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_array, as_matrix, as_vector
from ..errors import InvalidInput, TrajectoryError
from ..robot import Robot
from . import ruckig_
from .core import Piece, Trajectory, check_dt, check_duration


def _limit(x: ArrayLike, n: int, name: str) -> np.ndarray:
    arr = as_array(x, name)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    arr = as_vector(arr, n, name)
    if np.any(arr <= 0):
        raise InvalidInput(f"{name} must be > 0 for every joint, got {arr.tolist()}")
    return arr


def _state(x: object, n: int, name: str) -> np.ndarray:
    return np.zeros(n) if x is None else as_vector(x, n, name)


def joint(
    q_start: ArrayLike,
    q_goal: ArrayLike,
    *,
    max_velocity: ArrayLike | None = None,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    v_start: ArrayLike | None = None,
    v_goal: ArrayLike | None = None,
    a_start: ArrayLike | None = None,
    a_goal: ArrayLike | None = None,
    waypoints: ArrayLike | None = None,
    stop_at_waypoints: bool = False,
    dt: float = 0.001,
    robot: Robot | None = None,
) -> Trajectory:
    """A time-optimal, jerk-limited joint trajectory (Ruckig), optionally through waypoints.

    All joints are synchronised to finish together.

    Args:
        q_start: (n,) start positions [rad or m].
        q_goal: (n,) goal positions.
        max_velocity: Speed limit(s), scalar or (n,) [rad/s]; with ``robot``, defaults to its
            URDF velocity limits.
        max_acceleration: Acceleration limit(s), scalar or (n,) [rad/s²].
        max_jerk: Jerk limit(s), scalar or (n,) [rad/s³].
        v_start: (n,) start velocity (default 0).
        v_goal: (n,) goal velocity (default 0).
        a_start: (n,) start acceleration (default 0).
        a_goal: (n,) goal acceleration (default 0).
        waypoints: (k, n) positions to pass through, in order.
        stop_at_waypoints: Stop at each waypoint; otherwise pass through with a velocity chosen
            from the neighbouring segments (zero for joints that turn back there).
        dt: Sampling period of the returned arrays [s].
        robot: Take default speed limits from it and check its joint position limits.

    Returns:
        A :class:`Trajectory` (``info["segments"]`` holds each segment's duration).

    Raises:
        InvalidInput: Bad shapes, non-finite values, non-positive limits.
        TrajectoryError: Ruckig rejects the request (e.g. a boundary velocity above the limit),
            or the motion leaves the robot's joint position limits (the violations are listed
            in ``details``).
    """
    p0 = as_vector(q_start, None, "q_start")
    n = len(p0)
    p1 = as_vector(q_goal, n, "q_goal")
    vmax = _limit(_default_velocity(max_velocity, robot), n, "max_velocity")
    amax = _limit(max_acceleration, n, "max_acceleration")
    jmax = _limit(max_jerk, n, "max_jerk")
    dt = check_dt(dt)
    v0, v1 = _state(v_start, n, "v_start"), _state(v_goal, n, "v_goal")
    a0, a1 = _state(a_start, n, "a_start"), _state(a_goal, n, "a_goal")
    points = [p0]
    if waypoints is not None:
        points += list(as_matrix(waypoints, (None, n), "waypoints"))
    points.append(p1)
    if robot is not None:
        _check_points(robot, points)
    vias = _via_velocities(points, vmax, amax, stop_at_waypoints)
    pieces, durations, violations = [], [], []
    t0, last = 0.0, len(points) - 2
    for k in range(len(points) - 1):
        va, aa = (v0, a0) if k == 0 else (vias[k], np.zeros(n))
        vb, ab = (v1, a1) if k == last else (vias[k + 1], np.zeros(n))
        tr = ruckig_.state_to_state(points[k], va, aa, points[k + 1], vb, ab, vmax, amax, jmax)
        d = ruckig_.duration(tr)
        if robot is not None:
            violations += _limit_violations(robot, tr, t0)
        pieces.append(Piece(t0, d, ruckig_.evaluator(tr)))
        durations.append(d)
        t0 += d
    if violations:
        raise TrajectoryError(
            "the time-optimal motion leaves the joint position limits (Ruckig ignores them): "
            + "; ".join(violations[:6])
            + ". Add waypoints, stop at them, or lower the boundary velocities.",
            details=violations,
        )
    limits = {"qd": vmax, "qdd": amax, "jerk": jmax}
    if robot is not None:
        limits["q"] = robot.qlim
    return Trajectory(
        pieces,
        dt,
        limits=limits,
        joint_names=None if robot is None else robot.joint_names,
        info={"segments": durations, "via_velocities": vias},
    )


def _default_velocity(max_velocity: ArrayLike | None, robot: Robot | None) -> ArrayLike:
    """``max_velocity``, or the robot's URDF velocity limits when it is None.

    Raises:
        InvalidInput: ``robot`` is not a Robot, or neither gives a limit for every joint.
    """
    if robot is not None and not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be a Robot or None, got {type(robot).__name__}")
    if max_velocity is not None:
        return max_velocity
    if robot is None or not np.all(np.isfinite(robot.velocity_limit)):
        raise InvalidInput(
            "max_velocity is required (pass it, or a robot whose URDF gives every joint a "
            "velocity limit)"
        )
    return robot.velocity_limit


def _check_points(robot: Robot, points: list[np.ndarray]) -> None:
    """The start, the waypoints and the goal are the robot's and inside its joint limits.

    Raises:
        InvalidInput: The robot has another number of joints.
        TrajectoryError: A point outside the limits.
    """
    n = len(points[0])
    if robot.nq != n:
        raise InvalidInput(f"the robot has {robot.nq} joints, the trajectory {n}")
    lo, hi = robot.qlim
    for k, p in enumerate(points):
        if not robot.within_limits(p):
            raise TrajectoryError(
                f"point {k} of the trajectory ({np.round(p, 4).tolist()}) is outside the joint "
                f"limits [{np.round(lo, 4).tolist()}, {np.round(hi, 4).tolist()}]"
            )


def _limit_violations(robot: Robot, tr: Any, t0: float) -> list[str]:
    """Where one Ruckig segment (starting at ``t0`` [s]) leaves the robot's joint limits."""
    mn, mx, tmn, tmx = ruckig_.position_extrema(tr)
    lo, hi = robot.qlim
    out = []
    for j, name in enumerate(robot.joint_names):
        if mn[j] < lo[j] - 1e-12:
            out.append(f"joint {name} reaches {mn[j]:.6g} < {lo[j]:.6g} at {t0 + tmn[j]:.4g} s")
        if mx[j] > hi[j] + 1e-12:
            out.append(f"joint {name} reaches {mx[j]:.6g} > {hi[j]:.6g} at {t0 + tmx[j]:.4g} s")
    return out


def _via_velocities(
    points: list[np.ndarray], vmax: np.ndarray, amax: np.ndarray, stop: bool
) -> list[np.ndarray]:
    """Velocities at the waypoints (index 0 and -1 are placeholders for the ends).

    Each segment's rest-to-rest time is estimated from its largest joint motion; at a waypoint
    a joint keeps moving with the smaller of its two neighbouring mean speeds when both
    segments move it the same way, and stops where it turns back (a monotone choice, as in
    Fritsch-Carlson interpolation), capped at 80 % of its speed limit.
    """
    n = len(points[0])
    vias = [np.zeros(n) for _ in points]
    if stop or len(points) <= 2:
        return vias
    T = []
    for k in range(len(points) - 1):
        d = np.abs(points[k + 1] - points[k])
        t_acc = vmax / amax
        # time to cover d with trapezoidal velocity (triangular when short)
        tk = np.where(d > vmax * t_acc, d / vmax + t_acc, 2.0 * np.sqrt(d / amax))
        T.append(max(float(tk.max()), 1e-9))
    slopes = [(points[k + 1] - points[k]) / T[k] for k in range(len(points) - 1)]
    for k in range(1, len(points) - 1):
        s0, s1 = slopes[k - 1], slopes[k]
        same = np.sign(s0) * np.sign(s1) > 0
        v = np.where(same, np.sign(s1) * np.minimum(np.abs(s0), np.abs(s1)), 0.0)
        vias[k] = np.clip(v, -0.8 * vmax, 0.8 * vmax)
    return vias


# ----------------------------------------------------------------------------- classic
def _ends(
    q_start: ArrayLike, q_goal: ArrayLike, duration: ArrayLike
) -> tuple[np.ndarray, np.ndarray, int, float]:
    p0 = as_vector(q_start, None, "q_start")
    p1 = as_vector(q_goal, len(p0), "q_goal")
    if max(np.abs(p0).max(initial=0.0), np.abs(p1).max(initial=0.0)) > 1e100:
        raise InvalidInput("positions must be within ±1e100 (rad or m)")
    return p0, p1, len(p0), check_duration(duration)


def quintic(
    q_start: ArrayLike,
    q_goal: ArrayLike,
    duration: float,
    *,
    dt: float = 0.001,
    v_start: ArrayLike | None = None,
    v_goal: ArrayLike | None = None,
    a_start: ArrayLike | None = None,
    a_goal: ArrayLike | None = None,
) -> Trajectory:
    """Quintic polynomial from one state to another in ``duration`` seconds (Corke's ``jtraj``).

    Each joint follows ``q(t) = Σ c_k t^k``, k = 0..5, matching position, velocity and
    acceleration at both ends.

    Raises:
        InvalidInput: Non-positive duration or bad shapes.
    """
    p0, p1, n, T = _ends(q_start, q_goal, duration)
    v0, v1 = _state(v_start, n, "v_start"), _state(v_goal, n, "v_goal")
    a0, a1 = _state(a_start, n, "a_start"), _state(a_goal, n, "a_goal")
    C, ev = _quintic(p0, v0, a0, p1, v1, a1, T)
    return Trajectory([Piece(0.0, T, ev)], check_dt(dt), info={"coefficients": C})


def quintic_piece(q_start: ArrayLike, q_goal: ArrayLike, duration: float, start: float) -> Piece:
    """The rest-to-rest :func:`quintic` as one piece of a longer trajectory.

    From ``q_start`` to ``q_goal`` on ``[start, start + duration]``: ``Trajectory(pieces, dt)``
    samples the whole once, where ``concatenate`` of quintics samples each twice.

    Raises:
        InvalidInput: Non-positive duration or bad shapes.
    """
    p0, p1, n, T = _ends(q_start, q_goal, duration)
    zero = np.zeros(n)
    return Piece(float(start), T, _quintic(p0, zero, zero, p1, zero, zero, T)[1])


def _quintic(p0, v0, a0, p1, v1, a1, T: float) -> tuple[np.ndarray, Any]:
    """(coefficients (6, n), evaluator) of the quintic matching both ends' p, v, a."""
    M = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, T, T**2, T**3, T**4, T**5],
            [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
            [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3],
        ]
    )
    C = np.linalg.solve(M, np.vstack([p0, v0, a0, p1, v1, a1]))  # (6, n)

    # the derivatives' coefficients: d/dt of sum_k c_k t^k is sum_k k c_k t^(k-1)
    k = np.arange(6.0)[:, None]
    dC = (k * C)[1:]  # (5, n)
    ddC = ((k[1:] - 1.0) * dC)[1:]  # (4, n)
    dddC = ((k[2:] - 2.0) * ddC)[1:]  # (3, n)

    def ev(tau: np.ndarray):
        powers = tau[:, None] ** np.arange(6.0)  # (m, 6): 1, t, ..., t^5
        return powers @ C, powers[:, :5] @ dC, powers[:, :4] @ ddC, powers[:, :3] @ dddC

    return C, ev


def trapezoidal(
    q_start: ArrayLike,
    q_goal: ArrayLike,
    duration: float,
    *,
    dt: float = 0.001,
    velocity: ArrayLike | None = None,
) -> Trajectory:
    """Linear segment with parabolic blends (LSPB, a trapezoidal speed profile), rest to rest.

    Args:
        q_start: (n,) start positions.
        q_goal: (n,) goal positions.
        duration: Total time T [s].
        velocity: Cruise speed per joint (scalar or (n,), sign ignored); default
            ``1.5 |q_goal - q_start| / T``. It must lie in ``(|Δq| / T, 2 |Δq| / T]``.
        dt: Sampling period [s].

    Raises:
        InvalidInput: A cruise speed outside the feasible range (the message gives it).
    """
    p0, p1, n, T = _ends(q_start, q_goal, duration)
    d = p1 - p0
    if velocity is None:
        V = 1.5 * np.abs(d) / T
    else:
        V = np.abs(np.broadcast_to(np.asarray(velocity, dtype=float), (n,))).copy()
    moving = np.abs(d) > 0
    lo_v, hi_v = np.abs(d) / T, 2 * np.abs(d) / T
    bad = moving & ((V <= lo_v * (1 + 1e-12)) | (V > hi_v * (1 + 1e-12)))
    if np.any(bad):
        j = int(np.flatnonzero(bad)[0])
        raise InvalidInput(
            f"joint {j}: cruise speed {V[j]:.6g} is outside ({lo_v[j]:.6g}, {hi_v[j]:.6g}] for a "
            f"move of {d[j]:.6g} in {T} s"
        )
    Vs = np.where(moving, np.sign(d) * V, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        tb = np.where(moving, (V * T - np.abs(d)) / np.where(V > 0, V, 1.0), T / 2)
        acc = np.where(moving, Vs / np.where(tb > 0, tb, 1.0), 0.0)

    def ev(tau: np.ndarray):
        t = tau[:, None]
        q = np.where(
            t <= tb,
            p0 + 0.5 * acc * t**2,
            np.where(
                t <= T - tb, p0 + 0.5 * acc * tb**2 + Vs * (t - tb), p1 - 0.5 * acc * (T - t) ** 2
            ),
        )
        qd = np.where(t <= tb, acc * t, np.where(t <= T - tb, Vs, acc * (T - t)))
        qdd = np.where(t < tb, acc, np.where(t <= T - tb, 0.0, -acc))
        return q, qd, qdd, np.zeros_like(q)

    return Trajectory([Piece(0.0, T, ev)], check_dt(dt), info={"blend_time": tb, "velocity": Vs})
