"""Grid navigation benchmark (issue 14).

Run: python benchmarks/navigation.py [SEEDS]     (default: 3 maps, seeds 0 .. SEEDS-1)

Protocol (fixed; printed with the results):
  * Maps: OccupancyGrid.random((400, 600), "clutter", 0.2, rng=seed): 400 x 600 cells, about
    20 % occupied by random rectangles; start = the first free cell in row-major order, goal =
    the last.
  * Baseline, in the same run: Dijkstra in plain Python (heapq, dict of costs, the same moves:
    8-connected, sqrt 2 diagonals, no corner cutting) from the goal over the whole map -- what
    a first D* plan does in the best-known pure-Python peer.
  * A*: AStarPlanner(grid).query(start, goal).
  * Distance transform: DistanceTransformPlanner(grid).plan(goal) (the wavefront; the move
    graph built once per planner is timed separately), then query(start).
  * D* Lite: the first query(start, goal) on a new planner, then set_occupied of the 20 x 20
    block of cells centred on the middle of the path, then query(start) (the replan).
  * Costs: every planner's path cost against the baseline's distance at the start (and, after
    the block, against A* on the changed map), to 1e-9.
  * Times: wall time of one call each (time.perf_counter), median over the maps.
  * The RVC house (rvc_house(): the real 397 x 596 floor plan of RVC chapter 5, read from its
    PNG; the book's example query, bedroom 3 to the kitchen): the same baseline, D* Lite's
    first plan, and the replan after a 20 x 20 block appears on the path, 60 % of the way
    (in the middle it would cut the house in two).
  * A* and the D* Lite replan run on the compiled kernel (armkit.navigation._gridsearch)
    when it is built, and again on their Python loops (the kernel's reference) in the same
    run; the costs, cells and expansions of both must be identical.
Targets (issue 14): D* Lite first plan <= 0.2 s, replan <= 20 ms, A* <= 0.1 s, distance
transform <= 50 ms; costs equal A*'s optimum to 1e-9.
"""

from __future__ import annotations

import heapq
import math
import statistics
import sys
import time

import numpy as np

import armkit.navigation.astar as astar_module
import armkit.navigation.dstar_lite as dstar_module
from armkit._native import compiled
from armkit.navigation import (
    AStarPlanner,
    DistanceTransformPlanner,
    DStarLitePlanner,
    OccupancyGrid,
    rvc_house,
)


