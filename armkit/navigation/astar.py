r"""A* on an occupancy grid: the exact shortest 8-connected path (Hart, Nilsson and Raphael 1968).

Moves and costs are those of :func:`armkit.navigation.grid.moves` (no corner cutting). The
heuristic is the octile distance :math:`h = \max(|dx|, |dy|) + (\sqrt2 - 1)\min(|dx|, |dy|)`,
the exact cost on an empty grid: admissible and consistent, so the first time the goal is
taken from the queue its cost is the optimum. The search runs on flat cell indices of a grid
padded with an occupied border (no bounds tests in the inner loop), with a binary heap. The
loop also exists compiled (``native/gridsearch.cpp``, used when built; this is its reference).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

from numpy.typing import ArrayLike

from .._native import kernel
from .._threads import serialized
from .grid import MOVES, STEP, OccupancyGrid, as_grid, padded_cells, padded_free, padded_index
from .path import NavPath, failure, from_cells

_C = kernel("gridsearch")  # the same search, compiled when built


class AStarPlanner:
    """A* between two cells of a grid (see the module docstring).

    Args:
        grid: The :class:`OccupancyGrid`.
    """

    def __init__(self, grid: OccupancyGrid):
        self.grid = as_grid(grid)
        self._w, free = padded_free(grid.occupied)
        self._free = free.tobytes() if _C is not None else free.tolist()

    @serialized
    def plan(self) -> None:
        """Nothing to prepare: A* searches per query (kept for the common planner interface)."""

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike) -> NavPath:
        """The shortest path from ``start`` to ``goal`` (x-y cells).

        Raises:
            InvalidInput: A start or goal outside the grid or occupied.
        """
        sx, sy = self.grid.check_cell(start, "start")
        gx, gy = self.grid.check_cell(goal, "goal")
        W = self._w
        s, g = padded_index(sx, sy, W), padded_index(gx, gy, W)
        search = _search if _C is None else _C.astar
        found, expanded = search(self._free, W, s, g)
        if found is None:
            return failure(
                f"no path from {(sx, sy)} to {(gx, gy)}: the goal is not reachable", expanded
            )
        return from_cells(self.grid, padded_cells(found, W), expanded)


def _search(free: Sequence[int], W: int, s: int, g: int) -> tuple[list[int] | None, int]:
    """(flat cells from s to g, or None; cells expanded): the loop the compiled kernel runs too."""
    steps = [(dy * W + dx, dx, dy, c) for (dx, dy), c in zip(MOVES, STEP, strict=True)]
    r2m1 = math.sqrt(2.0) - 1.0
    cost = [math.inf] * len(free)
    cost[s] = 0.0
    parent = {s: -1}
    closed = bytearray(len(free))
    heap = [(0.0, 0.0, s)]
    expanded = 0
    pop, push = heapq.heappop, heapq.heappush
    gx1, gy1 = g % W, g // W
    while heap:
        _, gc, u = pop(heap)
        if closed[u]:
            continue
        if u == g:
            return _chain(parent, g), expanded
        closed[u] = 1
        expanded += 1
        for off, dx, dy, c in steps:
            v = u + off
            if not free[v] or closed[v]:
                continue
            if dx and dy and not (free[u + dx] and free[u + dy * W]):
                continue  # would cut an occupied corner
            nc = gc + c
            if nc < cost[v]:
                cost[v] = nc
                parent[v] = u
                ex, ey = abs(v % W - gx1), abs(v // W - gy1)
                push(heap, (nc + (ex + r2m1 * ey if ex > ey else ey + r2m1 * ex), nc, v))
    return None, expanded


def _chain(parent: dict[int, int], g: int) -> list[int]:
    out = []
    u = g
    while u != -1:
        out.append(u)
        u = parent[u]
    return out[::-1]
