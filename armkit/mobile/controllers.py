r"""Feedback controllers for planar vehicles (Corke, *RVC* §4.1.1) and a closed-loop simulator.

Controllers compute a speed and a turn rate ``(v, ω)``; each vehicle turns that into its own
input (steering angle, wheel speeds) and saturates it explicitly.

* :class:`MoveToPoint`: :math:`v = K_v \rho`, :math:`\omega = K_h (\theta^* \ominus \theta)`.
* :class:`MoveToPose`: in polar coordinates relative to the goal,
  :math:`v = k_\rho \rho`, :math:`\omega = k_\alpha \alpha + k_\beta \beta`, stable for
  :math:`k_\rho > 0,\ k_\beta < 0,\ k_\alpha - k_\rho > 0`. A goal behind the robot is reached
  driving backwards (the angles are then measured from the rear).
* :class:`FollowLine`: :math:`\omega = -K_d d + K_h (\theta^* \ominus \theta)` for the line
  ``a x + b y + c = 0``, at constant speed.
* :class:`PurePursuit`: chase the point a look-ahead distance along a path, with curvature
  :math:`2 \sin\alpha / L_d`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_matrix, as_scalar, as_vector
from ..errors import InvalidInput
from ..spatial import SE2
from ..spatial._math import wrap
from .vehicles import Vehicle, as_state


class Controller:
    """Base class: ``command(x) -> (v, ω)`` and ``done(x)``."""

    def command(self, x: np.ndarray) -> tuple[float, float]:  # pragma: no cover
        """The ``(v, ω)`` command for state ``x``."""
        raise NotImplementedError

    def done(self, x: np.ndarray) -> bool:
        """True when the goal is reached (never, for path followers)."""
        x = as_state(x)
        return False


class MoveToPoint(Controller):
    """Drive to a point. Args: goal (2,) [m], Kv [1/s], Kh [1/s], tolerance [m]."""

    def __init__(
        self, goal: ArrayLike, *, Kv: float = 0.5, Kh: float = 2.0, tolerance: float = 0.01
    ):
        self.goal = as_vector(goal, 2, "goal (x, y)")
        self.Kv, self.Kh = as_scalar(Kv, "Kv"), as_scalar(Kh, "Kh")
        if self.Kv <= 0 or self.Kh <= 0:
            raise InvalidInput("Kv and Kh must be > 0")
        self.tolerance = as_scalar(tolerance, "tolerance")

    def command(self, x: np.ndarray) -> tuple[float, float]:
        """The ``(v, ω)`` command for state ``x``."""
        x = as_state(x)
        d = self.goal - x[:2]
        return self.Kv * math.hypot(*d), self.Kh * wrap(math.atan2(d[1], d[0]) - x[2])

    def done(self, x: np.ndarray) -> bool:
        """True when the goal is reached."""
        x = as_state(x)
        return math.hypot(*(self.goal - x[:2])) <= self.tolerance


class MoveToPose(Controller):
    """Drive to a pose with the (ρ, α, β) law.

    Args:
        goal: SE2 or (x, y, θ).
        K_rho, K_alpha, K_beta: Gains; stability needs ``K_rho > 0``, ``K_beta < 0`` and
            ``K_alpha - K_rho > 0``.
        tolerance: Arrival distance [m]; heading tolerance ``heading_tolerance`` [rad].

    Raises:
        InvalidInput: Gains that break the stability condition (the message says which).
    """

    def __init__(
        self,
        goal: ArrayLike,
        *,
        K_rho: float = 0.5,
        K_alpha: float = 2.5,
        K_beta: float = -1.0,
        tolerance: float = 0.01,
        heading_tolerance: float = 0.05,
    ):
        self.goal = as_state(goal)
        kr, ka, kb = (
            as_scalar(K_rho, "K_rho"),
            as_scalar(K_alpha, "K_alpha"),
            as_scalar(K_beta, "K_beta"),
        )
        problems = []
        if not kr > 0:
            problems.append(f"K_rho = {kr} must be > 0")
        if not kb < 0:
            problems.append(f"K_beta = {kb} must be < 0")
        if not ka - kr > 0:
            problems.append(f"K_alpha - K_rho = {ka - kr} must be > 0")
        if problems:
            raise InvalidInput(
                "unstable move-to-pose gains: "
                + "; ".join(problems)
                + " (the closed loop in (rho, alpha, beta) is stable only for K_rho > 0, "
                "K_beta < 0, K_alpha - K_rho > 0)"
            )
        self.K_rho, self.K_alpha, self.K_beta = kr, ka, kb
        self.tolerance = as_scalar(tolerance, "tolerance")
        self.heading_tolerance = as_scalar(heading_tolerance, "heading_tolerance")
        self.direction: int | None = None

    def polar(self, x: np.ndarray, direction: int = 1) -> tuple[float, float, float]:
        """(ρ, α, β) of state ``x`` relative to the goal (from the rear when direction = -1)."""
        x = as_state(x)
        if direction not in (1, -1) or isinstance(direction, bool):
            raise InvalidInput(
                f"direction must be 1 (forwards) or -1 (backwards), got {direction!r}"
            )
        flip = 0.0 if direction > 0 else math.pi
        g = SE2(self.goal[0], self.goal[1], self.goal[2] + flip)
        r = g.inverse() @ SE2(x[0], x[1], x[2] + flip)  # the robot in the goal's frame
        rho = math.hypot(r.x, r.y)
        alpha = wrap(math.atan2(-r.y, -r.x) - r.theta)
        beta = wrap(-r.theta - alpha)
        return rho, alpha, beta

    def command(self, x: np.ndarray) -> tuple[float, float]:
        """The ``(v, ω)`` command for state ``x``."""
        x = as_state(x)
        if self.direction is None:  # decided once: forwards if the goal is in front
            _, alpha, _ = self.polar(x, 1)
            self.direction = 1 if -math.pi / 2 < alpha <= math.pi / 2 else -1
        rho, alpha, beta = self.polar(x, self.direction)
        return self.direction * self.K_rho * rho, self.K_alpha * alpha + self.K_beta * beta

    def done(self, x: np.ndarray) -> bool:
        """True when the goal is reached."""
        x = as_state(x)
        return (
            math.hypot(x[0] - self.goal[0], x[1] - self.goal[1]) <= self.tolerance
            and abs(wrap(x[2] - self.goal[2])) <= self.heading_tolerance
        )


class FollowLine(Controller):
    """Follow the line ``a x + b y + c = 0`` at speed ``v`` (direction of (b, -a))."""

    def __init__(self, line: object, *, v: float = 0.5, Kd: float = 0.5, Kh: float = 1.0):
        self.line = as_vector(line, 3, "line (a, b, c)")
        if math.hypot(self.line[0], self.line[1]) == 0:
            raise InvalidInput("line needs (a, b) != (0, 0)")
        self.v, self.Kd, self.Kh = as_scalar(v, "v"), as_scalar(Kd, "Kd"), as_scalar(Kh, "Kh")

    def distance(self, x: np.ndarray) -> float:
        """Signed distance of the vehicle from the line [m]."""
        x = as_state(x)
        a, b, c = self.line
        return (a * x[0] + b * x[1] + c) / math.hypot(a, b)

    def command(self, x: np.ndarray) -> tuple[float, float]:
        """The ``(v, ω)`` command for state ``x``."""
        x = as_state(x)
        a, b, _ = self.line
        heading = math.atan2(-a, b)
        return self.v, -self.Kd * self.distance(x) + self.Kh * wrap(heading - x[2])


class PurePursuit(Controller):
    """Follow a polyline path (N, 2) by chasing a point ``lookahead`` [m] ahead, at speed ``v``."""

    def __init__(
        self, path: object, *, lookahead: float = 0.5, v: float = 0.5, tolerance: float = 0.05
    ):
        self.path = as_matrix(path, (None, 2), "path")
        if len(self.path) < 2:
            raise InvalidInput("a path needs at least two points")
        self.Ld, self.v = as_scalar(lookahead, "lookahead"), as_scalar(v, "v")
        if self.Ld <= 0:
            raise InvalidInput("lookahead must be > 0")
        seg = np.diff(self.path, axis=0)
        self._s = np.r_[0.0, np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))]
        self.tolerance = as_scalar(tolerance, "tolerance")
        self._progress = 0.0

    def _point_at(self, s: float) -> np.ndarray:
        s = min(max(s, 0.0), self._s[-1])
        k = int(np.clip(np.searchsorted(self._s, s, side="right") - 1, 0, len(self.path) - 2))
        L = self._s[k + 1] - self._s[k]
        t = 0.0 if L == 0 else (s - self._s[k]) / L
        return (1 - t) * self.path[k] + t * self.path[k + 1]

    def command(self, x: np.ndarray) -> tuple[float, float]:
        """The ``(v, ω)`` command for state ``x``."""
        x = as_state(x)
        # progress: the closest path point ahead of the last one
        d = np.hypot(*(self.path - x[:2]).T)
        k = int(np.argmin(d))
        self._progress = max(self._progress, float(self._s[k]))
        target = self._point_at(self._progress + self.Ld)
        dx, dy = target - x[:2]
        alpha = wrap(math.atan2(dy, dx) - x[2])
        dist = max(math.hypot(dx, dy), 1e-9)
        v = self.v if self._s[-1] - self._progress > self.Ld else self.v * min(1.0, dist / self.Ld)
        return v, v * 2.0 * math.sin(alpha) / dist

    def done(self, x: np.ndarray) -> bool:
        """True when the goal is reached."""
        x = as_state(x)
        return bool(np.hypot(*(self.path[-1] - x[:2])) <= self.tolerance)


@dataclass(frozen=True)
class SimulationResult:
    """A closed-loop run.

    Attributes:
        t: (N,) times [s].
        x: (N, 3) states.
        u: (N-1, 2) inputs applied.
        saturated: (N-1,) whether each input hit the vehicle's limits.
        arrived: The controller reported arrival.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    saturated: np.ndarray
    arrived: bool

    @property
    def poses(self) -> list[SE2]:
        """The states as SE2 poses."""
        return [SE2.from_vector(s) for s in self.x]


