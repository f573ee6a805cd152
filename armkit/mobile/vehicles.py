r"""Planar vehicle models (Corke, *RVC* §4.1) and the odometry motion model.

State ``x = (x, y, θ)``; ``step`` integrates exactly along the arc of constant speed and turn
rate (``method="euler"`` gives the single Euler step, for teaching).

* :class:`Bicycle` (car-like), ``u = (v, γ)``: :math:`\dot\theta = v \tan\gamma / L`; turning
  radius :math:`R = L / \tan\gamma`, instantaneous centre of rotation on the rear-axle line.
* :class:`Unicycle`, ``u = (v, ω)``.
* :class:`DifferentialDrive`, ``u = (v_L, v_R)``: :math:`v = (v_R + v_L)/2`,
  :math:`\dot\theta = (v_R - v_L)/W`.

Odometry ``(δd, δθ)`` is the distance travelled and the heading change of one step; the
odometry model is :math:`f(x, δ) = (x + δd\cos θ,\ y + δd \sin θ,\ θ + δθ)`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._typing import RNGLike
from .._validation import as_limit, as_matrix, as_rng, as_scalar, as_vector
from ..errors import InvalidInput, SingularityError
from ..spatial import SE2
from ..spatial._math import wrap


def as_state(x: object) -> np.ndarray:
    """A pose (SE2) or a state vector ``(x, y, θ)`` as a (3,) array."""
    if isinstance(x, SE2):
        return x.as_vector()
    return as_vector(x, 3, "state x = (x, y, theta)")


def _like(template: object, v: np.ndarray) -> Any:
    return SE2.from_vector(v) if isinstance(template, SE2) else v


#: Largest odometry increment accepted per step [m and rad].
MAX_ODOMETRY = 1e6


def check_odometry(odo: ArrayLike) -> np.ndarray:
    """An odometry increment ``(δd, δθ)`` within ±``MAX_ODOMETRY``, or InvalidInput.

    Raises:
        InvalidInput: Not two finite numbers within the bound.
    """
    v = as_vector(odo, 2, "odometry (delta_d, delta_theta)")
    if abs(v[0]) > MAX_ODOMETRY or abs(v[1]) > MAX_ODOMETRY:
        raise InvalidInput(
            f"odometry increments must be within ±{MAX_ODOMETRY:g} per step, got {v.tolist()}"
        )
    return v


def f(x: ArrayLike, odo: ArrayLike) -> np.ndarray:
    """Odometry motion model: ``(x + δd cos θ, y + δd sin θ, θ + δθ)`` with θ wrapped."""
    return odometry_f(as_state(x), check_odometry(odo))


def Fx(x: ArrayLike, odo: ArrayLike) -> np.ndarray:
    """Jacobian of :func:`f` with respect to the state, (3, 3)."""
    return odometry_Fx(as_state(x), check_odometry(odo))


def Fv(x: ArrayLike, odo: ArrayLike) -> np.ndarray:
    """Jacobian of :func:`f` with respect to odometry noise ``(v_d, v_θ)``, (3, 2)."""
    check_odometry(odo)
    return odometry_Fv(as_state(x))


# The same three on a state and an odometry increment already checked (the filters' inner loop).
def odometry_f(s: np.ndarray, odo: np.ndarray) -> np.ndarray:
    """:func:`f` on a (3,) state and a checked (2,) increment."""
    d, dth = odo
    return np.array([s[0] + d * math.cos(s[2]), s[1] + d * math.sin(s[2]), wrap(s[2] + dth)])


def odometry_Fx(s: np.ndarray, odo: np.ndarray) -> np.ndarray:
    """:func:`Fx` on a (3,) state and a checked (2,) increment."""
    d = odo[0]
    return np.array(
        [[1.0, 0.0, -d * math.sin(s[2])], [0.0, 1.0, d * math.cos(s[2])], [0.0, 0.0, 1.0]]
    )


def odometry_Fv(s: np.ndarray) -> np.ndarray:
    """:func:`Fv` on a (3,) state."""
    return np.array([[math.cos(s[2]), 0.0], [math.sin(s[2]), 0.0], [0.0, 1.0]])


def _clipped(u: np.ndarray, a_max: float, b_max: float) -> tuple[np.ndarray, bool]:
    """``u`` (checked) clipped to ``|u[0]| <= a_max``, ``|u[1]| <= b_max``; and whether it moved.

    On Python floats: ``np.clip`` on a scalar would be a filter step's largest cost.
    """
    a, b = float(u[0]), float(u[1])
    ca, cb = min(max(a, -a_max), a_max), min(max(b, -b_max), b_max)
    return np.array([ca, cb]), (ca != a or cb != b)


class Vehicle:
    """Shared behaviour: exact arc integration, odometry with seeded noise, limits.

    Args:
        V: (2, 2) covariance of the odometry noise on ``(δd, δθ)`` [m², rad²].
        rng: Seed or numpy Generator for the odometry noise (no global RNG).
        speed_max: Largest speed ``|v|`` [m/s].
    """

    def __init__(
        self, V: ArrayLike | None = None, rng: RNGLike = None, speed_max: float = math.inf
    ):
        self.V = np.zeros((2, 2)) if V is None else as_matrix(V, (2, 2), "V")
        if float(np.abs(self.V).max()) > 1e150:
            raise InvalidInput("V has entries above 1e150; that is not a noise covariance")
        if not np.allclose(self.V, self.V.T) or np.any(
            np.linalg.eigvalsh(0.5 * (self.V + self.V.T)) < -1e-15
        ):
            raise InvalidInput("V must be a symmetric positive semi-definite (2, 2) covariance")
        self.rng = as_rng(rng)
        self.speed_max = as_limit(speed_max, "speed_max")

    # --- to be provided by subclasses: u -> (v, ω) and back
    def to_unicycle(self, u: np.ndarray) -> tuple[float, float]:  # pragma: no cover
        """Speed and turn rate ``(v, ω)`` produced by input ``u``."""
        raise NotImplementedError

    def from_unicycle(self, v: float, omega: float) -> np.ndarray:  # pragma: no cover
        """The input that produces speed ``v`` and turn rate ``omega``."""
        raise NotImplementedError

    def check_input(self, u: ArrayLike) -> np.ndarray:
        """Validate a control input; raises if it is outside the vehicle's limits.

        Raises:
            InvalidInput: Bad ``u`` (the message says which, and what is allowed).
        """
        uv = as_vector(u, 2, "u")
        _, was = self.limit(uv)
        if was:
            raise InvalidInput(
                f"input {uv.tolist()} is outside the vehicle's limits ({self._limits_text()}); "
                "use vehicle.limit(u) to saturate it explicitly"
            )
        return uv

    def limit(self, u: ArrayLike) -> tuple[np.ndarray, bool]:
        """``(u_saturated, saturated)``: the input clipped to the limits, and whether it was."""
        uv = as_vector(u, 2, "u")
        return uv, False

    def _limits_text(self) -> str:
        return f"|v| <= {self.speed_max}"

    def deriv(self, x: ArrayLike, u: ArrayLike) -> np.ndarray:
        """``ẋ = (v cos θ, v sin θ, ω)`` for input ``u``."""
        s = as_state(x)
        v, w = self.to_unicycle(self.check_input(u))
        return np.array([v * math.cos(s[2]), v * math.sin(s[2]), w])

    def step(self, x: ArrayLike, u: ArrayLike, dt: float, method: str = "exact") -> Any:
        """State after ``dt`` seconds of constant input (same type as ``x``: SE2 or array).

        ``method="exact"`` follows the arc; ``"euler"`` is ``x + dt ẋ``.

        Raises:
            InvalidInput: Bad ``x``, ``u``, ``dt`` or ``method`` (the message says which, and what
                is allowed).
        """
        s = as_state(x)
        h = as_scalar(dt, "dt")
        if h <= 0:
            raise InvalidInput(f"dt must be > 0, got {h}")
        v, w = self.to_unicycle(self.check_input(u))
        if method == "euler":
            out = s + h * np.array([v * math.cos(s[2]), v * math.sin(s[2]), w])
        elif method == "exact":
            # the chord of the arc: length v h sinc(ω h / 2), direction θ + ω h / 2; this is
            # (v/ω)(sin(θ + ωh) - sin θ, cos θ - cos(θ + ωh)) written without the 0/0 at ω = 0
            th = s[2]
            a = 0.5 * w * h
            sinc = 1.0 - a * a / 6.0 if abs(a) < 1e-6 else math.sin(a) / a
            chord = v * h * sinc
            out = np.array(
                [s[0] + chord * math.cos(th + a), s[1] + chord * math.sin(th + a), th + w * h]
            )
        else:
            raise InvalidInput(f"method must be 'exact' or 'euler', got {method!r}")
        out[2] = wrap(out[2])
        return _like(x, out)

    def odometry(self, u: ArrayLike, dt: float) -> np.ndarray:
        """Noise-free odometry ``(δd, δθ) = (v dt, ω dt)`` of one step."""
        v, w = self.to_unicycle(self.check_input(u))
        h = as_scalar(dt, "dt")
        return np.array([v * h, w * h])

    def step_with_odometry(self, x: ArrayLike, u: ArrayLike, dt: float) -> tuple[Any, np.ndarray]:
        """``(x_next, odo)``: the true next state and the odometry reading, noise ``N(0, V)``."""
        odo = self.odometry(u, dt)
        noisy = odo + (self.rng.multivariate_normal(np.zeros(2), self.V) if np.any(self.V) else 0.0)
        return self.step(x, u, dt), noisy

    # the odometry model, as methods too
    f = staticmethod(f)
    Fx = staticmethod(Fx)
    Fv = staticmethod(Fv)


class Unicycle(Vehicle):
    """Unicycle, ``u = (v, ω)`` [m/s, rad/s]."""

    def __init__(
        self,
        *,
        speed_max: float = math.inf,
        turn_rate_max: float = math.inf,
        V: ArrayLike | None = None,
        rng: RNGLike = None,
    ):
        super().__init__(V, rng, speed_max)
        self.turn_rate_max = as_limit(turn_rate_max, "turn_rate_max")

    def to_unicycle(self, u: np.ndarray) -> tuple[float, float]:
        """Speed and turn rate ``(v, ω)`` produced by input ``u``."""
        return float(u[0]), float(u[1])

    def from_unicycle(self, v: float, omega: float) -> np.ndarray:
        """The input that produces speed ``v`` and turn rate ``omega``."""
        return np.array([v, omega])

    def limit(self, u: ArrayLike) -> tuple[np.ndarray, bool]:
        """``(u_saturated, saturated)``: ``u`` clipped to this vehicle's limits."""
        uv = as_vector(u, 2, "u")
        return _clipped(uv, self.speed_max, self.turn_rate_max)

    def _limits_text(self) -> str:
        return f"|v| <= {self.speed_max}, |omega| <= {self.turn_rate_max}"


