r"""D* Lite: shortest paths that are repaired, not recomputed, when the map changes.

Koenig and Likhachev, "D* Lite", AAAI 2002 (the basic version of their Figure 3). The search
runs backwards, from the goal: every cell keeps ``g`` (its cost to the goal so far) and
``rhs`` (the one-step look-ahead :math:`\min_{s'} c(s, s') + g(s')`); a cell is consistent when
the two agree, and a priority queue holds exactly the inconsistent ones, keyed
:math:`[\min(g, rhs) + h(s_{start}, s) + k_m;\ \min(g, rhs)]` with the octile heuristic
:math:`h` and :math:`k_m` summing the heuristic distance the robot has moved. When cells change
(:meth:`DStarLitePlanner.set_occupied`, or a sensor callback while following the path), only
the cells around them are updated, and the queue is processed until the start is consistent:
the work is proportional to the part of the map whose distances changed and that matters for
the start, not to the map.

Moves and costs are those of :func:`armkit.navigation.grid.moves` (no corner cutting), so
D* Lite's paths cost what A*'s do. The first plan computes every cell's distance to the goal
with a compiled Dijkstra (:class:`~armkit.navigation.DistanceTransformPlanner`'s), which
leaves every cell consistent and the queue empty -- a valid D* Lite state, from which each
replanning is the incremental repair above.

The repair loop (:class:`_Core`) also exists in compiled code (``native/gridsearch.cpp``, used
when built); this Python one is its reference, with the same keys and tie-breaking.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._native import kernel
from .._threads import serialized
from ..errors import InvalidInput
from .distance_transform import DistanceTransformPlanner
from .grid import MOVES, STEP, OccupancyGrid, as_grid, padded_cells, padded_free, padded_index
from .path import NavPath, failure, from_cells

_C = kernel("gridsearch")  # _Core, compiled when built
INF = math.inf
_R2M1 = math.sqrt(2.0) - 1.0
#: Decimals a key's first component is rounded to. The same sum of steps added in another order
#: differs in the last bits; D* Lite's ties on the first component must then be broken by the
#: second (a vertex's g), or the queue takes a vertex before the ones it depends on -- which
#: stopped searches one cell early and, on a map cut in two, raised distances step by step
#: (hundreds of expansions per cell) instead of once.
KEY_DECIMALS = 8


def _octile(a: int, b: int, W: int) -> float:
    """The octile distance between flat cells a and b of rows W wide (the heuristic h)."""
    dx, dy = abs(a % W - b % W), abs(a // W - b // W)
    return dx + _R2M1 * dy if dx > dy else dy + _R2M1 * dx


def _key(m: float, h: float, km: float) -> tuple[float, float]:
    """D* Lite's key [min(g, rhs) + h + km; min(g, rhs)], its first part rounded."""
    return (round(m + h + km, KEY_DECIMALS), m)