#: The most steps one simulate() call runs (10⁷).
_MAX_STEPS = 10_000_000


def simulate(
    vehicle: Vehicle, controller: Controller, x0: ArrayLike, duration: float, dt: float = 0.05
) -> SimulationResult:
    """Run ``controller`` on ``vehicle`` from ``x0`` for up to ``duration`` seconds.

    The controller's ``(v, ω)`` becomes the vehicle's input, saturated explicitly with
    ``vehicle.limit`` (recorded in ``saturated``); the state advances by exact arc integration.
    Stops early when the controller reports arrival.

    Raises:
        InvalidInput: Bad ``vehicle``, ``controller``, ``x0``, ``duration`` or ``dt`` (the message
            says which, and what is allowed).
    """
    if not isinstance(vehicle, Vehicle) or not isinstance(controller, Controller):
        raise InvalidInput(
            "simulate(vehicle, controller, x0, duration, dt) takes an armkit vehicle and controller"
        )
    x = as_state(x0)
    T = as_scalar(duration, "duration")
    h = as_scalar(dt, "dt")
    if T <= 0 or h <= 0:
        raise InvalidInput("duration and dt must be > 0")
    if T / h > _MAX_STEPS:
        raise InvalidInput(
            f"duration {T:g} s at dt = {h:g} s is {T / h:.3g} steps, more than {_MAX_STEPS:g}; "
            "use a larger dt or a shorter duration"
        )
    xs, us, sats = [x], [], []
    arrived = controller.done(x)
    n = round(T / h)
    for _ in range(n):
        if arrived:
            break
        v, w = controller.command(x)
        u, sat = vehicle.limit(vehicle.from_unicycle(v, w))
        x = vehicle.step(x, u, h)
        xs.append(x)
        us.append(u)
        sats.append(sat)
        arrived = controller.done(x)
    return SimulationResult(
        t=np.arange(len(xs)) * h,
        x=np.array(xs),
        u=np.array(us).reshape(-1, 2),
        saturated=np.array(sats, dtype=bool),
        arrived=bool(arrived),
    )
