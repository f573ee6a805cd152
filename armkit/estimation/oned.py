r"""The course notes' exercises on a line: a robot at :math:`x_v` with landmarks :math:`x_i`.

Odometry :math:`x_v^{k+1} = x_v^k + \delta_d + v_d`, :math:`v_d \sim N(0, \sigma_d^2)`;
range to a landmark ahead :math:`z = x_i - x_v + w_r`, :math:`w_r \sim N(0, \sigma_r^2)`.
Each function runs the Kalman equations on a sequence and returns every step's estimate.

1. :func:`dead_reckoning_1d`: prediction only, :math:`P^{k+1} = P^k + \sigma_d^2`, so
   :math:`P^k = P^0 + k\sigma_d^2`.
2. :func:`localization_1d`: one known landmark; ``H = -1`` (the range shrinks as the robot
   advances), :math:`S = P + \sigma_r^2`, :math:`K = P H / S`.
3. :func:`mapping_1d`: the robot's position is known; landmarks are the state
   (:math:`H = e_i`, :math:`S = P_{ii} + \sigma_r^2`); a new landmark is appended with
   variance :math:`\sigma_r^2`.
4. :func:`slam_1d`: both; :math:`H = (-1, 0, \dots, 1, \dots, 0)`,
   :math:`S = P_{vv} - P_{vi} - P_{iv} + P_{ii} + \sigma_r^2`, and a new landmark enters by
   :math:`P \leftarrow Y_z \operatorname{diag}(P, \sigma_r^2) Y_z^\top` with :math:`Y_z` the
   identity plus a 1 in the new row at the robot's column (the notes' :math:`Y_z`).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_scalar
from ..errors import InvalidInput


@dataclass(frozen=True)
class Run1D:
    """Estimates after every step, the initial estimate first.

    Attributes:
        x: Mean after each step.
        P: Covariance after each step.
        nu: Innovation of each update.
        S: Innovation variance of each update.
        K: Gain of each update.
    """

    x: list[np.ndarray]
    P: list[np.ndarray]
    nu: list[float]
    S: list[float]
    K: list[np.ndarray]

    def __post_init__(self) -> None:
        with np.errstate(all="ignore"):
            finite = all(
                np.all(np.isfinite(np.asarray(v, dtype=float)))
                for seq in (self.x, self.P, self.nu, self.S, self.K)
                for v in seq
            )
        if not finite:
            raise InvalidInput(
                "the run overflows (positions, odometry or variances too large for finite "
                "estimates); scale the problem"
            )


def _update(x: np.ndarray, P: np.ndarray, H: np.ndarray, nu: float, r: float):
    """Scalar-measurement Kalman update (Joseph form): returns (x, P, S, K)."""
    S = float(H @ P @ H) + r
    K = P @ H / S
    I_KH = np.eye(len(x)) - np.outer(K, H)
    return x + K * nu, I_KH @ P @ I_KH.T + np.outer(K, K) * r, S, K


def _pos(v: ArrayLike, name: str) -> float:
    x = as_scalar(v, name)
    if not 0.0 <= x <= 1e100:
        raise InvalidInput(f"{name} must be in [0, 1e100], got {x}")
    return x


def _quiet(fn):
    """Run under ``np.errstate(all="ignore")``: an overflow is then reported by Run1D."""

    @functools.wraps(fn)
    def run(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)

    return run


def _positive(v: ArrayLike, name: str) -> float:
    x = _pos(v, name)
    if x <= 0:
        raise InvalidInput(f"{name} must be > 0 (a range sensor has noise), got {x}")
    return x


def _seq(v: object, name: str) -> list:
    if (
        isinstance(v, (str, bytes, dict))
        or not hasattr(v, "__len__")
        or (isinstance(v, np.ndarray) and v.ndim != 1)
    ):
        raise InvalidInput(
            f"{name} must be a sequence (one entry per step), got {type(v).__name__}"
        )
    return list(v)  # type: ignore[call-overload]  # a sized sequence: checked above


def _obs(obs: object, k: int) -> list[tuple[int, float]]:
    """Step k's readings: [(landmark id, measured offset)]."""
    if (
        isinstance(obs, (str, bytes, dict))
        or not hasattr(obs, "__iter__")
        or (isinstance(obs, np.ndarray) and obs.ndim == 0)
    ):
        raise InvalidInput(f"readings[{k}] must be a list of (landmark id, value) pairs")
    out = []
    for r in obs:
        if not isinstance(r, (tuple, list)) or len(r) != 2 or not isinstance(r[0], int):
            raise InvalidInput(f"readings[{k}] must hold (landmark id, value) pairs, got {r!r}")
        out.append((r[0], as_scalar(r[1], f"readings[{k}] value")))
    return out


@_quiet
def dead_reckoning_1d(x0: float, P0: float, odometry: Sequence[float], sigma_d: float) -> Run1D:
    """Dead reckoning on a line: ``x += δd``, ``P += σ_d²`` per step."""
    x, P = np.array([as_scalar(x0, "x0")]), np.array([[_pos(P0, "P0")]])
    q = _pos(sigma_d, "sigma_d") ** 2
    xs, Ps = [x.copy()], [P.copy()]
    for d in _seq(odometry, "odometry"):
        with np.errstate(all="ignore"):  # an overflow is reported by Run1D
            x = x + as_scalar(d, "odometry")
        P = P + q
        xs.append(x.copy())
        Ps.append(P.copy())
    return Run1D(xs, Ps, [], [], [])


