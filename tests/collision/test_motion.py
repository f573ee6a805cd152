"""Motion checks: the resolution bound holds for every point of the geometry, and collisions
on the segment are found."""

import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, InvalidInput, Robot, Scene
from armkit.collision.motion import van_der_corput


def geometry_points(robot, q):
    """The corners of every collision geometry's local box, in world axes, at q."""
    model, geom = robot.model.model, robot.collision.geometry
    data, gdata = model.createData(), geom.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, geom, gdata)
    pts = []
    for k, o in enumerate(geom.geometryObjects):
        o.geometry.computeLocalAABB()
        lo, hi = np.asarray(o.geometry.aabb_local.min_), np.asarray(o.geometry.aabb_local.max_)
        c = np.array(
            [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
        )
        c = c * np.asarray(o.meshScale)
        M = gdata.oMg[k]
        pts.append(c @ M.rotation.T + M.translation)
    return np.vstack(pts)


@pytest.mark.parametrize("name", ["ur5_dh", "kr5", "stanford"])
def test_no_geometry_point_moves_more_than_the_resolution_between_checked_states(name):
    robot = Robot.load(name)
    rng = np.random.default_rng(14)
    res = 0.02
    for _ in range(5):
        a, b = robot.random_q(rng), robot.random_q(rng)
        check = robot.check_motion(a, b, resolution=res)
        n = check.states - 1 if check.free else None
        if n is None:
            continue
        s = np.linspace(0.0, 1.0, n + 1)
        prev = geometry_points(robot, a)
        for si in s[1:]:
            cur = geometry_points(robot, a + si * (b - a))
            assert np.max(np.linalg.norm(cur - prev, axis=1)) <= res + 1e-9
            prev = cur


def test_van_der_corput_visits_every_state_once():
    for n in (1, 2, 7, 16, 33):
        order = van_der_corput(n)
        assert sorted(order.tolist()) == list(range(n + 1))
        assert order[0] == 0 and order[1] == n


@pytest.mark.erd
def test_a_wall_across_the_motion_is_found_and_a_clear_motion_is_free():
    robot = Robot.load("panda")
    q = robot.neutral()
    qa, qb = q.copy(), q.copy()
    qa[0], qb[0] = -1.2, 1.2  # swing the arm about the base
    wall = Scene()
    wall.add_box("wall", (0.6, 0.02, 1.0), SE3.Trans(0.45, 0.0, 0.5))
    assert not robot.in_collision(qa, wall) and not robot.in_collision(qb, wall)
    check = robot.check_motion(qa, qb, wall, resolution=0.01)
    assert not check.free and 0.0 < check.s < 1.0
    assert any("wall" in pair for pair in check.pairs)
    assert robot.in_collision(check.q, wall)
    clear = robot.check_motion(qa, qa + 0.05, wall)
    assert clear.free and clear.q is None


def test_bad_motion_requests_raise():
    robot = Robot.load("planar2")
    for bad in (0.0, -1.0, 5.0, np.nan, "fine"):
        with pytest.raises(InvalidInput):
            robot.check_motion([0, 0], [1, 1], resolution=bad)
    with pytest.raises(InvalidInput):
        robot.check_motion([-3, -3], [3, 3], resolution=1e-4)  # too many states
    with pytest.raises(InvalidInput):
        robot.check_motion([0, 0], None)
