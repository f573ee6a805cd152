r"""Following a plan: a planned path handed to a controller and driven by a vehicle model.

:func:`drive` gives the path's points to :class:`~armkit.mobile.PurePursuit` and simulates a
vehicle (:class:`~armkit.mobile.Bicycle`, :class:`~armkit.mobile.Unicycle`, ...) with
:func:`armkit.mobile.simulate`; a car-like path (with ``poses``) starts from its first pose, a
grid path facing its second point. The driven trajectory is then checked against the grid
on its own: every point along it, at most a tenth of a cell apart, must be on a free cell;
the result lists the occupied cells it entered and when. Pure pursuit cuts corners by up to
about its lookahead, so plan on a grid inflated by that much (plus the robot's radius) when
the driven path must stay clear.

:meth:`Drive.plot` draws the map, the plan and the driven path; :meth:`Drive.animate` returns
a matplotlib animation of the drive; :meth:`armkit.viz.Viewer.occupancy` and
:meth:`~armkit.viz.Viewer.path` draw the same on Meshcat's ground plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_scalar
from ..errors import InvalidInput, NotSupported
from ..mobile import PurePursuit, simulate
from .grid import OccupancyGrid, as_grid
from .path import NavPath


@dataclass(frozen=True)
class Drive:
    """The outcome of :func:`drive`.

    Attributes:
        run: The :class:`~armkit.mobile.SimulationResult` (times, states, inputs).
        arrived: The controller reached the end of the path.
        collisions: (K, 2) occupied cells the driven path entered, in order (empty: none).
        first_collision: Time [s] of the first entry into an occupied cell, or None.
        deviation: Largest distance [m] of the driven path from the planned one.
    """

    run: Any
    arrived: bool
    collisions: np.ndarray
    first_collision: float | None
    deviation: float
    grid: OccupancyGrid
    path: NavPath

    @property
    def clear(self) -> bool:
        """Arrived without entering an occupied cell."""
        return self.arrived and not len(self.collisions)

    def plot(self, ax: Any = None) -> Any:
        """The map, the plan (blue) and the driven path (orange); returns the axes."""
        ax = self.grid.plot(ax=ax, path=self.path)
        x = self.run.x
        ax.plot(x[:, 0], x[:, 1], "-", color="tab:orange", lw=1.5, label="driven")
        if len(self.collisions):
            c = self.grid.cell_to_world(self.collisions)
            ax.plot(c[:, 0], c[:, 1], "x", color="red", label="collision")
        ax.legend(loc="best")
        return ax

    def animate(self, interval: int = 30, every: int = 2) -> Any:
        """A matplotlib ``FuncAnimation`` of the drive (``every``-th state, ``interval`` ms)."""
        import matplotlib.pyplot as plt
        from matplotlib.animation import FuncAnimation

        fig, ax = plt.subplots()
        self.grid.plot(ax=ax, path=self.path)
        x = self.run.x[::every]
        (trail,) = ax.plot([], [], "-", color="tab:orange", lw=1.5)
        (body,) = ax.plot([], [], "o", color="tab:orange")
        size = 2.0 * self.grid.cell_size
        (nose,) = ax.plot([], [], "-", color="k", lw=2)

        def frame(k: int) -> tuple:
            trail.set_data(x[: k + 1, 0], x[: k + 1, 1])
            body.set_data([x[k, 0]], [x[k, 1]])
            tip = x[k, :2] + size * np.array([math.cos(x[k, 2]), math.sin(x[k, 2])])
            nose.set_data([x[k, 0], tip[0]], [x[k, 1], tip[1]])
            return trail, body, nose

        anim = FuncAnimation(fig, frame, frames=len(x), interval=interval, blit=True)
        plt.close(fig)
        return anim


def drive(
    grid: OccupancyGrid,
    path: NavPath,
    vehicle: Any,
    *,
    speed: float = 0.5,
    lookahead: float | None = None,
    dt: float = 0.05,
    duration: float | None = None,
) -> Drive:
    """Drive ``vehicle`` along ``path`` with pure pursuit and check the drive on ``grid``.

    Args:
        grid: The map to check the driven path against (the true one).
        path: A successful :class:`NavPath`.
        vehicle: An armkit vehicle model.
        speed: Cruise speed [m/s], at most 1000.
        lookahead: Pure pursuit's lookahead [m] (default: two cells).
        dt: Simulation step [s].
        duration: Time limit [s] (default: three times the path length at ``speed``, + 10 s).

    Raises:
        InvalidInput: Not a grid, an unsuccessful or too short path, or bad numbers.
        NotSupported: A path that reverses (Reeds-Shepp): pure pursuit drives forward.
    """
    as_grid(grid)
    if not isinstance(path, NavPath) or not path.success or len(path.points) < 2:
        raise InvalidInput("path must be a successful NavPath with at least two points")
    v = as_scalar(speed, "speed")
    if not 0.0 < v <= 1000.0:
        raise InvalidInput(f"speed must be in (0, 1000] m/s, got {v}")
    Ld = 2.0 * grid.cell_size if lookahead is None else as_scalar(lookahead, "lookahead")
    if not 0.0 < Ld <= 1e6:
        raise InvalidInput(f"lookahead must be in (0, 1e6] m, got {Ld}")
    pts = np.asarray(path.points, dtype=float)
    if path.poses and _reverses(path):
        raise NotSupported(
            "the path drives in reverse in places (Reeds-Shepp); pure pursuit follows forward "
            "paths only: plan with RRTPlanner(..., reverse=False)"
        )
    if path.poses:
        x0 = path.poses[0].as_vector()
    else:
        d = pts[1] - pts[0]
        x0 = np.array([pts[0, 0], pts[0, 1], math.atan2(d[1], d[0])])
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    T = 3.0 * length / v + 10.0 if duration is None else as_scalar(duration, "duration")
    controller = PurePursuit(pts, lookahead=Ld, v=v, tolerance=0.5 * grid.cell_size)
    run = simulate(vehicle, controller, x0, T, dt)
    hits, when = _entered(grid, run.x[:, :2], run.t)
    return Drive(run, run.arrived, hits, when, _deviation(run.x[:, :2], pts), grid, path)


def _entered(grid: OccupancyGrid, xy: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, float | None]:
    """The occupied cells along the polyline ``xy`` (sampled every 0.1 cell) and the first time."""
    P = (xy - grid.origin) / grid.cell_size
    h, w = grid.shape
    hits: list[tuple[int, int]] = []
    first: float | None = None
    for k in range(len(P) - 1):
        n = max(1, math.ceil(np.linalg.norm(P[k + 1] - P[k]) / 0.1))
        for s in np.linspace(0.0, 1.0, n + 1):
            x, y = (int(v) for v in np.floor(P[k] + s * (P[k + 1] - P[k]) + 0.5))
            if not (0 <= x < w and 0 <= y < h) or grid.occupied[y, x]:
                if not hits or hits[-1] != (x, y):
                    hits.append((x, y))
                if first is None:
                    first = float(t[k])
    return np.array(hits, dtype=int).reshape(-1, 2), first


def _reverses(path: NavPath) -> bool:
    """Some step of the path moves against its pose's heading."""
    d = np.diff(path.points, axis=0)
    th = np.array([p.theta for p in path.poses[:-1]])
    return bool(np.any(d[:, 0] * np.cos(th) + d[:, 1] * np.sin(th) < -1e-9))


def _deviation(xy: np.ndarray, pts: np.ndarray) -> float:
    """Largest distance of the points ``xy`` from the polyline ``pts``."""
    a, b = pts[:-1], pts[1:]
    d = b - a
    L2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    worst = 0.0
    for p in xy:
        t = np.clip(np.einsum("ij,ij->i", p - a, d) / L2, 0.0, 1.0)
        dist = np.linalg.norm(a + t[:, None] * d - p, axis=1).min()
        worst = max(worst, float(dist))
    return worst