class Bicycle(Vehicle):
    """Kinematic bicycle (car-like), ``u = (v, γ)``: speed [m/s] and steering angle [rad].

    Args:
        L: Wheelbase [m].
        steer_max: Largest steering angle ``|γ|`` [rad], below π/2.
        speed_max: Largest speed ``|v|`` [m/s].
    """

    def __init__(
        self,
        L: float = 1.0,
        *,
        steer_max: float = 0.5,
        speed_max: float = math.inf,
        V: ArrayLike | None = None,
        rng: RNGLike = None,
    ):
        super().__init__(V, rng, speed_max)
        self.L = as_scalar(L, "L")
        if self.L <= 0:
            raise InvalidInput(f"wheelbase L must be > 0, got {self.L}")
        self.steer_max = as_scalar(steer_max, "steer_max")
        if not 0 < self.steer_max < math.pi / 2:
            raise InvalidInput(f"steer_max must be in (0, π/2), got {self.steer_max}")

    def to_unicycle(self, u: np.ndarray) -> tuple[float, float]:
        """Speed and turn rate ``(v, ω)`` produced by input ``u``."""
        return float(u[0]), float(u[0] * math.tan(u[1]) / self.L)

    def from_unicycle(self, v: float, omega: float) -> np.ndarray:
        """The input that produces speed ``v`` and turn rate ``omega``."""
        if abs(v) < 1e-9:
            return np.array([0.0, 0.0])
        return np.array([v, math.atan(omega * self.L / v)])

    def limit(self, u: ArrayLike) -> tuple[np.ndarray, bool]:
        """``(u_saturated, saturated)``: ``u`` clipped to this vehicle's limits."""
        uv = as_vector(u, 2, "u")
        return _clipped(uv, self.speed_max, self.steer_max)

    def _limits_text(self) -> str:
        return f"|v| <= {self.speed_max}, |gamma| <= {self.steer_max}"

    def turning_radius(self, gamma: float) -> float:
        """``R = L / tan γ`` [m] for a steering angle γ ≠ 0 (signed: positive turns left).

        Raises:
            SingularityError: γ = 0 (driving straight: the radius is infinite).
            InvalidInput: γ not a number within ±steer_max.
        """
        g = as_scalar(gamma, "gamma")
        if abs(g) > self.steer_max:
            raise InvalidInput(f"gamma must be within ±steer_max = {self.steer_max}, got {g}")
        R = self.L / math.tan(g) if g != 0 else math.inf
        if not math.isfinite(R):
            raise SingularityError(
                f"gamma = {g} drives straight: the turning radius is infinite", value=g
            )
        return R

    def icr(self, x: ArrayLike, gamma: float) -> np.ndarray:
        """The instantaneous centre of rotation (2,): on the rear-axle line, R to the left.

        Raises:
            InvalidInput: Bad ``x`` or ``gamma`` (the message says which, and what is allowed).
        """
        s = as_state(x)
        R = self.turning_radius(gamma)
        if math.isinf(R):
            raise InvalidInput(
                "driving straight (gamma = 0): the centre of rotation is at infinity"
            )
        return np.array([s[0] - R * math.sin(s[2]), s[1] + R * math.cos(s[2])])


