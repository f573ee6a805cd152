r"""Distance-transform navigation: a wavefront from the goal, then steepest descent (*RVC* 5.2.1).

``plan(goal)`` gives every free cell its path distance to the goal: with ``metric="euclidean"``
over the eight moves of :func:`armkit.navigation.grid.moves` (1 and :math:`\sqrt2` cells, no
corner cutting), with ``"manhattan"`` over the four straight moves (1 cell each). The
wavefront is Dijkstra's algorithm from the goal (``scipy.sparse.csgraph.dijkstra``, compiled)
on the grid's move graph, so the distances are exact path lengths, not the chamfer
approximation of a two-pass transform. ``query(start)`` then descends: from each cell to the
neighbour minimising step + distance, which by Bellman's equation follows a shortest path, so
the path's cost equals the start's distance.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._threads import serialized
from ..errors import InvalidInput
from .grid import OccupancyGrid, as_grid, moves
from .path import NavPath, failure, from_cells

METRICS = ("euclidean", "manhattan")


class DistanceTransformPlanner:
    """The wavefront planner (see the module docstring).

    Args:
        grid: The :class:`OccupancyGrid`.
        metric: ``"euclidean"`` (8 moves) or ``"manhattan"`` (4 moves).

    Raises:
        InvalidInput: Not a grid, or an unknown metric.
    """

    def __init__(self, grid: OccupancyGrid, metric: str = "euclidean"):
        as_grid(grid)
        if not isinstance(metric, str) or metric not in METRICS:
            raise InvalidInput(f"metric must be one of {METRICS}, got {metric!r}")
        self.grid, self.metric = grid, metric
        self.goal: tuple[int, int] | None = None
        self.distance: np.ndarray | None = None  # (H, W) in cells, inf where unreachable
        self._moves = moves(~grid.occupied)[: 8 if metric == "euclidean" else 4]
        self._graph = None

    @serialized
    def plan(self, goal: ArrayLike) -> np.ndarray:
        """The (H, W) distances [cells] of every cell to ``goal`` (inf: unreachable, occupied).

        Raises:
            InvalidInput: A goal outside the grid or occupied.
        """
        from scipy.sparse.csgraph import dijkstra

        gx, gy = self.grid.check_cell(goal, "goal")
        h, w = self.grid.shape
        d = dijkstra(self._move_graph(), directed=True, indices=gy * w + gx)
        self.goal, self.distance = (gx, gy), d.reshape(h, w)
        return self.distance

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike | None = None) -> NavPath:
        """The path from ``start`` to ``goal`` (default: the planned goal), by steepest descent.

        Raises:
            InvalidInput: A start or goal outside the grid or occupied, or no goal planned.
        """
        if goal is not None:
            g = self.grid.check_cell(goal, "goal")
            if g != self.goal:
                self.plan(g)
        elif self.goal is None:
            raise InvalidInput("no goal: call plan(goal) first or pass goal=")
        x, y = self.grid.check_cell(start, "start")
        D = self.distance
        if D is None:  # pragma: no cover - plan() sets it with the goal
            raise InvalidInput("no goal: call plan(goal) first or pass goal=")
        reached = int(np.isfinite(D).sum())
        if not np.isfinite(D[y, x]):
            return failure(f"no path from {(x, y)} to {self.goal}: not reachable", reached)
        cells = [(x, y)]
        for _ in range(D.size):
            if (x, y) == self.goal:
                return from_cells(self.grid, cells, reached)
            best, nxt = np.inf, (x, y)
            for dx, dy, step, ok in self._moves:
                if ok[y, x] and step + D[y + dy, x + dx] < best:
                    best, nxt = step + D[y + dy, x + dx], (x + dx, y + dy)
            x, y = nxt  # a finite distance has a neighbour one step closer
            cells.append((x, y))
        raise AssertionError("steepest descent did not reach the goal")  # pragma: no cover

    def _move_graph(self):
        """The move graph in CSR form, built without sorting.

        A row of one slot per move for every cell; a disallowed move is stored as a self-loop
        (harmless to Dijkstra).
        """
        if self._graph is None:
            from scipy.sparse import csr_matrix

            h, w = self.grid.shape
            n, k = h * w, len(self._moves)
            index = np.arange(n).reshape(h, w)
            cols = np.empty((h, w, k), dtype=np.int32)
            weights = np.empty((h, w, k))
            for m, (dx, dy, step, ok) in enumerate(self._moves):
                cols[..., m] = np.where(ok, index + dy * w + dx, index)
                weights[..., m] = np.where(ok, step, 1.0)
            indptr = np.arange(0, n * k + 1, k, dtype=np.int32)
            self._graph = csr_matrix((weights.ravel(), cols.ravel(), indptr), shape=(n, n))
        return self._graph
