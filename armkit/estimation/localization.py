r"""EKF dead reckoning, map-based localisation, map building, EKF-SLAM, and a particle filter.

All follow Corke, *RVC* ch. 6, with the odometry model of :mod:`armkit.mobile.vehicles` and the
range-bearing sensor of :mod:`armkit.mobile.sensors`.

EKF-SLAM keeps ``[x_v; p_1; …; p_M]``. A new landmark is added by state augmentation
(the notes' :math:`Y_z`): :math:`x \leftarrow [x;\ g(x_v, z)]`,
:math:`P \leftarrow Y_z \operatorname{diag}(P, W) Y_z^\top` with
:math:`Y_z = \begin{bmatrix} I & 0 \\ [G_x\ 0] & G_z \end{bmatrix}`. An update with landmark i
uses ``H`` that is zero except for the vehicle's and landmark i's columns, so every product is
done on those columns only: O(n²) per update (the Joseph form expanded for this H), not O(n³).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.stats import chi2

from .._typing import RNGLike
from .._validation import as_rng, as_scalar, as_vector
from ..errors import InvalidInput, SingularityError
from ..mobile.sensors import LandmarkMap, RangeBearingSensor, bearing_residual
from ..mobile.vehicles import check_odometry, odometry_f, odometry_Fv, odometry_Fx
from ..spatial._math import wrap
from .kalman import Step, check_covariance
from .kalman import _ekf_predict as ekf_predict
from .kalman import _ekf_update as ekf_update


def _check_sensor(sensor: object) -> RangeBearingSensor:
    if not isinstance(sensor, RangeBearingSensor):
        raise InvalidInput(f"sensor must be a RangeBearingSensor, got {type(sensor).__name__}")
    return sensor


def check_readings(readings: object) -> list[tuple[int, np.ndarray]]:
    """A time step's readings as ``[(landmark id, (2,) (range, bearing))]``.

    Raises:
        InvalidInput: Not a list of (id, (range, bearing)) pairs with finite values.
    """
    if isinstance(readings, (str, bytes)) or not isinstance(readings, (list, tuple)):
        raise InvalidInput(
            "readings must be a list of (landmark id, (range, bearing)) pairs, as "
            f"RangeBearingSensor.reading returns, got {type(readings).__name__}"
        )
    out = []
    for k, r in enumerate(readings):
        if not isinstance(r, (list, tuple)) or len(r) != 2:
            raise InvalidInput(f"readings[{k}] must be a pair (id, (range, bearing)), got {r!r}")
        i, z = r
        if not isinstance(i, (int, np.integer)) or isinstance(i, bool):
            raise InvalidInput(f"readings[{k}]: the landmark id must be an integer, got {i!r}")
        out.append((int(i), as_vector(z, 2, f"readings[{k}] (range, bearing)")))
    return out


def _vehicle_residual(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = a - b
    d[2] = wrap(d[2])
    return d


def _landmark_block(
    x: np.ndarray, P: np.ndarray, index: dict[int, int], i: int
) -> tuple[np.ndarray, np.ndarray]:
    """(position, 2x2 covariance) of landmark id ``i`` in a stacked state; raises if unseen."""
    k = index.get(i)
    if k is None:
        raise InvalidInput(f"landmark {i} has not been seen; seen: {sorted(index)}")
    return x[k : k + 2].copy(), P[k : k + 2, k : k + 2].copy()


class DeadReckoning:
    """Odometry-only EKF: the uncertainty grows without bound.

    Args:
        V: (2, 2) odometry noise covariance the filter assumes.
        x0, P0: Initial estimate.
    """

    def __init__(self, V: ArrayLike, x0: ArrayLike, P0: ArrayLike):
        self.V = check_covariance(V, 2, "V")
        self.x = as_vector(x0, 3, "x0")
        self.P = check_covariance(P0, 3, "P0")
        self.history: list[Step] = []

    def predict(self, odo: ArrayLike) -> None:
        """Propagate with one odometry reading ``(δd, δθ)``."""
        o = check_odometry(odo)
        x0, P0 = self.x, self.P
        x = self.x
        self.x, self.P = ekf_predict(
            x, self.P, odometry_f(x, o), odometry_Fx(x, o), odometry_Fv(x), self.V
        )
        self.history.append(Step(x0, P0, self.x, self.P))

    step = predict


class MapLocalization(DeadReckoning):
    """EKF localisation against a known map with a range-bearing sensor.

    Args:
        V: Odometry noise covariance the filter assumes.
        sensor: The sensor model (its map gives the landmark positions; its W is used unless
            ``W`` is given).
        x0, P0: Initial estimate.
        W: Measurement noise covariance the filter assumes.
    """

    def __init__(
        self,
        V: ArrayLike,
        sensor: RangeBearingSensor,
        x0: ArrayLike,
        P0: ArrayLike,
        W: ArrayLike | None = None,
    ):
        super().__init__(V, x0, P0)
        if _check_sensor(sensor).map is None:
            raise InvalidInput("map-based localisation needs a sensor with a LandmarkMap")
        self.sensor = sensor
        self.W = sensor.W if W is None else check_covariance(W, 2, "W")

    def update(self, readings: list[tuple[int, np.ndarray]]) -> None:
        """Correct with ``[(id, z), ...]`` (known data association)."""
        readings = check_readings(readings)
        s = self.sensor
        landmarks = s.map
        if landmarks is None:  # checked by __init__; the sensor's map was removed since
            raise InvalidInput("the sensor has no landmark map; MapLocalization needs one")
        for i, z in readings:
            x0, P0 = self.x, self.P
            z_hat, H = s.model_at(self.x, landmarks.landmark(i))
            self.x, self.P, nu, S, K = ekf_update(
                self.x, self.P, z, z_hat, H, self.W, residual=bearing_residual
            )
            self.x[2] = wrap(self.x[2])
            self.history.append(Step(x0, P0, self.x, self.P, nu, S, K, {"landmark": int(i)}))

    def step(self, odo: ArrayLike, readings: list[tuple[int, np.ndarray]]) -> None:  # type: ignore[override]
        """One predict (odometry) and the updates for this time step's readings."""
        self.predict(odo)
        self.update(readings)