class DifferentialDrive(Vehicle):
    """Differential drive, ``u = (v_L, v_R)``: left and right wheel speeds [m/s].

    Args:
        W: Distance between the wheels [m].
        speed_max: Largest wheel speed (either wheel) [m/s].
    """

    def __init__(
        self,
        W: float = 0.5,
        *,
        speed_max: float = math.inf,
        V: ArrayLike | None = None,
        rng: RNGLike = None,
    ):
        super().__init__(V, rng, speed_max)
        self.W = as_scalar(W, "W")
        if self.W <= 0:
            raise InvalidInput(f"wheel separation W must be > 0, got {self.W}")

    def to_unicycle(self, u: np.ndarray) -> tuple[float, float]:
        """Speed and turn rate ``(v, ω)`` produced by input ``u``."""
        vl, vr = float(u[0]), float(u[1])
        return 0.5 * (vr + vl), (vr - vl) / self.W

    def from_unicycle(self, v: float, omega: float) -> np.ndarray:
        """The input that produces speed ``v`` and turn rate ``omega``."""
        return np.array([v - 0.5 * omega * self.W, v + 0.5 * omega * self.W])

    def limit(self, u: ArrayLike) -> tuple[np.ndarray, bool]:
        """``(u_saturated, saturated)``: ``u`` clipped to this vehicle's limits."""
        uv = as_vector(u, 2, "u")
        m = float(np.max(np.abs(uv)))
        if m <= self.speed_max:
            return uv, False
        return uv * (self.speed_max / m), True  # keep the turn: scale both wheels

    def _limits_text(self) -> str:
        return f"|v_L|, |v_R| <= {self.speed_max}"
