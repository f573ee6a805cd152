"""Driving a plan with a vehicle model, checked against the true grid independently."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from armkit import InvalidInput
from armkit.mobile import Bicycle, Unicycle
from armkit.navigation import AStarPlanner, OccupancyGrid, RRTPlanner, drive


def independent_hits(grid, xy, step=0.02):
    """Occupied (or outside) cells under the driven polyline, sampled every `step` cells."""
    P = (xy - grid.origin) / grid.cell_size
    hits = 0
    for a, b in zip(P[:-1], P[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        c = np.floor(a + np.linspace(0, 1, n + 1)[:, None] * (b - a) + 0.5).astype(int)
        h, w = grid.shape
        inside = (c[:, 0] >= 0) & (c[:, 0] < w) & (c[:, 1] >= 0) & (c[:, 1] < h)
        hits += int((~inside).sum()) + int(grid.occupied[c[inside, 1], c[inside, 0]].sum())
    return hits


def test_a_grid_plan_on_an_inflated_map_is_driven_without_touching_anything():
    true = OccupancyGrid.random((40, 60), "clutter", 0.1, rng=2, cell_size=0.5)
    plan = true.inflate(0.75)
    free = np.argwhere(~plan.occupied)[:, ::-1]
    path = AStarPlanner(plan).query(tuple(free[len(free) // 10]), tuple(free[-len(free) // 10]))
    run = drive(true, path, Unicycle(), speed=1.0)
    assert run.arrived and run.clear and run.first_collision is None
    assert independent_hits(true, run.run.x[:, :2]) == 0
    assert run.deviation < 0.75


def test_a_car_like_plan_is_driven_by_the_bicycle_it_was_planned_for():
    true = OccupancyGrid.random((40, 60), "clutter", 0.1, rng=2, cell_size=0.5)
    plan = true.inflate(0.5)
    free = np.argwhere(~plan.occupied)[:, ::-1]
    car = Bicycle(L=1.0, steer_max=0.6)
    a, b = plan.cell_to_world(free[len(free) // 10]), plan.cell_to_world(free[-len(free) // 10])
    path = RRTPlanner(plan, car, rng=0, timeout=5.0).query((*a, 0.0), (*b, 0.0))
    assert path.success, path.reason
    run = drive(true, path, car, speed=1.0, lookahead=0.5)
    assert run.clear
    assert independent_hits(true, run.run.x[:, :2]) == 0
    assert not run.run.saturated.all()  # it steered within its limits most of the way


def test_cutting_a_corner_is_reported_with_the_cell_and_time():
    occ = np.zeros((12, 12), dtype=bool)
    occ[:8, 3:] = True  # an L-shaped corridor: up the left side, then right along the top
    grid = OccupancyGrid(occ)
    path = AStarPlanner(grid).query((1, 0), (11, 10))
    assert path.success
    run = drive(grid, path, Unicycle(), speed=1.0, lookahead=4.0)  # far ahead: cuts the corner
    assert len(run.collisions) and run.first_collision is not None and not run.clear
    assert independent_hits(grid, run.run.x[:, :2]) > 0
    cell = tuple(run.collisions[0])
    assert grid.occupied[cell[1], cell[0]]


def test_a_path_that_reverses_is_refused_not_driven_wrongly():
    from armkit import NotSupported

    grid = OccupancyGrid(np.zeros((20, 30), dtype=bool), cell_size=0.5)
    path = RRTPlanner(grid, turning_radius=2.0, reverse=True, rng=0).query(
        (3.0, 5.0, 0.0),
        (2.0, 5.0, 0.0),  # one metre straight behind: reversing is shortest
    )
    assert path.success
    with pytest.raises(NotSupported, match="reverse"):
        drive(grid, path, Bicycle(L=1.0, steer_max=0.5))


def test_plots_animation_and_bad_inputs():
    grid = OccupancyGrid(np.zeros((10, 10), dtype=bool))
    path = AStarPlanner(grid).query((0, 0), (9, 5))
    run = drive(grid, path, Unicycle())
    assert run.plot() is not None
    anim = run.animate()
    assert anim is not None
    with pytest.raises(InvalidInput):
        drive(grid, AStarPlanner(grid).query((0, 0), (0, 0)), Unicycle())
    with pytest.raises(InvalidInput):
        drive(grid, path, Unicycle(), speed=0.0)
    with pytest.raises(InvalidInput):
        drive(np.zeros((3, 3)), path, Unicycle())
