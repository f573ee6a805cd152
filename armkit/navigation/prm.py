r"""Probabilistic roadmaps on an occupancy grid (Kavraki et al. 1996; *RVC* 5.2.4).

``plan()`` samples ``n_samples`` free points uniformly over the map (continuous coordinates,
seeded), and joins each to its ``k`` nearest neighbours (a k-d tree) wherever the straight
segment between them is free; ``query(start, goal)`` joins the start and the goal to the
roadmap the same way and takes the shortest way through it (Dijkstra, compiled). The same
roadmap answers any number of queries.

A segment is free when every cell it passes through is free: the cells are enumerated
exactly by a grid traversal (Amanatides and Woo 1987), so a point robot on the path never
enters an occupied cell (inflate the grid for a robot with a radius).

The roadmap is written here rather than taken from OMPL's ``PRM``: OMPL grows its roadmap
until a wall-clock time runs out, so its roadmaps (and paths) differ from run to run; a fixed
number of seeded samples makes every plan reproducible.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .._threads import serialized
from .._typing import RNGLike
from .._validation import as_count, as_rng
from ..errors import InvalidInput
from .grid import OccupancyGrid, as_grid
from .path import NavPath, failure


def segment_cells(a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """Every cell the segment a-b (cell coordinates, cell (x, y) spanning x +- 0.5) crosses."""
    x, y = math.floor(a[0] + 0.5), math.floor(a[1] + 0.5)
    x1, y1 = math.floor(b[0] + 0.5), math.floor(b[1] + 0.5)
    d = b - a
    cells = [(x, y)]
    sx, sy = (1 if d[0] > 0 else -1), (1 if d[1] > 0 else -1)
    # parameter t at which the segment crosses the next vertical / horizontal cell border
    tx = ((x + 0.5 * sx) - a[0]) / d[0] if d[0] else math.inf
    ty = ((y + 0.5 * sy) - a[1]) / d[1] if d[1] else math.inf
    dtx = abs(1.0 / d[0]) if d[0] else math.inf
    dty = abs(1.0 / d[1]) if d[1] else math.inf
    while (x, y) != (x1, y1) and min(tx, ty) <= 1.0 + 1e-9:
        if abs(tx - ty) < 1e-12:  # through a cell corner: touch both neighbours too
            cells += [(x + sx, y), (x, y + sy)]
            x, y, tx, ty = x + sx, y + sy, tx + dtx, ty + dty
        elif tx < ty:
            x, tx = x + sx, tx + dtx
        else:
            y, ty = y + sy, ty + dty
        cells.append((x, y))
    if cells[-1] != (x1, y1):  # rounding at the very end
        cells.append((x1, y1))
    return cells


class PRMPlanner:
    """A probabilistic roadmap (see the module docstring).

    Args:
        grid: The :class:`OccupancyGrid`.
        n_samples: Roadmap nodes.
        k: Neighbours each node tries to join.
        rng: Seed (int) or Generator: equal seeds give equal roadmaps and paths.

    Raises:
        InvalidInput: Not a grid, or ``n_samples`` (at most 1e6) / ``k`` (at most 1000) not
            positive integers.
    """

    def __init__(self, grid: OccupancyGrid, n_samples: int = 500, k: int = 10, rng: RNGLike = None):
        as_grid(grid)
        self.grid = grid
        self.n_samples, self.k = as_count(n_samples, "n_samples", 10**6), as_count(k, "k", 1000)
        self._rng = as_rng(rng)
        self.nodes: np.ndarray | None = None  # (n, 2) in cell coordinates
        self.edges: list[tuple[int, int]] = []

    @serialized
    def plan(self) -> None:
        """Sample the roadmap and join its nodes."""
        from scipy.spatial import cKDTree

        h, w = self.grid.shape
        if self.grid.occupied.all():
            raise InvalidInput("the grid has no free cell to sample")
        pts: list[np.ndarray] = []
        while len(pts) < self.n_samples:
            P = self._rng.uniform([-0.5, -0.5], [w - 0.5, h - 0.5], size=(self.n_samples, 2))
            cells = np.clip(np.floor(P + 0.5).astype(int), 0, [w - 1, h - 1])
            pts.extend(P[~self.grid.occupied[cells[:, 1], cells[:, 0]]])
        self.nodes = np.array(pts[: self.n_samples])
        self._tree = cKDTree(self.nodes)
        kk = min(self.k + 1, len(self.nodes))
        _, nbrs = self._tree.query(self.nodes, k=kk)
        edges = set()
        for i, row in enumerate(np.atleast_2d(nbrs)):
            for j in row[1:]:
                a, b = (i, int(j)) if i < j else (int(j), i)
                if (a, b) not in edges and self._free(self.nodes[a], self.nodes[b]):
                    edges.add((a, b))
        self.edges = sorted(edges)

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike) -> NavPath:
        """The shortest way through the roadmap from ``start`` to ``goal`` (x-y cells).

        Raises:
            InvalidInput: A start or goal outside the grid or occupied.
        """
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        s = np.array(self.grid.check_cell(start, "start"), dtype=float)
        g = np.array(self.grid.check_cell(goal, "goal"), dtype=float)
        nodes = self.nodes
        if nodes is None:
            self.plan()
            nodes = self.nodes
        if nodes is None:  # pragma: no cover - plan() sets it
            raise InvalidInput("the roadmap could not be built")
        n = len(nodes)
        pts = np.vstack([nodes, s, g])
        edges = list(self.edges)
        if self._free(s, g):
            edges.append((n, n + 1))
        for end in (n, n + 1):
            _, idx = self._tree.query(pts[end], k=min(self.k, n))
            edges += [(end, int(j)) for j in np.atleast_1d(idx) if self._free(pts[end], pts[j])]
        a, b = np.array(edges, dtype=int).reshape(-1, 2).T
        wts = np.linalg.norm(pts[a] - pts[b], axis=1)
        graph = csr_matrix((wts, (a, b)), shape=(n + 2, n + 2))
        dist, pred = dijkstra(graph, directed=False, indices=n, return_predecessors=True)
        if not np.isfinite(dist[n + 1]):
            return failure(
                f"no path from {tuple(int(v) for v in s)} to {tuple(int(v) for v in g)} through "
                f"the roadmap of {n} nodes (a larger n_samples may find one)",
                n,
            )
        order, u = [], n + 1
        while u != -9999 and u >= 0:
            order.append(u)
            u = pred[u]
        P = pts[order[::-1]]
        cells = np.floor(P + 0.5).astype(int)
        cost = float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1))) * self.grid.cell_size
        world = self.grid.origin + P * self.grid.cell_size
        return NavPath(True, "planned", cells, world, cost, n)

    def _free(self, a: np.ndarray, b: np.ndarray) -> bool:
        occ = self.grid.occupied
        h, w = occ.shape
        for x, y in segment_cells(a, b):
            if not (0 <= x < w and 0 <= y < h) or occ[y, x]:
                return False
        return True