class MapBuilding:
    """Estimate landmark positions from readings taken at known vehicle poses.

    Args:
        sensor: Sensor model (range-bearing; its map is not used).
        W: Measurement noise covariance the filter assumes (default: the sensor's).
    """

    def __init__(self, sensor: RangeBearingSensor, W: ArrayLike | None = None):
        self.sensor = _check_sensor(sensor)
        self.W = sensor.W if W is None else check_covariance(W, 2, "W")
        self.x = np.zeros(0)
        self.P = np.zeros((0, 0))
        self.index: dict[int, int] = {}  # landmark id -> position in the state
        self.history: list[Step] = []

    def update(self, x_vehicle: ArrayLike, readings: list[tuple[int, np.ndarray]]) -> None:
        """Add new landmarks and correct the known ones, with the vehicle at ``x_vehicle``."""
        readings = check_readings(readings)
        xv = as_vector(x_vehicle, 3, "x_vehicle")
        s = self.sensor
        for i, z in readings:
            zz = np.asarray(z, float)
            if i not in self.index:
                Gz = s.Gz(xv, zz)
                self.index[i] = len(self.x)
                self.x = np.r_[self.x, s.g(xv, zz)]
                n = len(self.P)
                P = np.zeros((n + 2, n + 2))
                P[:n, :n] = self.P
                P[n:, n:] = Gz @ self.W @ Gz.T
                self.P = P
                continue
            k = self.index[i]
            p = self.x[k : k + 2]
            H = np.zeros((2, len(self.x)))
            H[:, k : k + 2] = s.Hp(xv, p)
            x0, P0 = self.x, self.P
            self.x, self.P, nu, S, K = ekf_update(
                self.x, self.P, zz, s.h(xv, p), H, self.W, residual=RangeBearingSensor.residual
            )
            self.history.append(Step(x0, P0, self.x, self.P, nu, S, K, {"landmark": int(i)}))

    def landmark(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(position, 2x2 covariance) of landmark id ``i``.

        Raises:
            InvalidInput: Bad ``i`` (the message says which, and what is allowed).
        """
        return _landmark_block(self.x, self.P, self.index, i)


@dataclass
class SLAMStep:
    """Log of one EKF-SLAM step (kept small: the vehicle block only, and the innovations)."""

    x_vehicle: np.ndarray
    P_vehicle: np.ndarray
    innovations: list[tuple[int, np.ndarray, np.ndarray]] = field(default_factory=list)


class EKFSLAM:
    """EKF-SLAM with landmark initialisation by state augmentation.

    Args:
        V: Odometry noise covariance the filter assumes.
        sensor: Range-bearing sensor model (its W is used unless ``W`` is given).
        x0, P0: Initial vehicle estimate.
        W: Measurement noise covariance the filter assumes.
        association: "known" (readings carry landmark ids) or "nearest" (nearest neighbour by
            Mahalanobis distance, with a chi-square gate).
        gate: Probability of the association gate for "nearest".
        new_gate: A reading farther than this gate (in probability) from every landmark starts a
            new one; readings between the two gates are ambiguous and are dropped (an individual
            99 % gate alone would start a duplicate for 1 % of the readings).
    """

    def __init__(
        self,
        V: ArrayLike,
        sensor: RangeBearingSensor,
        x0: ArrayLike,
        P0: ArrayLike,
        W: ArrayLike | None = None,
        association: str = "known",
        gate: float = 0.99,
        new_gate: float = 0.99999,
    ):
        self.V = check_covariance(V, 2, "V")
        self.sensor = _check_sensor(sensor)
        self.W = sensor.W if W is None else check_covariance(W, 2, "W")
        self.x = as_vector(x0, 3, "x0")
        self.P = check_covariance(P0, 3, "P0")
        if not isinstance(association, str) or association not in ("known", "nearest"):
            raise InvalidInput(f"association must be 'known' or 'nearest', got {association!r}")
        self.association = association
        g, ng = as_scalar(gate, "gate"), as_scalar(new_gate, "new_gate")
        if not 0.0 < g <= ng < 1.0:
            raise InvalidInput(f"gates must satisfy 0 < gate <= new_gate < 1, got {g}, {ng}")
        self.gate = float(chi2.ppf(g, 2))
        self.new_gate = float(chi2.ppf(ng, 2))
        self.dropped = 0
        self.index: dict[int, int] = {}
        self._next_id = 0
        self.history: list[SLAMStep] = []

    @property
    def n_landmarks(self) -> int:
        """Landmarks in the state."""
        return (len(self.x) - 3) // 2

    def predict(self, odo: ArrayLike) -> None:
        """Vehicle prediction; only the vehicle rows and columns of P change (O(n))."""
        o = check_odometry(odo)
        xv = self.x[:3]
        A, B = odometry_Fx(xv, o), odometry_Fv(xv)
        self.x = self.x.copy()
        self.x[:3] = odometry_f(xv, o)
        P = self.P
        Pvv = A @ P[:3, :3] @ A.T + B @ self.V @ B.T
        Pvm = A @ P[:3, 3:]
        P[:3, :3] = 0.5 * (Pvv + Pvv.T)
        P[:3, 3:] = Pvm
        P[3:, :3] = Pvm.T

    def _augment(self, z: np.ndarray) -> int:
        s = self.sensor
        xv = self.x[:3]
        Gx, Gz = s.Gx(xv, z), s.Gz(xv, z)
        n = len(self.x)
        P = np.empty((n + 2, n + 2))
        P[:n, :n] = self.P
        cross = Gx @ self.P[:3, :]  # (2, n): Yz diag(P, W) Yzᵀ, the new rows
        P[n:, :n] = cross
        P[:n, n:] = cross.T
        Pnn = Gx @ self.P[:3, :3] @ Gx.T + Gz @ self.W @ Gz.T
        P[n:, n:] = 0.5 * (Pnn + Pnn.T)
        self.P = P
        self.x = np.r_[self.x, s.g(xv, z)]
        return n

    def _model(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(h, Hx, Hp) of landmark at state index k, from one evaluation of the geometry."""
        x, y, th, px, py = (
            float(v) for v in (self.x[0], self.x[1], self.x[2], self.x[k], self.x[k + 1])
        )
        dx, dy = px - x, py - y
        r2 = dx * dx + dy * dy
        if r2 < 1e-24:
            raise InvalidInput("a landmark estimate coincides with the vehicle: bearing undefined")
        r = math.sqrt(r2)
        h = np.array([r, wrap(math.atan2(dy, dx) - th)])
        Hp = np.array([[dx / r, dy / r], [-dy / r2, dx / r2]])
        Hx = np.array([[-dx / r, -dy / r, 0.0], [dy / r2, -dx / r2, -1.0]])
        return h, Hx, Hp

    def _update_landmark(self, k: int, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h, Hx, Hp = self._model(k)
        P = self.P
        # M = P Hᵀ from the two non-zero column blocks of H
        M = P[:, :3] @ Hx.T + P[:, k : k + 2] @ Hp.T  # (n, 2)
        HM = Hx @ M[:3] + Hp @ M[k : k + 2]  # H P Hᵀ
        S = 0.5 * (HM + HM.T) + self.W
        nu = np.array([z[0] - h[0], wrap(float(z[1] - h[1]))])
        K = np.linalg.solve(S, M.T).T  # (n, 2)
        self.x = self.x + K @ nu
        self.x[2] = wrap(self.x[2])
        # Joseph form (I - KH) P (I - KH)ᵀ + K W Kᵀ, expanded for this H:
        #   P - K Mᵀ - (M - K (S - W)) Kᵀ + K W Kᵀ   (three rank-2 updates)
        A = M - K @ (S - self.W)
        P -= K @ M.T
        P -= A @ K.T
        P += K @ self.W @ K.T
        self.P = 0.5 * (P + P.T)
        return nu, S

    def update(self, readings: list[tuple[int, np.ndarray]]) -> None:
        """Process ``[(id, z), ...]``; ids are ignored with nearest-neighbour association."""
        readings = check_readings(readings)
        log = SLAMStep(self.x[:3].copy(), self.P[:3, :3].copy())
        for i, z in readings:
            zz = np.asarray(z, float)
            if self.association == "known":
                k = self.index.get(int(i))
                if k is None:
                    self.index[int(i)] = self._augment(zz)
                    continue
            else:
                k, d = self._associate(zz)
                if k is None:
                    if d > self.new_gate:
                        self.index[self._next_id] = self._augment(zz)
                        self._next_id += 1
                    else:
                        self.dropped += 1  # ambiguous: neither a match nor clearly new
                    continue
            nu, S = self._update_landmark(k, zz)
            log.innovations.append((int(i), nu, S))
        self.history.append(log)

    def _associate(self, z: np.ndarray) -> tuple[int | None, float]:
        """(state index of the nearest landmark inside the gate or None, smallest distance)."""
        best, best_d, nearest = None, self.gate, math.inf
        s = self.sensor
        xv = self.x[:3]
        for k in self.index.values():
            p = self.x[k : k + 2]
            Hx, Hp = s.Hx(xv, p), s.Hp(xv, p)
            P = self.P
            S = (
                Hx @ P[:3, :3] @ Hx.T
                + Hx @ P[:3, k : k + 2] @ Hp.T
                + Hp @ P[k : k + 2, :3] @ Hx.T
                + Hp @ P[k : k + 2, k : k + 2] @ Hp.T
                + self.W
            )
            nu = RangeBearingSensor.residual(z, s.h(xv, p))
            d = float(nu @ np.linalg.solve(S, nu))
            nearest = min(nearest, d)
            if d < best_d:
                best, best_d = k, d
        return best, nearest

    def step(self, odo: ArrayLike, readings: list[tuple[int, np.ndarray]]) -> None:
        """One predict (odometry) and the updates for this time step's readings."""
        self.predict(odo)
        self.update(readings)

    def landmark(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(position, 2x2 covariance) of landmark ``i``.

        Raises:
            InvalidInput: Bad ``i`` (the message says which, and what is allowed).
        """
        return _landmark_block(self.x, self.P, self.index, i)

    @property
    def landmarks(self) -> np.ndarray:
        """(M, 2) estimated landmark positions, in the order they were added."""
        return self.x[3:].reshape(-1, 2).copy()


class ParticleFilter:
    """Monte-Carlo localisation against a known map.

    Args:
        map: The landmarks.
        V: Odometry noise covariance used to spread particles.
        W: Range-bearing noise covariance of the likelihood.
        n: Number of particles.
        x0: Initial state; particles start spread by ``P0`` around it.
        P0: (3, 3) initial spread.
        rng: Seed or Generator.
        sensor: The sensor model (for h); default: a range-bearing sensor on ``map``.
    """

    def __init__(
        self,
        map: LandmarkMap,
        V: ArrayLike,
        W: ArrayLike,
        n: int,
        x0: ArrayLike,
        P0: ArrayLike,
        rng: RNGLike = None,
        sensor: RangeBearingSensor | None = None,
    ):
        self.V = check_covariance(V, 2, "V")
        self.W = check_covariance(W, 2, "W")
        if np.linalg.eigvalsh(self.W)[0] <= 0:
            raise InvalidInput("W must be positive definite: the particle weights need its inverse")
        if not isinstance(n, int) or isinstance(n, bool) or not 10 <= n <= 10**7:
            raise InvalidInput(f"n must be an integer in [10, 1e7], got {n!r}")
        if not isinstance(map, LandmarkMap):
            raise InvalidInput(f"map must be a LandmarkMap, got {type(map).__name__}")
        self.rng = as_rng(rng)
        self.sensor = RangeBearingSensor(map, self.W) if sensor is None else _check_sensor(sensor)
        self.particles = self.rng.multivariate_normal(
            as_vector(x0, 3, "x0"), check_covariance(P0, 3, "P0"), n
        )
        self.weights = np.full(n, 1.0 / n)
        self._Winv = np.linalg.inv(self.W)

    def predict(self, odo: ArrayLike) -> None:
        """Move every particle by the odometry plus sampled noise."""
        o = check_odometry(odo)
        noise = self.rng.multivariate_normal(np.zeros(2), self.V, len(self.particles))
        d = o[0] + noise[:, 0]
        th = self.particles[:, 2]
        self.particles[:, 0] += d * np.cos(th)
        self.particles[:, 1] += d * np.sin(th)
        self.particles[:, 2] = (th + o[1] + noise[:, 1] + math.pi) % (2 * math.pi) - math.pi

    def update(self, readings: list[tuple[int, np.ndarray]]) -> None:
        """Weight particles by the readings' likelihood; resample when the weights degenerate."""
        readings = check_readings(readings)
        if not readings:
            return
        logw = np.log(np.maximum(self.weights, 1e-300))
        for i, z in readings:
            p = self.sensor.map.landmark(int(i))  # type: ignore[union-attr]
            d = p - self.particles[:, :2]
            zh = np.c_[
                np.hypot(d[:, 0], d[:, 1]),
                (np.arctan2(d[:, 1], d[:, 0]) - self.particles[:, 2] + math.pi) % (2 * math.pi)
                - math.pi,
            ]
            nu = np.asarray(z, float) - zh
            nu[:, 1] = (nu[:, 1] + math.pi) % (2 * math.pi) - math.pi
            logw += -0.5 * np.einsum("ki,ij,kj->k", nu, self._Winv, nu)
        logw -= logw.max()
        w = np.exp(logw)
        self.weights = w / w.sum()
        if 1.0 / np.sum(self.weights**2) < 0.5 * len(self.weights):
            self._resample()

    def _resample(self) -> None:
        n = len(self.weights)
        positions = (self.rng.random() + np.arange(n)) / n  # systematic resampling
        idx = np.minimum(np.searchsorted(np.cumsum(self.weights), positions), n - 1)
        self.particles = self.particles[idx].copy()
        self.weights = np.full(n, 1.0 / n)

    def step(self, odo: ArrayLike, readings: list[tuple[int, np.ndarray]]) -> None:
        """One predict and update."""
        self.predict(odo)
        self.update(readings)

    @property
    def x(self) -> np.ndarray:
        """Weighted mean state (the heading as a circular mean)."""
        w = self.weights
        th = math.atan2(
            float(w @ np.sin(self.particles[:, 2])), float(w @ np.cos(self.particles[:, 2]))
        )
        return np.array([w @ self.particles[:, 0], w @ self.particles[:, 1], th])

    @property
    def P(self) -> np.ndarray:
        """Weighted covariance of the particles (heading residuals wrapped)."""
        d = self.particles - self.x
        d[:, 2] = (d[:, 2] + math.pi) % (2 * math.pi) - math.pi
        return (self.weights[:, None] * d).T @ d


def nees(x_true: ArrayLike, x_est: ArrayLike, P: ArrayLike, angle_index: int | None = 2) -> float:
    """Normalised estimation error squared ``eᵀ P⁻¹ e`` (heading error wrapped).

    Raises:
        InvalidInput: Shapes that do not match, non-finite values, P not a covariance or an
            ``angle_index`` outside the state.
        SingularityError: P is singular.
    """
    xt = as_vector(x_true, None, "x_true")
    e = xt - as_vector(x_est, len(xt), "x_est")
    Pm = check_covariance(P, len(xt), "P")
    if angle_index is not None:
        if not isinstance(angle_index, (int, np.integer)) or not 0 <= angle_index < len(e):
            raise InvalidInput(f"angle_index must be None or in [0, {len(e)}), got {angle_index!r}")
        e[angle_index] = wrap(float(e[angle_index]))
    try:
        out = float(e @ np.linalg.solve(Pm, e))
    except np.linalg.LinAlgError as err:
        raise SingularityError(f"P is singular: {err}") from err
    if not math.isfinite(out):
        raise InvalidInput("the NEES overflows; the error is too large for this covariance")
    return out