class DStarLitePlanner:
    """D* Lite on an occupancy grid (see the module docstring).

    Args:
        grid: The :class:`OccupancyGrid` (not modified: the planner keeps its own copy of
            the occupancy, changed by :meth:`set_occupied`).
    """

    def __init__(self, grid: OccupancyGrid):
        self.grid = as_grid(grid)
        self._w, free = padded_free(grid.occupied)
        self._free = bytearray(free.tobytes())  # shared with the core, which reads the changes
        self.goal: tuple[int, int] | None = None
        self._changed: set[int] = set()

    # ----------------------------------------------------------------- the map
    @property
    def occupied(self) -> np.ndarray:
        """(H, W) the planner's current occupancy (the grid's, changed by set_occupied)."""
        h, w = self.grid.shape
        a = np.frombuffer(bytes(self._free), dtype=bool).reshape(h + 2, w + 2)
        return ~a[1:-1, 1:-1]

    @serialized
    def set_occupied(self, cells: Iterable[object], occupied: bool = True) -> None:
        """Mark (x, y) cells occupied (or free); the next :meth:`query` replans around them.

        Raises:
            InvalidInput: A cell outside the grid.
        """
        W, value = self._w, 0 if occupied else 1
        try:
            cells = list(cells)
        except TypeError:
            raise InvalidInput(
                f"cells must be an iterable of (x, y) cells, got {cells!r:.80}"
            ) from None
        for cell in cells:
            x, y = self.grid.check_cell(cell, "cell", occupied_ok=True)
            u = padded_index(x, y, W)
            if self._free[u] != value:
                self._free[u] = value
                self._changed.add(u)

    # ----------------------------------------------------------------- planning
    @serialized
    def plan(self, goal: ArrayLike) -> None:
        """Distances of every cell to ``goal`` on the current map (all cells consistent).

        Raises:
            InvalidInput: A goal outside the grid or occupied.
        """
        gx, gy = self._cell(goal, "goal")
        h, w = self.grid.shape
        dt = DistanceTransformPlanner(OccupancyGrid(self.occupied), "euclidean")
        dist = dt.plan((gx, gy))
        padded = np.full((h + 2, w + 2), INF)
        padded[1:-1, 1:-1] = dist
        self._goal = padded_index(gx, gy, self._w)
        core = _Core if _C is None else _C.DStarLite
        self._core = core(self._free, self._w, padded.ravel(), self._goal)
        self._km = 0.0
        self._last: int | None = None
        self._changed.clear()
        self.goal = (gx, gy)
        self._initial = int(np.isfinite(dist).sum())

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike | None = None) -> NavPath:
        """The shortest path from ``start`` to ``goal`` on the current map.

        With the goal of the last plan (or none given) this repairs that plan for the cells
        changed since and the robot's new start; a new goal plans from scratch. ``expanded``
        counts the cells taken from the queue (the first plan: the cells Dijkstra reached).

        Raises:
            InvalidInput: A start or goal outside the grid or occupied, or no goal at all.
        """
        expanded = 0
        if (goal is not None and self._cell(goal, "goal") != self.goal) or self.goal is None:
            if goal is None:
                raise InvalidInput("no goal: call plan(goal) first or pass goal=")
            self.plan(goal)
            expanded = self._initial
        elif "_core" not in self.__dict__:  # unpickled without its C core: plan again
            self.plan(self.goal)
            expanded = self._initial
        sx, sy = self._cell(start, "start")
        s = padded_index(sx, sy, self._w)
        if not self._free[self._goal]:
            return failure(f"the goal {self.goal} has become occupied", expanded)
        if self._last is not None and s != self._last:
            self._km += _octile(self._last, s, self._w)
        self._last = s
        core = self._core
        core.update_around(self._changed, s, self._km)
        self._changed.clear()
        expanded += core.compute(s, self._km)
        if core.cost(s) == INF:
            return failure(f"no path from {(sx, sy)} to {self.goal}: not reachable", expanded)
        return from_cells(self.grid, padded_cells(core.descend(s), self._w), expanded)

    @serialized
    def follow(
        self,
        start: ArrayLike,
        sense: Callable[[tuple[int, int]], Iterable[Sequence[int]]],
        max_steps: int | None = None,
    ) -> NavPath:
        """Drive from ``start`` to the goal one cell at a time, replanning as the map is revealed.

        The RVC "sensor" pattern: before each step ``sense(cell)`` returns the cells it finds
        occupied from there (revealed obstacles); they are marked and the plan repaired.
        Returns the path actually driven, its cost, and all cells expanded on the way.

        Raises:
            InvalidInput: As :meth:`query`, or no goal planned.
        """
        if self.goal is None:
            raise InvalidInput("no goal: call plan(goal) first")
        cell = self._cell(start, "start")
        driven, expanded = [cell], 0
        for _ in range(max_steps or 4 * self.grid.occupied.size):
            self.set_occupied(c for c in sense(cell) if tuple(c) != cell)
            path = self.query(cell)
            expanded += path.expanded
            if not path.success:
                return failure(path.reason, expanded)
            if cell == self.goal:
                return from_cells(self.grid, driven, expanded)
            cell = (int(path.cells[1][0]), int(path.cells[1][1]))
            driven.append(cell)
        return failure("gave up: the step limit was reached", expanded)

    # ----------------------------------------------------------------- helpers
    def _cell(self, cell: object, name: str) -> tuple[int, int]:
        x, y = self.grid.check_cell(cell, name, occupied_ok=True)
        if not self._free[padded_index(x, y, self._w)]:
            raise InvalidInput(f"{name} {(x, y)} is an occupied cell; choose a free one")
        return x, y

    def __getstate__(self) -> dict:
        """Pickled without a C core (it does not pickle); the next query plans again."""
        state = self.__dict__.copy()
        if "_core" in state and not isinstance(state["_core"], _Core):
            del state["_core"]
        return state

    def __repr__(self) -> str:
        return f"DStarLitePlanner({self.grid!r}, goal={self.goal})"


