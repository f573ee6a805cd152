r"""Landmark maps and sensors (Corke, *RVC* §6.2-6.4).

Range-bearing observation of landmark :math:`p = (p_x, p_y)` from :math:`x = (x, y, θ)`:

.. math:: z = h(x, p) = \big(\sqrt{Δx^2 + Δy^2},\ \operatorname{atan2}(Δy, Δx) \ominus θ\big)
   + w
   \quad w \sim N(0, W)

and the landmark from an observation, :math:`g(x, z) = (x + r\cos(θ + β),\ y + r \sin(θ + β))`.
Landmarks are given by id (an index into the map) or by coordinates alike.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .._typing import RNGLike
from .._validation import as_array, as_matrix, as_rng, as_scalar, as_vector
from ..errors import InvalidInput
from ..spatial._math import wrap
from .vehicles import as_state


class LandmarkMap:
    """Point landmarks in the plane, (N, 2) coordinates [m], ids 0..N-1.

    Build with ``LandmarkMap(points)`` or ``LandmarkMap.random(n, size, rng)``.
    """

    def __init__(self, points: ArrayLike):
        self.landmarks = as_matrix(points, (None, 2), "landmark coordinates")
        self.landmarks.flags.writeable = False

    @classmethod
    def random(cls, n: int, size: float = 10.0, rng: RNGLike = None) -> LandmarkMap:
        """``n`` landmarks uniform in the square ``[-size, size]²`` (seeded).

        Raises:
            InvalidInput: ``n`` not an integer in [1, 1e7], or ``size`` not in (0, 1e12].
        """
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or not 1 <= n <= 10**7:
            raise InvalidInput(f"n must be an integer in [1, 1e7], got {n!r}")
        s = as_scalar(size, "size")
        if not 0.0 < s <= 1e12:
            raise InvalidInput(f"size must be in (0, 1e12] m, got {s}")
        return cls(as_rng(rng).uniform(-s, s, (int(n), 2)))

    def __len__(self) -> int:
        return len(self.landmarks)

    def __getitem__(self, i: int) -> np.ndarray:
        return self.landmark(i)

    def landmark(self, i: object) -> np.ndarray:
        """Coordinates of landmark ``i``.

        Raises:
            InvalidInput: ``i`` is not a valid id (the message gives the range).
        """
        if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer)):
            raise InvalidInput(f"landmark id must be an integer, got {i!r}")
        if not 0 <= int(i) < len(self.landmarks):
            raise InvalidInput(
                f"unknown landmark id {i}; this map has ids 0..{len(self.landmarks) - 1}"
            )
        return self.landmarks[int(i)].copy()

    def __repr__(self) -> str:
        return f"LandmarkMap({len(self)} landmarks)"


class RangeBearingSensor:
    """A range-bearing sensor with Gaussian noise, range and field-of-view limits.

    Args:
        map: The landmarks it sees (needed for ids and ``reading``).
        W: (2, 2) noise covariance on ``(r, β)`` [m², rad²].
        range: Maximum range, or ``(min, max)`` [m].
        angle: Half field of view (bearings in ``[-angle, angle]``) or ``(min, max)`` [rad].
        rng: Seed or Generator for the noise.
        max_readings: Return at most this many of the visible landmarks per reading (chosen at
            random; Corke's toolbox returns one), or None for all.
    """

    def __init__(
        self,
        map: LandmarkMap | None = None,
        W: ArrayLike | None = None,
        *,
        range: object = math.inf,
        angle: object = math.pi,
        rng: RNGLike = None,
        max_readings: int | None = None,
    ):
        self.map = map
        self.W = np.zeros((2, 2)) if W is None else as_matrix(W, (2, 2), "W")
        if float(np.abs(self.W).max()) > 1e150:
            raise InvalidInput("W has entries above 1e150; that is not a noise covariance")
        if not np.allclose(self.W, self.W.T) or np.any(
            np.linalg.eigvalsh(0.5 * (self.W + self.W.T)) < -1e-15
        ):
            raise InvalidInput("W must be a symmetric positive semi-definite (2, 2) covariance")
        rr = np.atleast_1d(as_array(range, "range"))
        aa = np.atleast_1d(as_array(angle, "angle"))
        if rr.shape not in ((1,), (2,)) or aa.shape not in ((1,), (2,)) or np.isnan(rr).any():
            raise InvalidInput(
                "range must be a maximum or a (min, max) pair [m] and angle a half-width or a "
                f"(min, max) pair [rad], got range {range!r}, angle {angle!r}"
            )
        if not np.all(np.isfinite(aa)):
            raise InvalidInput(f"angle limits must be finite [rad], got {angle!r}")
        self.range = (0.0, float(rr[0])) if rr.size == 1 else (float(rr[0]), float(rr[1]))
        self.angle = (-float(aa[0]), float(aa[0])) if aa.size == 1 else (float(aa[0]), float(aa[1]))
        if not (0.0 <= self.range[0] < self.range[1]) or not self.angle[0] < self.angle[1]:
            raise InvalidInput("range and angle limits must be increasing intervals (range >= 0)")
        self.rng = as_rng(rng)
        if map is not None and not isinstance(map, LandmarkMap):
            raise InvalidInput(f"map must be a LandmarkMap or None, got {type(map).__name__}")
        if max_readings is not None and (
            not isinstance(max_readings, int) or isinstance(max_readings, bool) or max_readings < 1
        ):
            raise InvalidInput("max_readings must be a positive integer or None")
        self.max_readings = max_readings

    def _p(self, p: ArrayLike) -> np.ndarray:
        if isinstance(p, (int, np.integer)) and not isinstance(p, (bool, np.bool_)):
            if self.map is None:
                raise InvalidInput("a landmark id needs the sensor's map; pass coordinates instead")
            return self.map.landmark(p)
        return as_vector(p, 2, "landmark p (an id or (2,) coordinates)")

    # ---------------------------------------------------------------- the model
    def h(self, x: ArrayLike, p: ArrayLike) -> np.ndarray:
        """Noise-free observation ``(r, β)`` of landmark ``p`` (id or coordinates) from ``x``."""
        s, q = as_state(x), self._p(p)
        dx, dy = q[0] - s[0], q[1] - s[1]
        return np.array([math.hypot(dx, dy), wrap(math.atan2(dy, dx) - s[2])])

    def _d(self, x: ArrayLike, p: ArrayLike) -> tuple[float, float, float]:
        return _delta(as_state(x), self._p(p))

    def model_at(self, s: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(h, ∂h/∂x)`` at a checked (3,) state ``s`` for landmark coordinates ``q`` (2,).

        :meth:`h` and :meth:`Hx` in one step, without validating again (a filter's update).

        Raises:
            InvalidInput: The landmark is at the sensor's position (bearing undefined).
        """
        dx, dy, r2 = _delta(s, q)
        h = np.array([math.hypot(dx, dy), wrap(math.atan2(dy, dx) - s[2])])
        return h, _dh_dx(dx, dy, r2)

    def Hx(self, x: ArrayLike, p: ArrayLike) -> np.ndarray:
        """∂h/∂x, (2, 3)."""
        return _dh_dx(*self._d(x, p))

    def Hp(self, x: ArrayLike, p: ArrayLike) -> np.ndarray:
        """∂h/∂p, (2, 2)."""
        dx, dy, r2 = self._d(x, p)
        r = math.sqrt(r2)
        return np.array([[dx / r, dy / r], [-dy / r2, dx / r2]])

    def Hw(self, x: ArrayLike | None = None, p: ArrayLike | None = None) -> np.ndarray:
        """∂h/∂w = I (additive noise), (2, 2)."""
        return np.eye(2)

    def g(self, x: ArrayLike, z: ArrayLike) -> np.ndarray:
        """Landmark position (2,) from the observation ``z = (r, β)`` made at ``x``."""
        s = as_state(x)
        r, b = as_vector(z, 2, "z = (r, beta)")
        return np.array([s[0] + r * math.cos(s[2] + b), s[1] + r * math.sin(s[2] + b)])

    def Gx(self, x: ArrayLike, z: ArrayLike) -> np.ndarray:
        """∂g/∂x, (2, 3)."""
        s = as_state(x)
        r, b = as_vector(z, 2, "z")
        a = s[2] + b
        return np.array([[1.0, 0.0, -r * math.sin(a)], [0.0, 1.0, r * math.cos(a)]])

    def Gz(self, x: ArrayLike, z: ArrayLike) -> np.ndarray:
        """∂g/∂z, (2, 2)."""
        s = as_state(x)
        r, b = as_vector(z, 2, "z")
        a = s[2] + b
        return np.array([[math.cos(a), -r * math.sin(a)], [math.sin(a), r * math.cos(a)]])

    # ---------------------------------------------------------------- readings
    def visible(self, x: ArrayLike) -> list[int]:
        """Ids of the map's landmarks inside the range and field of view from ``x``.

        Raises:
            InvalidInput: Bad ``x`` (the message says which, and what is allowed).
        """
        if self.map is None:
            raise InvalidInput("visible() needs the sensor's map")
        s = as_state(x)
        d = self.map.landmarks - s[:2]
        r = np.hypot(d[:, 0], d[:, 1])
        b = (np.arctan2(d[:, 1], d[:, 0]) - s[2] + math.pi) % (2 * math.pi) - math.pi
        ok = (
            (r >= self.range[0])
            & (r <= self.range[1])
            & (b >= self.angle[0])
            & (b <= self.angle[1])
        )
        return [int(i) for i in np.flatnonzero(ok)]

    def reading(self, x: ArrayLike) -> list[tuple[int, np.ndarray]]:
        """Noisy observations ``[(id, z), ...]`` of the visible landmarks (β wrapped)."""
        ids = self.visible(x)
        if self.max_readings is not None and len(ids) > self.max_readings:
            ids = sorted(self.rng.choice(ids, self.max_readings, replace=False).tolist())
        out = []
        for i in ids:
            z = self.h(x, i)
            if np.any(self.W):
                z = z + self.rng.multivariate_normal(np.zeros(2), self.W)
            z[1] = wrap(z[1])
            out.append((i, z))
        return out

    @staticmethod
    def residual(z: ArrayLike, z_hat: ArrayLike) -> np.ndarray:
        """``z - ẑ`` with the bearing difference wrapped into [-π, π)."""
        return bearing_residual(as_vector(z, 2, "z"), as_vector(z_hat, 2, "z_hat"))


def _delta(s: np.ndarray, q: np.ndarray) -> tuple[float, float, float]:
    """``(dx, dy, r²)`` from the state ``s`` to the landmark ``q``; InvalidInput at r = 0."""
    dx, dy = q[0] - s[0], q[1] - s[1]
    r2 = dx * dx + dy * dy
    if r2 < 1e-24:
        raise InvalidInput("the landmark is at the sensor's position: bearing undefined")
    return dx, dy, r2


def _dh_dx(dx: float, dy: float, r2: float) -> np.ndarray:
    """∂(r, β)/∂(x, y, θ), (2, 3), from :func:`_delta`'s offsets."""
    r = math.sqrt(r2)
    return np.array([[-dx / r, -dy / r, 0.0], [dy / r2, -dx / r2, -1.0]])


def bearing_residual(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """:meth:`RangeBearingSensor.residual` on checked (2,) arrays."""
    return np.array([a[0] - b[0], wrap(a[1] - b[1])])


class CompassSensor:
    """A heading sensor (electronic compass): ``z = θ + w``, ``w ~ N(0, W)``.

    Args:
        W: Noise variance [rad²].
        rng: Seed or Generator.
    """

    def __init__(self, W: float = 0.0, rng: RNGLike = None):
        self.W = np.array([[as_scalar(W, "W")]])
        if self.W[0, 0] < 0:
            raise InvalidInput("W must be >= 0")
        self.rng = as_rng(rng)

    def h(self, x: ArrayLike) -> np.ndarray:
        """Noise-free heading (1,)."""
        return np.array([wrap(as_state(x)[2])])

    def Hx(self, x: ArrayLike | None = None) -> np.ndarray:
        """∂h/∂x = [0, 0, 1], (1, 3)."""
        return np.array([[0.0, 0.0, 1.0]])

    def reading(self, x: ArrayLike) -> np.ndarray:
        """A noisy heading (1,)."""
        z = self.h(x) + (self.rng.normal(0.0, math.sqrt(self.W[0, 0])) if self.W[0, 0] > 0 else 0.0)
        return np.array([wrap(float(z[0]))])

    @staticmethod
    def residual(z: ArrayLike, z_hat: ArrayLike) -> np.ndarray:
        """Wrapped heading difference."""
        a, b = as_vector(z, 1, "z"), as_vector(z_hat, 1, "z_hat")
        return np.array([wrap(float(a[0] - b[0]))])
