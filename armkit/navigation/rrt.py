r"""RRT for car-like robots: paths a bicycle can drive (LaValle 1998; *RVC* 5.2.5).

The state is an SE2 pose. Between poses the robot drives the shortest path a car with
turning radius :math:`R` can take: Dubins curves (forward only) or Reeds-Shepp curves
(forward and reverse), from OMPL's ``DubinsStateSpace`` / ``ReedsSheppStateSpace``. The
bicycle's radius is :math:`R = L / \tan\gamma_{max}` (:meth:`armkit.mobile.Bicycle.turning_radius`
at ``steer_max``). OMPL's RRT grows the tree; a pose is valid when its cell is free, a motion
when every pose along its curve, at most ``step`` cells apart, is. The path's vertices are
reduced with OMPL's simplifier (the curves stay drivable) and the path is returned densely
sampled, so that the turning radius and the free cells can be checked on the poses
themselves.

OMPL's objects live only inside :meth:`RRTPlanner.query`; the seed goes to OMPL's generator
before any of them exist, so equal seeds give equal paths (RRT stops at its first solution).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._ompl import box_bounds, simple_setup
from .._ompl import session as ompl_session
from .._threads import serialized
from .._typing import RNGLike
from .._validation import as_rng, as_scalar, as_vector
from ..errors import InvalidInput
from ..spatial import SE2
from .grid import OccupancyGrid, as_grid
from .path import NavPath, failure


class RRTPlanner:
    """A car-like RRT on an occupancy grid (see the module docstring).

    Args:
        grid: The :class:`OccupancyGrid` (inflate it for the robot's size).
        vehicle: A :class:`~armkit.mobile.Bicycle`; its turning radius at ``steer_max``.
        turning_radius: Instead of ``vehicle``: the minimum turning radius [m].
        reverse: Reeds-Shepp curves (the car may reverse) instead of Dubins curves.
        rng: Seed (int) or Generator.
        timeout: Planning time budget [s].
        step: Largest spacing of the checked and returned poses along a curve [cells].

    Raises:
        InvalidInput: Not a grid, neither (or both of) a vehicle and a turning radius, or bad
            numbers.
    """

    def __init__(
        self,
        grid: OccupancyGrid,
        vehicle: Any = None,
        *,
        turning_radius: float | None = None,
        reverse: bool = False,
        rng: RNGLike = None,
        timeout: float = 2.0,
        step: float = 0.1,
    ):
        as_grid(grid)
        if (vehicle is None) == (turning_radius is None):
            raise InvalidInput("give either vehicle= (a Bicycle) or turning_radius= [m]")
        if vehicle is not None:
            if not hasattr(vehicle, "turning_radius") or not hasattr(vehicle, "steer_max"):
                raise InvalidInput(
                    f"vehicle must be a Bicycle (with steer_max), got {type(vehicle).__name__}"
                )
            turning_radius = vehicle.turning_radius(vehicle.steer_max)
        self.turning_radius = as_scalar(turning_radius, "turning_radius")
        if not 0.0 < self.turning_radius <= 1e6:
            raise InvalidInput(f"turning_radius must be in (0, 1e6] m, got {self.turning_radius}")
        self.timeout = as_scalar(timeout, "timeout")
        if not 0.0 < self.timeout <= 3600.0:
            raise InvalidInput(f"timeout must be in (0, 3600] s, got {self.timeout}")
        self.step = as_scalar(step, "step")
        if not 0.0 < self.step <= 1.0:
            raise InvalidInput(f"step must be in (0, 1] cells, got {self.step}")
        self.grid, self.reverse = grid, bool(reverse)
        self._rng = as_rng(rng)

    @serialized
    def plan(self) -> None:
        """Nothing to prepare: each query grows its own tree (the common planner interface)."""

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike) -> NavPath:
        """A drivable path between two poses (SE2, or (x, y, theta) in metres).

        Returns ``success=False`` with the reason when no path is found within the timeout.

        Raises:
            InvalidInput: A pose outside the grid or on an occupied cell.
        """
        a, b = self._pose(start, "start"), self._pose(goal, "goal")
        seed = int(self._rng.integers(1, 2**31 - 1))
        poses, checks, length = _solve(self, a, b, seed)
        if poses is None:
            return failure(f"no path found in {self.timeout:g} s", checks)
        xy = np.array([[p[0], p[1]] for p in poses])
        cells = np.floor((xy - self.grid.origin) / self.grid.cell_size + 0.5).astype(int)
        se2 = tuple(SE2(*p) for p in poses)
        return NavPath(True, "planned", cells, xy, length, checks, se2)

    def _pose(self, pose: object, name: str) -> tuple[float, float, float]:
        v = pose.as_vector() if isinstance(pose, SE2) else as_vector(pose, 3, name)
        self.grid.check_cell(self.grid.world_to_cell(v[:2]), name)  # inside and free
        return float(v[0]), float(v[1]), float(v[2])

    def _free_xy(self, x: float, y: float) -> bool:
        g = self.grid
        cx = math.floor((x - g.origin[0]) / g.cell_size + 0.5)
        cy = math.floor((y - g.origin[1]) / g.cell_size + 0.5)
        h, w = g.shape
        return 0 <= cx < w and 0 <= cy < h and not g.occupied[cy, cx]


def _solve(planner: RRTPlanner, a, b, seed: int):
    """OMPL's RRT, all of it in this scope: (poses, checks, length [m]) or (None, checks, 0)."""
    from ompl import base as ob
    from ompl import geometric as og

    with ompl_session(seed):
        R, grid = planner.turning_radius, planner.grid
        space = ob.ReedsSheppStateSpace(R) if planner.reverse else ob.DubinsStateSpace(R)
        h, w = grid.shape
        lo = grid.origin - 0.5 * grid.cell_size
        space.setBounds(box_bounds(lo, lo + np.array([w, h]) * grid.cell_size))
        count = [0]
        step = planner.step * grid.cell_size  # [m]

        def valid(s: Any) -> bool:
            count[0] += 1
            return planner._free_xy(s.getX(), s.getY())

        tmp = space.allocState()

        def motion(s1: Any, s2: Any) -> bool:
            n = max(1, math.ceil(space.distance(s1, s2) / step))
            for k in range(1, n + 1):
                space.interpolate(s1, s2, k / n, tmp)
                count[0] += 1
                if not planner._free_xy(tmp.getX(), tmp.getY()):
                    return False
            return True

        ss, validator = simple_setup(space, valid, motion)
        si = ss.getSpaceInformation()
        start, goal = space.allocState(), space.allocState()
        for st, (x, y, th) in ((start, a), (goal, b)):
            st.setX(x)
            st.setY(y)
            st.setYaw(th)
        ss.setStartAndGoalStates(start, goal, 1e-6)
        ss.setPlanner(og.RRT(si))
        ss.solve(planner.timeout)
        if not ss.haveExactSolutionPath():
            ss.clear()
            del validator
            return None, count[0], 0.0
        path = ss.getSolutionPath()
        og.PathSimplifier(si).reduceVertices(path)
        states = [path.getState(i) for i in range(path.getStateCount())]
        length = sum(space.distance(p, q) for p, q in itertools.pairwise(states))
        poses = [(states[0].getX(), states[0].getY(), states[0].getYaw())]
        for p, q in itertools.pairwise(states):
            n = max(1, math.ceil(space.distance(p, q) / step))
            for k in range(1, n + 1):
                space.interpolate(p, q, k / n, tmp)
                poses.append((tmp.getX(), tmp.getY(), tmp.getYaw()))
        ss.clear()
        del validator
        return poses, count[0], float(length)