def dijkstra(occupied: np.ndarray, goal: tuple[int, int]) -> dict:
    h, w = occupied.shape
    moves = [(dx, dy, math.hypot(dx, dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]
    dist = {goal: 0.0}
    heap = [(0.0, goal)]
    while heap:
        d, (x, y) = heapq.heappop(heap)
        if d > dist[(x, y)]:
            continue
        for dx, dy, c in moves:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h) or occupied[ny, nx]:
                continue
            if dx and dy and (occupied[y, nx] or occupied[ny, x]):
                continue
            nd = d + c
            if nd < dist.get((nx, ny), math.inf):
                dist[(nx, ny)] = nd
                heapq.heappush(heap, (nd, (nx, ny)))
    return dist


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


KERNEL = astar_module._C


def use_loops(python: bool) -> None:
    """Run A* and D* Lite on their Python loops (True) or on the compiled kernel when built."""
    astar_module._C = dstar_module._C = None if python else KERNEL


def replan(grid, start, goal, where=0.5):
    """(first plan, replan after the block, the block, replan time) of a new D* Lite planner;
    the block is centred ``where`` of the way along the first plan."""
    ds = DStarLitePlanner(grid)
    first = ds.query(start, goal)
    cx, cy = (int(v) for v in first.cells[int(where * len(first.cells))])
    block = [(x, y) for x in range(cx - 10, cx + 10) for y in range(cy - 10, cy + 10)]
    block = [c for c in block if c not in (start, goal)]
    ds.set_occupied(block)
    again, t = timed(lambda: ds.query(start))
    return first, again, block, t


def same(p, q) -> bool:
    return p.cost == q.cost and p.expanded == q.expanded and np.array_equal(p.cells, q.cells)


def main(seeds: int) -> None:
    print(__doc__.split("Protocol", 1)[1].split("Targets")[0].rstrip())
    print(f"\ncompiled kernels: {compiled()}")
    DistanceTransformPlanner(OccupancyGrid(np.zeros((3, 3), bool))).plan((0, 0))  # imports
    keys = ("baseline", "astar", "astar_py", "graph", "dt", "dstar", "replan", "replan_py")
    rows = {k: [] for k in keys}
    for seed in range(seeds):
        grid = OccupancyGrid.random((400, 600), "clutter", 0.2, rng=seed)
        free = np.argwhere(~grid.occupied)
        start, goal = tuple(int(v) for v in free[0][::-1]), tuple(int(v) for v in free[-1][::-1])
        ref, t = timed(lambda: dijkstra(grid.occupied, goal))
        rows["baseline"].append(t)
        best = ref[start]
        a, t = timed(lambda: AStarPlanner(grid).query(start, goal))
        rows["astar"].append(t)
        dt = DistanceTransformPlanner(grid)
        _, t = timed(dt._move_graph)
        rows["graph"].append(t)
        _, t = timed(lambda: dt.plan(goal))
        rows["dt"].append(t)
        d_path = dt.query(start)
        _, t = timed(lambda: DStarLitePlanner(grid).query(start, goal))
        rows["dstar"].append(t)
        first, again, block, t = replan(grid, start, goal)
        rows["replan"].append(t)
        use_loops(python=True)
        a_py, t = timed(lambda: AStarPlanner(grid).query(start, goal))
        rows["astar_py"].append(t)
        _, again_py, _, t = replan(grid, start, goal)
        rows["replan_py"].append(t)
        use_loops(python=False)
        if not (same(a, a_py) and same(again, again_py)):
            raise SystemExit("the compiled kernel and the Python loops disagree")
        changed = grid.occupied.copy()
        for x, y in block:
            changed[y, x] = True
        a2 = AStarPlanner(OccupancyGrid(changed)).query(start, goal)
        errors = [abs(p.cost - best) for p in (a, d_path, first)] + [abs(again.cost - a2.cost)]
        print(
            f"map {seed}: optimum {best:.3f} m, A* expanded {a.expanded}, D* Lite replan "
            f"expanded {again.expanded}; largest cost error {max(errors):.1e}"
        )
    base = statistics.median(rows["baseline"])
    print(f"\n{'call':44s} {'median':>10s} {'vs baseline':>12s}")
    labels = {
        "baseline": "plain-Python Dijkstra (baseline)",
        "astar": "A* query",
        "astar_py": "A* query, Python loop",
        "graph": "distance transform: move graph (once)",
        "dt": "distance transform: plan (wavefront)",
        "dstar": "D* Lite: first plan",
        "replan": "D* Lite: replan after a 20 x 20 block",
        "replan_py": "D* Lite: the same replan, Python loop",
    }
    for key, label in labels.items():
        t = statistics.median(rows[key])
        print(f"{label:44s} {t * 1e3:8.1f} ms {base / t:11.1f}x")
    house_rows()


def house_rows() -> None:
    grid, places = rvc_house()
    start, goal = grid.world_to_cell(places["br3"]), grid.world_to_cell(places["kitchen"])
    ref, t_base = timed(lambda: dijkstra(grid.occupied, goal))
    first, t_first = timed(lambda: DStarLitePlanner(grid).query(start, goal))
    _, again, block, t_replan = replan(grid, start, goal, where=0.6)
    changed = grid.occupied.copy()
    for x, y in block:
        changed[y, x] = True
    best = AStarPlanner(OccupancyGrid(changed)).query(start, goal)
    err = max(abs(first.cost - ref[start]), abs(again.cost - best.cost))
    print(
        f"\nRVC house {grid.shape[0]} x {grid.shape[1]}, br3 -> kitchen: {first.cost:.3f} cells, "
        f"after the block {again.cost:.3f} ({again.expanded} expanded); cost error {err:.1e}"
    )
    print(f"{'plain-Python Dijkstra (baseline)':44s} {t_base * 1e3:8.1f} ms {1.0:11.1f}x")
    print(f"{'D* Lite: first plan':44s} {t_first * 1e3:8.1f} ms {t_base / t_first:11.1f}x")
    print(
        f"{'D* Lite: replan after a 20 x 20 block':44s} {t_replan * 1e3:8.1f} ms "
        f"{t_base / t_replan:11.1f}x"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
