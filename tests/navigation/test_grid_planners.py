"""Occupancy grids and the grid planners, against an independent Dijkstra written here."""

import heapq
import math

import numpy as np
import pytest

from armkit import InvalidInput
from armkit.navigation import (
    AStarPlanner,
    Bug2,
    DistanceTransformPlanner,
    DStarLitePlanner,
    OccupancyGrid,
)


def reference_costs(occupied, goal, diagonal=True):
    """Plain Dijkstra over (x, y) cells: straight steps 1, diagonal sqrt 2 only when both
    cells beside the diagonal are free. Returns {cell: cost to goal}."""
    h, w = occupied.shape

    def free(x, y):
        return 0 <= x < w and 0 <= y < h and not occupied[y, x]

    steps = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    if diagonal:
        steps += [(1, 1), (1, -1), (-1, 1), (-1, -1)]
    dist = {goal: 0.0}
    heap = [(0.0, goal)]
    while heap:
        d, (x, y) = heapq.heappop(heap)
        if d > dist[(x, y)]:
            continue
        for dx, dy in steps:
            nx, ny = x + dx, y + dy
            if not free(nx, ny):
                continue
            if dx and dy and not (free(x + dx, y) and free(x, y + dy)):
                continue
            nd = d + math.hypot(dx, dy)
            if nd < dist.get((nx, ny), math.inf):
                dist[(nx, ny)] = nd
                heapq.heappush(heap, (nd, (nx, ny)))
    return dist


def assert_valid_path(grid, path, start, goal, diagonal=True):
    """On free cells, from start to goal, 8- (or 4-) neighbour moves without cut corners."""
    cells = path.cells
    assert tuple(cells[0]) == tuple(start) and tuple(cells[-1]) == tuple(goal)
    occ = grid.occupied
    assert not occ[cells[:, 1], cells[:, 0]].any()
    cost = 0.0
    for (x0, y0), (x1, y1) in zip(cells[:-1], cells[1:], strict=True):
        dx, dy = x1 - x0, y1 - y0
        assert max(abs(dx), abs(dy)) == 1 and (diagonal or abs(dx) + abs(dy) == 1)
        if dx and dy:
            assert not occ[y0, x1] and not occ[y1, x0], "cut an occupied corner"
        cost += math.hypot(dx, dy)
    assert path.cost == pytest.approx(cost * grid.cell_size, abs=1e-9)
    np.testing.assert_allclose(path.points, grid.cell_to_world(cells))


def free_cells(grid, rng, n):
    free = np.argwhere(~grid.occupied)[:, ::-1]  # x, y
    return [tuple(int(v) for v in free[k]) for k in rng.integers(len(free), size=n)]


@pytest.mark.parametrize("kind, seed", [("clutter", 0), ("clutter", 1), ("maze", 2)])
def test_astar_and_the_distance_transform_find_the_optimum(kind, seed):
    grid = OccupancyGrid.random((31, 45), kind, 0.3, rng=seed, cell_size=0.5)
    rng = np.random.default_rng(seed)
    astar, dt = AStarPlanner(grid), DistanceTransformPlanner(grid)
    for start, goal in zip(free_cells(grid, rng, 8), free_cells(grid, rng, 8), strict=True):
        ref = reference_costs(grid.occupied, goal)
        a, d = astar.query(start, goal), dt.query(start, goal)
        if start not in ref:
            assert not a.success and not d.success
            assert a.cost == math.inf and len(a.cells) == 0
            continue
        for path in (a, d):
            assert path.success
            assert_valid_path(grid, path, start, goal)
            assert path.cost == pytest.approx(ref[start] * grid.cell_size, abs=1e-9)
        np.testing.assert_allclose(dt.distance[goal[1], goal[0]], 0.0)


def test_the_manhattan_distance_transform_moves_straight():
    grid = OccupancyGrid.random((25, 30), "clutter", 0.25, rng=5)
    rng = np.random.default_rng(5)
    dt = DistanceTransformPlanner(grid, metric="manhattan")
    for start, goal in zip(free_cells(grid, rng, 6), free_cells(grid, rng, 6), strict=True):
        ref = reference_costs(grid.occupied, goal, diagonal=False)
        path = dt.query(start, goal)
        assert path.success == (start in ref)
        if path.success:
            assert_valid_path(grid, path, start, goal, diagonal=False)
            assert path.cost == pytest.approx(ref[start], abs=1e-9)