@_quiet
def localization_1d(
    x0: float,
    P0: float,
    odometry: Sequence[float],
    ranges: Sequence[float | None],
    landmark: float,
    sigma_d: float,
    sigma_r: float,
) -> Run1D:
    """Localisation with one landmark at ``landmark``.

    Predict with each odometry, then update with that step's range (``None``: no reading).

    Raises:
        InvalidInput: Bad ``x0``, ``P0``, ``odometry``, ``ranges``, ``landmark``, ``sigma_d`` or
            ``sigma_r`` (the message says which, and what is allowed).
    """
    odometry, ranges = _seq(odometry, "odometry"), _seq(ranges, "ranges")
    if len(odometry) != len(ranges):
        raise InvalidInput("odometry and ranges must have one entry per step")
    x, P = as_scalar(x0, "x0"), _pos(P0, "P0")
    q, r = _pos(sigma_d, "sigma_d") ** 2, _positive(sigma_r, "sigma_r") ** 2
    xi = as_scalar(landmark, "landmark")
    xs, Ps, nus, Ss, Ks = [np.array([x])], [np.array([[P]])], [], [], []
    for d, z in zip(odometry, ranges, strict=True):
        x, P = x + as_scalar(d, "odometry"), P + q
        if z is not None:
            H = -1.0
            nu = as_scalar(z, "range") - (xi - x)
            S = H * P * H + r
            K = P * H / S
            x, P = x + K * nu, (1 - K * H) * P * (1 - K * H) + K * r * K
            nus.append(nu)
            Ss.append(S)
            Ks.append(np.array([K]))
        xs.append(np.array([x]))
        Ps.append(np.array([[P]]))
    return Run1D(xs, Ps, nus, Ss, Ks)


@_quiet
def mapping_1d(
    robot_positions: Sequence[float],
    readings: Sequence[Sequence[tuple[int, float]]],
    sigma_r: float,
) -> tuple[Run1D, dict[int, int]]:
    """Map building with the robot's position known exactly at every step.

    Returns the run and ``{landmark id: index in the state}``.

    Raises:
        InvalidInput: Bad ``robot_positions``, ``readings`` or ``sigma_r`` (the message says which,
            and what is allowed).
    """
    robot_positions, readings = _seq(robot_positions, "robot_positions"), _seq(readings, "readings")
    if len(robot_positions) != len(readings):
        raise InvalidInput("robot_positions and readings must have one entry per step")
    r = _positive(sigma_r, "sigma_r") ** 2
    x, P = np.zeros(0), np.zeros((0, 0))
    index: dict[int, int] = {}
    xs, Ps, nus, Ss, Ks = [x.copy()], [P.copy()], [], [], []
    for k, (xv, obs) in enumerate(zip(robot_positions, readings, strict=True)):
        xv = as_scalar(xv, "robot_positions")
        for i, z in _obs(obs, k):
            if i not in index:
                index[i] = len(x)
                x = np.r_[x, xv + z]
                n = len(P)
                Pn = np.zeros((n + 1, n + 1))
                Pn[:n, :n] = P
                Pn[n, n] = r
                P = Pn
                continue
            k = index[i]
            H = np.zeros(len(x))
            H[k] = 1.0
            nu = z - (x[k] - xv)
            x, P, S, K = _update(x, P, H, nu, r)
            nus.append(nu)
            Ss.append(S)
            Ks.append(K)
        xs.append(x.copy())
        Ps.append(P.copy())
    return Run1D(xs, Ps, nus, Ss, Ks), index


@_quiet
def slam_1d(
    x0: float,
    P0: float,
    odometry: Sequence[float],
    readings: Sequence[Sequence[tuple[int, float]]],
    sigma_d: float,
    sigma_r: float,
) -> tuple[Run1D, dict[int, int]]:
    """SLAM on a line: the state is ``[x_v, x_1, ..., x_M]``; landmarks enter by ``Y_z``.

    Raises:
        InvalidInput: Bad ``x0``, ``P0``, ``odometry``, ``readings``, ``sigma_d`` or ``sigma_r``
            (the message says which, and what is allowed).
    """
    odometry, readings = _seq(odometry, "odometry"), _seq(readings, "readings")
    if len(odometry) != len(readings):
        raise InvalidInput("odometry and readings must have one entry per step")
    q, r = _pos(sigma_d, "sigma_d") ** 2, _positive(sigma_r, "sigma_r") ** 2
    x = np.array([as_scalar(x0, "x0")])
    P = np.array([[_pos(P0, "P0")]])
    index: dict[int, int] = {}
    xs, Ps, nus, Ss, Ks = [x.copy()], [P.copy()], [], [], []
    for k, (d, obs) in enumerate(zip(odometry, readings, strict=True)):
        x = x.copy()
        x[0] += as_scalar(d, "odometry")
        P = P.copy()
        P[0, 0] += q
        for i, z in _obs(obs, k):
            if i not in index:
                n = len(x)
                index[i] = n
                x = np.r_[x, x[0] + z]
                Yz = np.zeros((n + 1, n + 1))
                Yz[:n, :n] = np.eye(n)
                Yz[n, 0] = 1.0
                Yz[n, n] = 1.0
                big = np.zeros((n + 1, n + 1))
                big[:n, :n] = P
                big[n, n] = r
                P = Yz @ big @ Yz.T
                continue
            k = index[i]
            H = np.zeros(len(x))
            H[0], H[k] = -1.0, 1.0
            nu = z - (x[k] - x[0])
            x, P, S, K = _update(x, P, H, nu, r)
            nus.append(nu)
            Ss.append(S)
            Ks.append(K)
        xs.append(x.copy())
        Ps.append(P.copy())
    return Run1D(xs, Ps, nus, Ss, Ks), index
