"""PRM and the car-like RRT: reproducible, in free space (checked on the grid independently),
and, for the car, within the turning radius on the returned poses."""

import numpy as np
import pytest

from armkit import SE2, InvalidInput
from armkit.mobile import Bicycle
from armkit.navigation import OccupancyGrid, PRMPlanner, RRTPlanner


def dense_cells(grid, points, step=0.01):
    """The cells under points every `step` cells along the polyline (world coordinates)."""
    P = (np.asarray(points) - grid.origin) / grid.cell_size
    out = []
    for a, b in zip(P[:-1], P[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        out.append(a + np.linspace(0, 1, n + 1)[:, None] * (b - a))
    return np.floor(np.vstack(out) + 0.5).astype(int)


def assert_in_free_space(grid, points):
    cells = dense_cells(grid, points)
    h, w = grid.shape
    assert (cells >= 0).all() and (cells[:, 0] < w).all() and (cells[:, 1] < h).all()
    assert not grid.occupied[cells[:, 1], cells[:, 0]].any()


def test_prm_paths_are_free_reproducible_and_priced_by_their_length():
    grid = OccupancyGrid.random((40, 50), "clutter", 0.2, rng=4, cell_size=0.2)
    free = np.argwhere(~grid.occupied)[:, ::-1]
    start, goal = tuple(free[0]), tuple(free[-1])
    a = PRMPlanner(grid, n_samples=300, rng=1).query(start, goal)
    b = PRMPlanner(grid, n_samples=300, rng=1).query(start, goal)
    assert a.success and b.success
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_allclose(a.points[0], grid.cell_to_world(start))
    np.testing.assert_allclose(a.points[-1], grid.cell_to_world(goal))
    assert_in_free_space(grid, a.points)
    length = np.sum(np.linalg.norm(np.diff(a.points, axis=0), axis=1))
    assert a.cost == pytest.approx(length, abs=1e-9)
    again = PRMPlanner(grid, n_samples=300, rng=1)
    again.plan()
    assert again.query(goal, start).success  # one roadmap, many queries


def test_prm_reports_a_walled_off_goal():
    occ = np.zeros((20, 20), dtype=bool)
    occ[:, 10] = True
    res = PRMPlanner(OccupancyGrid(occ), n_samples=100, rng=0).query((2, 2), (15, 15))
    assert not res.success and "no path" in res.reason
    with pytest.raises(InvalidInput):
        PRMPlanner(OccupancyGrid(occ), n_samples=0)


def curvature_ok(poses, radius, max_arc):
    """|heading change| between returned poses <= the largest arc between them / radius."""
    th = np.array([p.theta for p in poses])
    dth = np.abs((np.diff(th) + np.pi) % (2 * np.pi) - np.pi)
    return float(dth.max()) <= max_arc / radius * (1 + 1e-6) + 1e-9


@pytest.mark.parametrize("reverse", [False, True])
def test_car_like_rrt_drives_within_its_turning_radius_in_free_space(reverse):
    grid = OccupancyGrid.random((30, 45), "clutter", 0.15, rng=2, cell_size=0.5)
    car = Bicycle(L=1.0, steer_max=0.6)
    radius = car.turning_radius(car.steer_max)
    free = np.argwhere(~grid.occupied)[:, ::-1]
    start = SE2(*grid.cell_to_world(free[0]), 0.0)
    goal = (*grid.cell_to_world(free[-1]), np.pi / 2)
    planner = RRTPlanner(grid, car, reverse=reverse, rng=3)
    path = planner.query(start, goal)
    assert path.success, path.reason
    assert path.poses[0].isclose(start) and path.poses[-1].isclose(SE2(*goal), atol=1e-6)
    assert curvature_ok(path.poses, radius, planner.step * grid.cell_size)
    assert_in_free_space(grid, path.points)
    if not reverse:  # forward only: the heading follows the direction of travel
        d = np.diff(path.points, axis=0)
        th = np.array([p.theta for p in path.poses])[:-1]
        along = d[:, 0] * np.cos(th) + d[:, 1] * np.sin(th)
        assert (along > -1e-9).all()
    again = RRTPlanner(grid, car, reverse=reverse, rng=3).query(start, goal)
    np.testing.assert_array_equal(again.points, path.points)


def test_car_like_rrt_bad_inputs():
    grid = OccupancyGrid(np.eye(5, dtype=bool))
    with pytest.raises(InvalidInput):
        RRTPlanner(grid)  # neither a vehicle nor a radius
    with pytest.raises(InvalidInput):
        RRTPlanner(grid, Bicycle(), turning_radius=1.0)
    planner = RRTPlanner(grid, turning_radius=1.0)
    with pytest.raises(InvalidInput, match="occupied"):
        planner.query((1.0, 1.0, 0.0), (4.0, 0.0, 0.0))
    with pytest.raises(InvalidInput, match="outside"):
        planner.query((9.0, 1.0, 0.0), (4.0, 0.0, 0.0))
