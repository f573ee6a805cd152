"""The :class:`Trajectory` type: time-major samples in true seconds, plus an exact evaluator."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_array, as_scalar
from ..errors import InvalidInput, TrajectoryError

#: (tau: (M,) times from the piece's start) -> (q, qd, qdd, jerk), each (M, n)
Evaluator = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]

_T_EPS = 1e-12


@dataclass(frozen=True)
class Piece:
    """A stretch of trajectory on ``[start, start + duration]`` with its own evaluator."""

    start: float
    duration: float
    evaluate: Evaluator


#: The most samples a trajectory (or a simulation) may have: 10⁷, 80 MB per joint column.
MAX_SAMPLES = 10_000_000
#: The longest duration armkit times [s] (Ruckig advises durations below 7e3 s).
MAX_DURATION = 1e6
#: The shortest duration of a classic profile [s].
MIN_DURATION = 1e-6


def check_duration(duration: ArrayLike, name: str = "duration") -> float:
    """A duration in (0, MAX_DURATION] seconds.

    Raises:
        InvalidInput: Not a number, not > 0, or longer than ``MAX_DURATION``.
    """
    T = as_scalar(duration, name)
    if not MIN_DURATION <= T <= MAX_DURATION:
        raise InvalidInput(
            f"{name} must be in [{MIN_DURATION:g}, {MAX_DURATION:g}] seconds, got {T}"
        )
    return T


def time_grid(duration: float, dt: float) -> np.ndarray:
    """``0, dt, 2 dt, ...`` up to ``duration``, with ``duration`` itself as the last sample.

    The k-th sample is at exactly ``k * dt`` seconds (no drift from accumulated sums).

    Raises:
        InvalidInput: ``duration`` < 0, a bad ``dt``, or more than ``MAX_SAMPLES`` samples.
    """
    duration = as_scalar(duration, "duration")
    dt = check_dt(dt)
    if duration < 0:
        raise InvalidInput(f"duration must be >= 0 seconds, got {duration}")
    if duration / dt > MAX_SAMPLES:
        raise InvalidInput(
            f"duration {duration:g} s at dt = {dt:g} s gives {duration / dt:.3g} samples, more "
            f"than {MAX_SAMPLES:g}; use a larger dt"
        )
    n = int(np.floor(duration / dt + 1e-9))
    t = np.arange(n + 1) * dt
    if duration - t[-1] > 1e-9 * max(1.0, duration):
        t = np.append(t, duration)
    else:
        t[-1] = duration
    return t


def check_dt(dt: object) -> float:
    """A positive, finite sampling period [s].

    Raises:
        InvalidInput: Not a finite number > 0.
    """
    v = as_scalar(dt, "dt")
    if v <= 0:
        raise InvalidInput(f"dt must be > 0 seconds, got {v}")
    return v


class Trajectory:
    """A joint-space trajectory: ``t`` (N,) [s] and ``q``, ``qd``, ``qdd``, ``jerk`` (N, n).

    Arrays are time-major (one row per sample). ``sample(t)`` evaluates the trajectory exactly
    at any time inside ``[0, duration]`` (from its Ruckig profiles, polynomials, or Hermite
    interpolation of samples, whichever built it). Immutable.

    Attributes:
        t: Sample times [s], ``t[k] = k * dt``, ending exactly at ``duration``.
        q, qd, qdd, jerk: Positions [rad or m], velocities, accelerations and jerks.
        limits: Limits used to build it, for checks and plots: a dict with any of ``"q"``
            (a (2, n) array), ``"qd"``, ``"qdd"``, ``"jerk"`` ((n,) arrays).
        joint_names: Names of the n joints, when known.
    """

    def __init__(
        self,
        pieces: Sequence[Piece],
        dt: float,
        *,
        limits: dict[str, np.ndarray] | None = None,
        joint_names: Sequence[str] | None = None,
        info: dict[str, Any] | None = None,
    ):
        if not pieces:
            raise InvalidInput("a trajectory needs at least one piece")
        self._pieces = tuple(pieces)
        self._starts = np.array([p.start for p in pieces])
        self.dt = check_dt(dt)
        self.duration = float(pieces[-1].start + pieces[-1].duration)
        self.t = time_grid(self.duration, self.dt)
        q, qd, qdd, jerk = self._eval(self.t)
        for a in (q, qd, qdd, jerk, self.t):
            a.flags.writeable = False
        self.q, self.qd, self.qdd, self.jerk = q, qd, qdd, jerk
        self.limits = dict(limits or {})
        self.joint_names = tuple(joint_names) if joint_names is not None else None
        self.info = dict(info or {})

    # ----------------------------------------------------------------- evaluation
    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.q.shape[1])

    def _eval(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        if len(t) == 0:  # no times: four (0, n) arrays
            return tuple(np.empty((0, self.n)) for _ in range(4))
        idx = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._pieces) - 1)
        if np.all(idx[1:] >= idx[:-1]):  # sorted times (the sample grid): a slice per piece
            edges = np.searchsorted(idx, np.arange(len(self._pieces) + 1))
            runs = [(i, slice(edges[i], edges[i + 1])) for i in range(len(self._pieces))]
            runs = [(i, sel) for i, sel in runs if sel.stop > sel.start]
        else:
            runs = [(i, idx == i) for i in np.unique(idx)]
        out = None
        for i, sel in runs:
            p = self._pieces[i]
            tau = np.clip(t[sel] - p.start, 0.0, p.duration)
            vals = p.evaluate(tau)
            if out is None:
                out = [np.empty((len(t), vals[0].shape[1])) for _ in range(4)]
            for o, v in zip(out, vals, strict=True):
                o[sel] = v
        return tuple(out)  # type: ignore[arg-type]

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at time ``t`` [s], each (n,).

        Raises:
            TrajectoryError: ``t`` is outside ``[0, duration]``.
        """
        tv = as_scalar(t, "t")
        if tv < -_T_EPS or tv > self.duration + _T_EPS:
            raise TrajectoryError(
                f"t = {tv} s is outside the trajectory's time range [0, {self.duration:.6g}] s"
            )
        q, qd, qdd, _ = self._eval(np.array([min(max(tv, 0.0), self.duration)]))
        return q[0], qd[0], qdd[0]

    __call__ = sample

    def sample_many(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd, jerk)`` at each time of an array ``t``, each (len(t), n).

        Raises:
            InvalidInput: Bad ``t`` (the message says which, and what is allowed).
            TrajectoryError: The trajectory cannot be computed or sampled as asked (the message says
                why).
        """
        tv = as_array(t, "t")
        if tv.ndim != 1 or not np.all(np.isfinite(tv)):
            raise InvalidInput("t must be a 1-D array of finite times")
        if tv.size and (tv.min() < -_T_EPS or tv.max() > self.duration + _T_EPS):
            raise TrajectoryError(
                f"times must lie in [0, {self.duration:.6g}] s, got [{tv.min()}, {tv.max()}]"
            )
        return self._eval(np.clip(tv, 0.0, self.duration))  # type: ignore[return-value]

    def resample(self, dt: float) -> Trajectory:
        """The same motion sampled every ``dt`` seconds."""
        return Trajectory(
            self._pieces, dt, limits=self.limits, joint_names=self.joint_names, info=self.info
        )

    # ----------------------------------------------------------------- combination
    def __add__(self, other: Trajectory) -> Trajectory:
        return concatenate([self, other])

    # ----------------------------------------------------------------- checks and display
    def check_limits(self, rtol: float = 1e-9) -> list[str]:
        """Samples outside ``self.limits`` (relative tolerance ``rtol``), as readable lines."""
        return _violations(self, self.limits, rtol)

    def plot(self, *, show_limits: bool = True, axes: Any = None) -> Any:
        """Plot q, qd and qdd against t (matplotlib), with the limits dashed; returns the figure."""
        import matplotlib.pyplot as plt

        if axes is None:
            fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
        else:
            fig = axes[0].figure
        names = self.joint_names or [f"q{j + 1}" for j in range(self.n)]
        rows = (
            ("q", self.q, "position"),
            ("qd", self.qd, "velocity"),
            ("qdd", self.qdd, "acceleration"),
        )
        for ax, (key, data, label) in zip(axes, rows, strict=True):
            lines = ax.plot(self.t, data)
            if show_limits and key in self.limits:
                lim = np.asarray(self.limits[key])
                for j, line in enumerate(lines):
                    if lim.ndim == 2:
                        lo, hi = lim[0, j], lim[1, j]
                    else:
                        lo, hi = -lim[j], lim[j]
                    for v in (lo, hi):
                        if np.isfinite(v):
                            ax.axhline(v, color=line.get_color(), ls="--", lw=0.8, alpha=0.6)
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[0].legend(names, ncol=min(len(names), 7), fontsize="small", loc="upper right")
        axes[-1].set_xlabel("t [s]")
        return fig

    def __repr__(self) -> str:
        return (
            f"Trajectory(n={self.n}, duration={self.duration:.6g} s, samples={len(self.t)}, "
            f"dt={self.dt:g} s)"
        )


def concatenate(trajectories: Sequence[Trajectory], tol: float = 1e-9) -> Trajectory:
    """Join consecutive trajectories end to start; they must meet in position and velocity.

    Raises:
        TrajectoryError: A junction jumps in position or velocity by more than ``tol``, or the
            joint counts differ.
    """
    if isinstance(trajectories, Trajectory) or not isinstance(trajectories, (list, tuple)):
        raise InvalidInput(
            f"concatenate takes a list of Trajectory objects, got {type(trajectories).__name__}"
        )
    trajs = list(trajectories)
    if not trajs:
        raise InvalidInput("concatenate needs at least one trajectory")
    for a in trajs:
        if not isinstance(a, Trajectory):
            raise InvalidInput(f"can only concatenate Trajectory objects, got {type(a).__name__}")
    pieces: list[Piece] = []
    offset = 0.0
    for k, tr in enumerate(trajs):
        if k > 0:
            prev = trajs[k - 1]
            if prev.n != tr.n:
                raise TrajectoryError(f"trajectory {k} has {tr.n} joints, the previous {prev.n}")
            dq = float(np.max(np.abs(prev.q[-1] - tr.q[0])))
            dv = float(np.max(np.abs(prev.qd[-1] - tr.qd[0])))
            if dq > tol or dv > tol:
                raise TrajectoryError(
                    f"trajectory {k} does not start where trajectory {k - 1} ends: position jump "
                    f"{dq:.3g}, velocity jump {dv:.3g} (allowed {tol:g}); consecutive pieces must "
                    "be continuous in position and velocity"
                )
        for p in tr._pieces:
            pieces.append(Piece(offset + p.start, p.duration, p.evaluate))
        offset += tr.duration
    first = trajs[0]
    return Trajectory(pieces, first.dt, limits=first.limits, joint_names=first.joint_names)


def _violations(tr: Trajectory, limits: dict[str, np.ndarray], rtol: float) -> list[str]:
    out = []
    for key, data in (("qd", tr.qd), ("qdd", tr.qdd), ("jerk", tr.jerk)):
        if key not in limits:
            continue
        lim = np.asarray(limits[key])
        over = np.abs(data) > lim * (1.0 + rtol) + 1e-12
        for k, j in zip(*np.nonzero(over), strict=True):
            out.append(
                f"{key}[{j}] = {data[k, j]:.6g} at t = {tr.t[k]:.6g} s exceeds ±{lim[j]:.6g}"
            )
            if len(out) > 20:
                return out
    if "q" in limits:
        lo, hi = np.asarray(limits["q"])
        for k, j in zip(*np.nonzero((tr.q < lo - 1e-12) | (tr.q > hi + 1e-12)), strict=True):
            out.append(
                f"q[{j}] = {tr.q[k, j]:.6g} at t = {tr.t[k]:.6g} s "
                f"outside [{lo[j]:.6g}, {hi[j]:.6g}]"
            )
            if len(out) > 20:
                return out
    return out


def hermite_evaluator(t: np.ndarray, q: np.ndarray, qd: np.ndarray) -> Evaluator:
    """Cubic Hermite interpolation of samples (positions and velocities), for sampled motions.

    Accelerations and jerks come from the cubic pieces.
    """
    t = np.asarray(t, float)
    q = np.asarray(q, float)
    qd = np.asarray(qd, float)

    def ev(tau: np.ndarray):
        k = np.clip(np.searchsorted(t, tau, side="right") - 1, 0, len(t) - 2)
        h = (t[k + 1] - t[k])[:, None]
        s = ((tau - t[k])[:, None]) / h
        p0, p1, m0, m1 = q[k], q[k + 1], qd[k] * h, qd[k + 1] * h
        s2, s3 = s * s, s * s * s
        pos = (
            (2 * s3 - 3 * s2 + 1) * p0
            + (s3 - 2 * s2 + s) * m0
            + (-2 * s3 + 3 * s2) * p1
            + (s3 - s2) * m1
        )
        vel = (
            (6 * s2 - 6 * s) * p0
            + (3 * s2 - 4 * s + 1) * m0
            + (-6 * s2 + 6 * s) * p1
            + (3 * s2 - 2 * s) * m1
        ) / h
        acc = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / h**2
        jrk = (12 * p0 + 6 * m0 - 12 * p1 + 6 * m1) / h**3 * np.ones_like(s)
        return pos, vel, acc, jrk

    return ev