class _Core:
    """D* Lite's state and ComputeShortestPath on a padded grid (the compiled kernel's reference).

    ``g`` and ``rhs`` per flat cell, the key of every queued cell, and the queue, which
    persists between replans. ``free`` is the planner's bytearray, shared: the cells its
    ``set_occupied`` changes are read by the next :meth:`update_around`.
    """

    def __init__(self, free: bytearray, W: int, g: Iterable[float], goal: int):
        self._free, self._w, self._goal = free, W, goal
        self._g = list(map(float, g))
        self._rhs = list(self._g)
        self._queue: list[tuple[float, float, int]] = []
        self._key: dict[int, tuple[float, float]] = {}
        self._km = 0.0
        self._steps = [(dy * W + dx, dx, dy, c) for (dx, dy), c in zip(MOVES, STEP, strict=True)]

    def update_around(self, cells: Iterable[int], s: int, km: float) -> None:
        """UpdateVertex of every changed cell and its eight neighbours (start s)."""
        self._km = km
        for u in cells:
            for v in self._around(u):
                self._update(v, s)

    def compute(self, s: int, km: float) -> int:
        """ComputeShortestPath until the start s is consistent; returns the cells expanded."""
        self._km = km
        return self._compute(s)

    def cost(self, u: int) -> float:
        """The g of cell u: its distance to the goal (inf when there is none)."""
        return self._g[u]

    def descend(self, s: int) -> list[int]:
        """The flat cells from s to the goal (see :meth:`_descend`)."""
        return self._descend(s)

    def _h(self, a: int, b: int) -> float:
        return _octile(a, b, self._w)

    def _around(self, u: int) -> list[int]:
        """``u`` and its eight neighbours: every cell whose moves a change of ``u`` affects.

        (The moves into and out of u, and the diagonals that pass beside it.)
        """
        return [u] + [u + off for off, _, _, _ in self._steps]

    def _rhs_of(self, u: int) -> float:
        free, g, W = self._free, self._g, self._w
        if not free[u]:
            return INF
        best = INF
        for off, dx, dy, c in self._steps:
            v = u + off
            if free[v] and (not (dx and dy) or (free[u + dx] and free[u + dy * W])):
                t = c + g[v]
                if t < best:
                    best = t
        return best

    def _update(self, u: int, s: int) -> None:
        if u != self._goal:
            self._rhs[u] = self._rhs_of(u)
        self._key.pop(u, None)
        g, rhs = self._g[u], self._rhs[u]
        if g != rhs:
            m = g if g < rhs else rhs
            key = _key(m, self._h(s, u), self._km)
            self._key[u] = key
            heapq.heappush(self._queue, (key[0], key[1], u))

    def _compute(self, s: int) -> int:
        """Process the queue until the start is consistent; returns the cells expanded.

        The paper's ComputeShortestPath with its optimised rhs updates (Figure 4): when a
        cell's g falls, each neighbour's rhs is lowered in O(1); when it rises, only the
        neighbours whose rhs it supported are recomputed. It stops, as the basic version
        (Figure 3) does, once the start is consistent and no key is below the start's.
        """
        queue, key_of, g, rhs, free = self._queue, self._key, self._g, self._rhs, self._free
        pop, push, requeue = heapq.heappop, heapq.heappush, self._requeue
        steps, W, goal, km, h = self._steps, self._w, self._goal, self._km, self._h
        expanded = 0
        while queue:
            k1, k2, u = queue[0]
            if key_of.get(u) != (k1, k2):
                pop(queue)  # stale: removed or re-keyed since
                continue
            ms = g[s] if g[s] < rhs[s] else rhs[s]
            if (k1, k2) >= _key(ms, 0.0, km) and rhs[s] == g[s]:  # h(s, s) = 0
                break
            pop(queue)
            del key_of[u]
            expanded += 1
            gu, ru = g[u], rhs[u]
            m = gu if gu < ru else ru
            new = _key(m, h(s, u), km)
            if (k1, k2) < new:
                key_of[u] = new
                push(queue, (new[0], new[1], u))
                continue
            if gu > ru:  # overconsistent: settle it, and offer it to its neighbours
                g[u] = ru
                for off, dx, dy, c in steps:
                    v = u + off
                    if v == goal or not free[v]:
                        continue
                    if dx and dy and not (free[u + dx] and free[u + dy * W]):
                        continue
                    if c + ru < rhs[v]:
                        rhs[v] = c + ru
                        requeue(v, s)
                continue
            g[u] = INF  # underconsistent: raise it; the cells it supported look again
            requeue(u, s)
            for off, _, _, c in steps:
                v = u + off
                if v != goal and free[v] and rhs[v] == c + gu:
                    rhs[v] = self._rhs_of(v)
                    requeue(v, s)
        return expanded

    def _requeue(self, u: int, s: int) -> None:
        """UpdateVertex after rhs is set: (re)key u if inconsistent, else drop it."""
        g, rhs = self._g[u], self._rhs[u]
        if g == rhs:
            self._key.pop(u, None)
            return
        m = g if g < rhs else rhs
        key = _key(m, self._h(s, u), self._km)
        if self._key.get(u) != key:
            self._key[u] = key
            heapq.heappush(self._queue, (key[0], key[1], u))

    def _descend(self, s: int) -> list[int]:
        """From the start, to the neighbour minimising step + g, to the goal."""
        free, g, W = self._free, self._g, self._w
        cells, u = [], s
        for _ in range(len(g)):
            cells.append(u)
            if u == self._goal:
                return cells
            best, nxt = INF, -1
            for off, dx, dy, c in self._steps:
                v = u + off
                if free[v] and (not (dx and dy) or (free[u + dx] and free[u + dy * W])):
                    t = c + g[v]
                    if t < best:
                        best, nxt = t, v
            u = nxt
        raise AssertionError("descent did not reach the goal")  # pragma: no cover
