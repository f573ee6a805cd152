"""Motion checks: the resolution bound holds for every point of the geometry, and collisions
on the segment are found."""

import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, InvalidInput, Robot, Scene
from tests.helpers import collides_along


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
def test_no_geometry_point_travels_farther_than_the_motion_bound(name):
    """The bound sum_j r_j |dq_j| that spaces the checked states (and certifies the intervals
    between them) is at least the path length of every geometry corner, summed over fine
    steps along the segment."""
    robot = Robot.load(name)
    cm = robot.collision
    reach = np.where(robot.model.prismatic, 1.0, cm.checks(None).reach)
    rng = np.random.default_rng(14)
    for _ in range(5):
        a, b = robot.random_q(rng), robot.random_q(rng)
        bound = float(np.sum(reach * np.abs(b - a)))
        travelled = np.zeros(len(geometry_points(robot, a)))
        prev = geometry_points(robot, a)
        for si in np.linspace(0.0, 1.0, 401)[1:]:
            cur = geometry_points(robot, a + si * (b - a))
            travelled += np.linalg.norm(cur - prev, axis=1)
            prev = cur
        assert travelled.max() <= bound + 1e-9


@pytest.mark.erd
def test_a_wall_across_the_motion_is_found_and_a_clear_motion_is_free():
    robot = Robot.load("panda")
    q = robot.neutral()
    qa, qb = q.copy(), q.copy()
    qa[0], qb[0] = -1.2, 1.2  # swing the arm about the base
    wall = Scene()
    wall.add_box("wall", (0.6, 0.02, 1.0), SE3.Trans(0.45, 0.0, 0.5))
    assert not robot.in_collision(qa, scene=wall) and not robot.in_collision(qb, scene=wall)
    check = robot.check_motion(qa, qb, scene=wall, resolution=0.01)
    assert not check.free and 0.0 < check.s < 1.0
    assert any("wall" in pair for pair in check.pairs)
    assert robot.in_collision(check.q, scene=wall)
    clear = robot.check_motion(qa, qa + 0.05, scene=wall)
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


def _fine_collision(robot, scene, a, b, step=5e-4):
    """Plain Pinocchio checks (not armkit's) at joint steps of at most ``step`` rad."""
    return collides_along(robot, scene, np.array([a, b]), step)


def _ball(p):
    s = Scene()
    s.add_sphere("ball", 0.01, SE3.Trans(*p))
    return s


@pytest.mark.erd
def test_a_free_motion_is_free_between_its_checked_states_too():
    """A small ball placed just inside the swept volume of a swing (found by bisection on
    a plain Pinocchio check at 2 mrad steps): the links only graze it between states 2 cm
    apart, which a check of the states alone misses; check_motion must not call it free."""
    robot = Robot.load("panda")
    ready = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    rng = np.random.default_rng(0)
    grazing = 0
    for _ in range(6):
        a, b = ready.copy(), ready.copy()
        a[0], b[0] = -0.5, 0.5
        a, b = a + rng.normal(scale=0.2, size=7), b + rng.normal(scale=0.2, size=7)
        mid = robot.fk(0.5 * (a + b)).translation
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        if not _fine_collision(robot, _ball(mid), a, b, 2e-3):
            continue
        near, far = 0.0, 0.3  # the ball at mid + lam u: colliding at near, free at far
        for _ in range(14):
            lam = 0.5 * (near + far)
            if _fine_collision(robot, _ball(mid + lam * u), a, b, 2e-3):
                near = lam
            else:
                far = lam
        for eps in np.linspace(0.0, 0.004, 9):
            scene = _ball(mid + (near - eps) * u)
            if robot.in_collision(a, scene=scene) or robot.in_collision(b, scene=scene):
                continue
            if _fine_collision(robot, scene, a, b, 2e-3):
                grazing += 1
                assert not robot.check_motion(a, b, scene=scene, resolution=0.02).free
    assert grazing >= 20


class _Coal:
    """Stands in for narrow.PairTests: in collision below ``depth`` [m] of margin."""

    def __init__(self, depth: float):
        self.depth, self.asked = depth, []

    def place(self, q: np.ndarray) -> None:
        pass

    def hit(self, n: int, margin: float) -> bool:
        self.asked.append(margin)
        return margin >= self.depth


@pytest.mark.parametrize(
    ("depth", "asked", "found"),
    [
        (0.0, [0.0], (-1.0, 3)),  # in collision: one test at 0, the ladder's count
        (0.001, [0.0, 0.04, 0.005], (0.0, 3)),  # free, closer than the base
        (0.01, [0.0, 0.04, 0.005], (0.005, 2)),
        (0.05, [0.0, 0.04], (0.04, 1)),
    ],
)
def test_the_pairs_left_to_coal_are_tested_at_0_first(monkeypatch, depth, asked, found):
    """The meshes decide the pairs the spheres and GJK leave: contact first, then the ladder."""
    from armkit.collision.motion import _tests

    robot = Robot.load("kr5")
    t = _tests(robot.collision.checks(Scene()), 0.01)
    coal = _Coal(depth)
    monkeypatch.setattr(t, "pairs", coal)
    assert (t.base, t.rungs[-1]) == (0.005, 0.04)
    assert t.meshes(robot.random_q(np.random.default_rng(1)), 0.04, 2) == found
    assert coal.asked == asked
