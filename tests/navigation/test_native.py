"""The C grid searches (native/gridsearch.cpp) against their Python reference loops.

Both implementations run the same algorithm with the same keys and tie-breaking, so they must
agree exactly: the same cells, the same cost and the same number of expanded cells, on first
plans, on replans after cells are blocked and opened, and along a sensor-driven follow.
"""

import numpy as np
import pytest

import armkit.navigation.astar as astar_module
import armkit.navigation.dstar_lite as dstar_module
from armkit._native import kernel
from armkit.navigation import AStarPlanner, DStarLitePlanner, OccupancyGrid

C = kernel("gridsearch")
needs_kernel = pytest.mark.skipif(
    C is None,
    reason="the compiled grid searches are not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


@pytest.fixture
def implementation(monkeypatch):
    """use("c") or use("python") switches both planners' inner loops."""

    def use(which):
        mod = C if which == "c" else None
        monkeypatch.setattr(astar_module, "_C", mod)
        monkeypatch.setattr(dstar_module, "_C", mod)

    return use


def random_free(grid, rng):
    free = np.argwhere(~grid.occupied)
    y, x = free[rng.integers(len(free))]
    return int(x), int(y)


def outcome(path):
    return path.success, path.cells.tolist(), path.cost, path.expanded


def astar_runs(seed):
    grid = OccupancyGrid.random((40 + seed, 60), ("clutter", "maze")[seed % 2], 0.25, rng=seed)
    rng = np.random.default_rng(seed)
    planner = AStarPlanner(grid)
    return [
        outcome(planner.query(random_free(grid, rng), random_free(grid, rng))) for _ in range(8)
    ]


def dstar_runs(seed):
    """A first plan, then five rounds of blocking cells on the path (or reopening them) and
    moving the start."""
    kind = ("clutter", "maze")[seed % 2]
    grid = OccupancyGrid.random((45, 70), kind, 0.2, rng=seed)
    half = 4 if kind == "clutter" else 1  # (a maze's corridors are one cell wide)
    rng = np.random.default_rng(seed)
    start, goal = random_free(grid, rng), random_free(grid, rng)
    planner = DStarLitePlanner(grid)
    path = planner.query(start, goal)
    out = [outcome(path)]
    blocked = []
    for step in range(5):
        if step == 3:
            planner.set_occupied(blocked, occupied=False)
        else:  # a block across the current path (or anywhere, when there is none)
            on = path.cells[rng.integers(1, len(path.cells))] if len(path.cells) > 1 else None
            x, y = random_free(grid, rng) if on is None else (int(on[0]), int(on[1]))
            blocked = [
                (i, j)
                for i in range(x - half, x + half + 1)
                for j in range(y - half, y + half + 1)
                if 0 <= i < grid.shape[1] and 0 <= j < grid.shape[0] and (i, j) not in (start, goal)
            ]
            planner.set_occupied(blocked)
        path = planner.query(start)
        out.append(outcome(path))
        if path.success and len(path.cells) > 3:
            start = tuple(int(v) for v in path.cells[2])  # the robot moved on (k_m grows)
        elif planner.occupied[start[1], start[0]]:
            break
    return out


@needs_kernel
@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("runs", [astar_runs, dstar_runs], ids=["astar", "dstar_lite"])
def test_c_and_python_grid_searches_agree_exactly(runs, seed, implementation):
    implementation("c")
    fast = runs(seed)
    implementation("python")
    assert fast == runs(seed)
    if runs is astar_runs:
        assert sum(ok for ok, *_ in fast) >= 4  # most queries found a path
    else:
        assert sum(expanded for *_, expanded in fast[1:]) > 100  # the replans repaired things


@needs_kernel
def test_c_and_python_dstar_lite_follow_the_same_way(implementation):
    true = OccupancyGrid.random((30, 40), "clutter", 0.25, rng=5)
    rng = np.random.default_rng(5)
    start, goal = random_free(true, rng), random_free(true, rng)
    near = np.argwhere(true.occupied)[:, ::-1]

    def sense(cell):
        return [tuple(c) for c in near if max(abs(c[0] - cell[0]), abs(c[1] - cell[1])) <= 3]

    def drive():
        planner = DStarLitePlanner(OccupancyGrid(np.zeros(true.shape, dtype=bool)))
        planner.plan(goal)
        return outcome(planner.follow(start, sense))

    implementation("c")
    fast = drive()
    implementation("python")
    assert fast == drive()


@needs_kernel
def test_the_kernel_refuses_cells_outside_the_grid():
    W, free = 5, bytes([0] * 5 + [0, 1, 1, 1, 0] * 3 + [0] * 5)
    assert C.astar(free, W, 6, 18) == ([6, 12, 18], 2)
    with pytest.raises(ValueError, match="not an inner cell"):
        C.astar(free, W, 0, 18)
    with pytest.raises(ValueError, match="rows"):
        C.astar(free, 7, 6, 18)
    with pytest.raises(ValueError, match="float64"):
        C.DStarLite(bytearray(free), W, np.zeros(3), 18)


def test_a_planned_dstar_lite_planner_pickles_and_plans_on():
    import pickle

    grid = OccupancyGrid.random((30, 40), "clutter", 0.2, rng=8)
    rng = np.random.default_rng(8)
    start, goal = random_free(grid, rng), random_free(grid, rng)
    planner = DStarLitePlanner(grid)
    first = planner.query(start, goal)
    planner.set_occupied([tuple(int(v) for v in first.cells[len(first.cells) // 2])])
    copy = pickle.loads(pickle.dumps(planner))
    again, copied = planner.query(start), copy.query(start)
    assert copied.success == again.success
    assert copied.cost == pytest.approx(again.cost, abs=1e-9)  # a fresh plan, the same optimum
    np.testing.assert_array_equal(copy.occupied, planner.occupied)


def test_an_unplanned_dstar_lite_planner_pickles_too():
    import pickle

    planner = DStarLitePlanner(OccupancyGrid(np.zeros((10, 10), dtype=bool)))
    copy = pickle.loads(pickle.dumps(planner))  # raised KeyError('_core') before
    assert copy.query((0, 0), (5, 5)).success