def test_a_walled_off_goal_is_reported_not_searched_forever():
    occ = np.zeros((9, 9), dtype=bool)
    occ[3:6, 3] = occ[3:6, 5] = occ[3, 3:6] = occ[5, 3:6] = True  # a closed box round (4, 4)
    grid = OccupancyGrid(occ)
    for planner in (AStarPlanner(grid), DistanceTransformPlanner(grid)):
        path = planner.query((0, 0), (4, 4))
        assert not path.success and "no path" in path.reason
    # a diagonal gap between two blocks is a cut corner, not a way through
    occ = np.zeros((3, 3), dtype=bool)
    occ[0, 1] = occ[1, 0] = True
    assert not AStarPlanner(OccupancyGrid(occ)).query((0, 0), (1, 1)).success


def test_cells_and_world_coordinates():
    grid = OccupancyGrid(np.zeros((4, 6), dtype=bool), cell_size=0.25, origin=(1.0, -2.0))
    assert grid.shape == (4, 6) and grid.width == 6 and grid.height == 4
    np.testing.assert_allclose(grid.cell_to_world((2, 3)), [1.5, -1.25])
    assert grid.world_to_cell((1.5, -1.25)) == (2, 3)
    assert grid.world_to_cell((1.5 + 0.12, -1.25 - 0.12)) == (2, 3)  # inside its square
    with pytest.raises(InvalidInput, match="outside"):
        grid.world_to_cell((0.0, 0.0))


def test_inflation_is_a_euclidean_distance_not_a_square():
    occ = np.zeros((21, 21), dtype=bool)
    occ[10, 10] = True
    grid = OccupancyGrid(occ, cell_size=0.1).inflate(0.3)
    ys, xs = np.mgrid[0:21, 0:21]
    expected = np.hypot(xs - 10, ys - 10) * 0.1 <= 0.3 + 1e-12
    np.testing.assert_array_equal(grid.occupied, expected)
    assert not grid.occupied[13, 13]  # a square kernel would fill the corner


def test_maps_load_from_npy_mat_and_png(tmp_path):
    import matplotlib.image as mpimg
    from scipy.io import savemat

    occ = np.zeros((5, 7), dtype=bool)
    occ[1, 2] = occ[4, 6] = True
    np.save(tmp_path / "m.npy", occ)
    savemat(tmp_path / "m.mat", {"map": occ.astype(np.uint8)})
    img = np.where(np.flipud(occ), 0.0, 1.0)  # dark = occupied, the top row is the last y
    mpimg.imsave(tmp_path / "m.png", np.dstack([img] * 3))
    for name in ("m.npy", "m.mat", "m.png"):
        np.testing.assert_array_equal(OccupancyGrid.from_file(tmp_path / name).occupied, occ)


def test_bad_grids_and_cells_raise_and_say_which_cell():
    with pytest.raises(InvalidInput, match=r"\(2, 1\)"):
        OccupancyGrid(np.array([[0, 0, 0], [0, 0, 0.5]]))
    for bad in ([1, 0, 1], np.zeros((0, 3)), "map", np.zeros((2, 2, 2))):
        with pytest.raises(InvalidInput):
            OccupancyGrid(bad)
    with pytest.raises(InvalidInput):
        OccupancyGrid(np.zeros((3, 3)), cell_size=0.0)
    grid = OccupancyGrid(np.eye(4, dtype=bool))
    astar = AStarPlanner(grid)
    with pytest.raises(InvalidInput, match=r"\(1, 1\) is an occupied cell"):
        astar.query((1, 1), (0, 3))
    with pytest.raises(InvalidInput, match="outside"):
        astar.query((0, 3), (7, 0))
    with pytest.raises(InvalidInput):
        astar.query((0.5, 3), (1, 0))
    with pytest.raises(InvalidInput):
        DistanceTransformPlanner(grid, metric="chebyshev")
    with pytest.raises(InvalidInput, match="plan"):
        DistanceTransformPlanner(grid).query((0, 3))
    with pytest.raises(InvalidInput):
        OccupancyGrid.random((2, 9))
    with pytest.raises(InvalidInput):
        OccupancyGrid.random((9, 9), kind="cave")


def test_random_maps_are_seeded():
    a = OccupancyGrid.random((21, 31), "maze", rng=7).occupied
    b = OccupancyGrid.random((21, 31), "maze", rng=7).occupied
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, OccupancyGrid.random((21, 31), "maze", rng=8).occupied)


def block_on(path, grid, keep, half=2):
    """The free cells of a (2 half + 1)^2 square around the middle of a path, but keep."""
    cx, cy = (int(v) for v in path.cells[len(path.cells) // 2])
    h, w = grid.shape
    return [
        (x, y)
        for x in range(cx - half, cx + half + 1)
        for y in range(cy - half, cy + half + 1)
        if 0 <= x < w and 0 <= y < h and (x, y) not in keep and not grid.occupied[y, x]
    ]


@pytest.mark.parametrize("seed", range(6))
def test_dstar_lite_replanning_equals_planning_from_scratch(seed):
    grid = OccupancyGrid.random((30, 40), "clutter", 0.2, rng=seed, cell_size=0.5)
    rng = np.random.default_rng(100 + seed)
    (start,), (goal,) = free_cells(grid, rng, 1), free_cells(grid, rng, 1)
    planner = DStarLitePlanner(grid)
    original, occ = grid.occupied.copy(), grid.occupied.copy()
    path = planner.query(start, goal)
    cells = []
    for step in range(5):
        ref = reference_costs(occ, goal)
        assert path.success == (start in ref)
        if not path.success:
            break
        assert path.cost == pytest.approx(ref[start] * grid.cell_size, abs=1e-9)
        assert_valid_path(OccupancyGrid(occ, grid.cell_size), path, start, goal)
        if step == 3:  # open the last block again
            planner.set_occupied(cells, occupied=False)
            for x, y in cells:
                occ[y, x] = False
        else:
            cells = block_on(path, grid, {start, goal})
            planner.set_occupied(cells)
            for x, y in cells:
                occ[y, x] = True
        path = planner.query(start)
    np.testing.assert_array_equal(planner.occupied, occ)
    np.testing.assert_array_equal(grid.occupied, original)  # the grid itself is untouched


def test_dstar_lite_follows_a_path_through_obstacles_it_discovers():
    true = OccupancyGrid.random((25, 35), "clutter", 0.25, rng=11)
    rng = np.random.default_rng(11)
    known = OccupancyGrid(np.zeros(true.shape, dtype=bool))  # the robot starts with no map
    (start,), (goal,) = free_cells(true, rng, 1), free_cells(true, rng, 1)
    assert start in reference_costs(true.occupied, goal)

    def sense(cell, radius=3):  # the occupied cells within a few cells of the robot
        x, y = cell
        near = np.argwhere(true.occupied)[:, ::-1]
        return [tuple(c) for c in near if max(abs(c[0] - x), abs(c[1] - y)) <= radius]

    planner = DStarLitePlanner(known)
    planner.plan(goal)
    driven = planner.follow(start, sense)
    assert driven.success
    assert_valid_path(true, driven, start, goal)  # never entered an occupied cell
    assert driven.cost >= reference_costs(true.occupied, goal)[start] - 1e-9


def test_dstar_lite_reports_no_path_and_bad_cells():
    occ = np.zeros((7, 7), dtype=bool)
    grid = OccupancyGrid(occ)
    planner = DStarLitePlanner(grid)
    assert planner.query((0, 0), (6, 6)).success
    planner.set_occupied([(3, y) for y in range(7)])  # a wall across the map
    path = planner.query((0, 0))
    assert not path.success and "no path" in path.reason
    planner.set_occupied([(3, 3)], occupied=False)
    assert planner.query((0, 0)).success
    with pytest.raises(InvalidInput, match="occupied"):
        planner.query((3, 0))
    with pytest.raises(InvalidInput, match="outside"):
        planner.set_occupied([(9, 9)])
    with pytest.raises(InvalidInput, match="plan"):
        DStarLitePlanner(grid).query((0, 0))


@pytest.mark.parametrize("kind", ["maze", "clutter"])
def test_bug2_reaches_every_reachable_goal_and_reports_the_others(kind):
    reached = 0
    for seed in range(8):
        grid = OccupancyGrid.random((25, 35), kind, 0.3, rng=seed)
        rng = np.random.default_rng(seed)
        bug = Bug2(grid)
        for start, goal in zip(free_cells(grid, rng, 4), free_cells(grid, rng, 4), strict=True):
            reachable = start in reference_costs(grid.occupied, goal)
            path = bug.query(start, goal)
            assert path.success == reachable, path.reason
            if reachable:
                reached += 1
                assert_valid_path(grid, path, start, goal)
    assert reached >= 20


def test_bug2_fails_in_finite_time_when_the_goal_is_walled_off():
    occ = np.zeros((15, 15), dtype=bool)
    occ[5:10, 5] = occ[5:10, 9] = occ[5, 5:10] = occ[9, 5:10] = True  # a closed box
    grid = OccupancyGrid(occ)
    for start, goal in [((0, 0), (7, 7)), ((7, 7), (14, 14))]:
        path = Bug2(grid).query(start, goal)
        assert not path.success and "no path" in path.reason
    straight = Bug2(OccupancyGrid(np.zeros((5, 9), dtype=bool))).query((0, 0), (8, 4))
    assert straight.success and len(straight.cells) == 8 + 4 + 1  # the 4-connected m-line


def test_dstar_lite_expands_each_cell_at_most_twice_when_the_map_is_cut_in_two():
    """LPA*/D* Lite's bound (Koenig et al.): a replan expands a cell at most once as
    overconsistent and once as underconsistent. Rounding-broken key ties used to break it
    here, raising the cut-off distances step by step (253,092 expansions on 9,031 cells)."""
    from armkit.navigation import house

    grid, places = house()
    plan = grid.inflate(0.25)
    kitchen, office = plan.world_to_cell(places["kitchen"]), plan.world_to_cell(places["office"])
    walls = [plan.world_to_cell((x, y)) for x in np.arange(4.8, 10.3, 0.1) for y in (3.9, 4.0, 4.1)]
    walls += [plan.world_to_cell((x, y)) for x in (4.9, 5.0, 5.1) for y in np.arange(0, 4, 0.1)]
    planner = DStarLitePlanner(plan)
    assert planner.query(office, kitchen).success
    planner.set_occupied(walls)  # both kitchen doors shut
    cut = planner.query(office)
    assert not cut.success
    assert cut.expanded <= 2 * int((~planner.occupied).sum())


def test_the_house_places_are_free_and_reachable():
    from armkit.navigation import house

    grid, places = house()
    plan = grid.inflate(0.25)
    astar = AStarPlanner(plan)
    hall = plan.world_to_cell(places["hall"])
    for name, point in places.items():
        cell = plan.world_to_cell(point)
        assert not plan.occupied[cell[1], cell[0]], name
        assert astar.query(hall, cell).success, name


def test_transparent_and_grey_alpha_pngs_are_free_where_nothing_is_drawn(tmp_path):
    from PIL import Image

    occ = np.zeros((6, 8), dtype=bool)
    occ[2, 1:7] = True  # a wall
    drawn = np.flipud(occ)
    rgba = np.zeros((6, 8, 4), dtype=np.uint8)  # transparent black where nothing is drawn
    rgba[drawn] = (20, 20, 20, 255)
    Image.fromarray(rgba, "RGBA").save(tmp_path / "rgba.png")
    la = np.zeros((6, 8, 2), dtype=np.uint8)
    la[drawn] = (0, 255)
    Image.fromarray(la, "LA").save(tmp_path / "la.png")
    grey = np.where(drawn, 90, 230).astype(np.uint8)  # anti-aliased scans are not binary
    Image.fromarray(grey, "L").save(tmp_path / "grey.png")
    for name in ("rgba.png", "la.png", "grey.png"):
        np.testing.assert_array_equal(OccupancyGrid.from_file(tmp_path / name).occupied, occ)
    assert OccupancyGrid.from_file(tmp_path / "grey.png", threshold=0.3).occupied.sum() == 0
    for bad in (0.0, 1.5, float("nan"), "dark"):
        with pytest.raises(InvalidInput, match="threshold"):
            OccupancyGrid.from_file(tmp_path / "grey.png", threshold=bad)


def test_the_rvc_house_png_is_the_books_floor_plan_and_its_places_connect():
    """Corke's RVC house (397 x 596 cells, 20,825 of them walls in the book's house.mat),
    read from its PNG; every named place is free, and A*, D* Lite and the distance transform
    reach each from the kitchen at the cost of the independent Dijkstra above."""
    from armkit.navigation import rvc_house

    grid, places = rvc_house(cell_size=0.05)
    assert grid.shape == (397, 596) and int(grid.occupied.sum()) == 20825
    assert grid.world_to_cell(places["kitchen"]) == (320, 190)
    kitchen = grid.world_to_cell(places["kitchen"])
    ref = reference_costs(grid.occupied, kitchen)
    astar, dstar = AStarPlanner(grid), DStarLitePlanner(grid)
    dt = DistanceTransformPlanner(grid)
    dt.plan(kitchen)
    for name, point in places.items():
        cell = grid.world_to_cell(point)
        assert not grid.is_occupied(cell), name
        want = ref[cell] * grid.cell_size
        for path in (astar.query(cell, kitchen), dstar.query(cell, kitchen), dt.query(cell)):
            assert path.cost == pytest.approx(want, abs=1e-9), name
            assert_valid_path(grid, path, cell, kitchen)
