"""The compiled sphere-model check (native/spheres.cpp) against an independent brute force.

The brute force here places every sphere with Pinocchio's own forward kinematics and tests
every checked sphere pair and every sphere against every obstacle, in float64, with no
bounding-sphere shortcut. The compiled kernel must flag exactly the configurations it flags (but for
configurations within 1e-9 m of touching), and the NumPy float32 kernel, whose radii are grown
by FLOAT32_SLACK, a superset of them.
"""

import numpy as np
import pinocchio as pin
import pytest

import armkit.collision.spheres as spheres_module
from armkit import SE3, Robot, Scene
from armkit._native import kernel
from tests.helpers import collides_along, motion_fields

C = kernel("spheres")
pytestmark = pytest.mark.skipif(
    C is None,
    reason="the compiled sphere check is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


def signed_distance(shape, size, T, x):
    local = T[:3, :3].T @ (x - T[:3, 3])
    if shape == "sphere":
        return np.linalg.norm(local) - size[0]
    if shape == "box":
        q = np.abs(local) - 0.5 * np.asarray(size)
        return np.linalg.norm(np.maximum(q, 0.0)) + min(q.max(), 0.0)
    radial, axial = np.hypot(local[0], local[1]) - size[0], abs(local[2]) - 0.5 * size[1]
    return np.hypot(max(radial, 0.0), max(axial, 0.0)) + min(max(radial, axial), 0.0)


def brute_force_margin(robot, sm, obstacles, q):
    """The smallest (gap between checked spheres or to an obstacle, minus radii) at q."""
    model, data = robot.model.model, robot.model.model.createData()
    pin.forwardKinematics(model, data, q)
    centres = np.array([data.oMi[int(j)].act(c) for j, c in zip(sm.joint, sm.centres, strict=True)])
    gaps = [
        np.linalg.norm(centres[a] - centres[b]) - sm.radii[a] - sm.radii[b]
        for a, b in zip(sm.ia, sm.ib, strict=True)
    ]
    for shape, size, T in obstacles:
        gaps += [
            signed_distance(shape, size, T, x) - r for x, r in zip(centres, sm.radii, strict=True)
        ]
    return min(gaps)


def scene():
    s = Scene()
    s.add_box("table", (0.6, 1.0, 0.05), SE3.Trans(0.5, 0.0, 0.1) @ SE3.Rz(0.3))
    s.add_sphere("ball", 0.12, SE3.Trans(0.3, -0.3, 0.5))
    s.add_cylinder("post", 0.05, 1.0, SE3.Trans(-0.3, 0.3, 0.5) @ SE3.Rx(0.4))
    return s


@pytest.mark.parametrize(
    "name", ["kr5", "puma560", "stanford", pytest.param("panda", marks=pytest.mark.erd)]
)
def test_c_flags_exactly_what_the_brute_force_finds(name, monkeypatch):
    if name == "panda":
        pytest.importorskip("example_robot_data")
    robot = Robot.load(name)
    cm, sm = robot.collision, robot.collision.spheres
    s = scene()
    obstacles = cm.checks(s).obstacles
    rng = np.random.default_rng(21)
    Q = np.array([robot.random_q(rng) for _ in range(300)])
    fast = cm.checks(s).sphere_candidates(Q)
    margins = np.array([brute_force_margin(robot, sm, obstacles, q) for q in Q])
    clear = np.abs(margins) > 1e-9
    np.testing.assert_array_equal(fast[clear], margins[clear] < 0)
    assert 0.05 < fast.mean() < 0.95  # both answers occur
    monkeypatch.setattr(spheres_module, "_C", None)
    slow = cm.checks(s).sphere_candidates(Q)  # the float32 kernel, radii grown: a superset
    assert not np.any(fast & ~slow)
    assert np.all(margins[slow & ~fast] < 1e-4)


@pytest.mark.parametrize("name", ["kr5", "puma560"])
def test_c_margins_flag_what_the_brute_force_finds_near_and_far(name):
    """At margins above 0 too, with obstacles the robot's box and each obstacle's box cull:
    far away, tilted thin boards (boxes much larger than the board), cans and balls."""
    robot = Robot.load(name)
    cm, sm = robot.collision, robot.collision.spheres
    s = scene()
    s.add_box("far", (0.2, 0.2, 0.2), SE3.Trans(5.0, 0.0, 0.0))
    s.add_box("board", (1.2, 0.4, 0.01), SE3.Trans(0.0, 0.6, 0.4) @ SE3.Rx(0.7) @ SE3.Rz(0.5))
    s.add_cylinder("can", 0.03, 0.2, SE3.Trans(-0.4, -0.4, 0.3) @ SE3.Ry(1.1))
    s.add_sphere("pea", 0.01, SE3.Trans(0.2, 0.2, 0.9))
    checker = cm.checks(s).sphere_checker
    obstacles = cm.checks(s).obstacles
    rng = np.random.default_rng(27)
    Q = np.array([robot.random_q(rng) for _ in range(300)])
    margins = np.array([brute_force_margin(robot, sm, obstacles, q) for q in Q])
    for margin in (0.0, 0.01, 0.03):
        flagged = checker.candidates(Q, margin)
        clear = np.abs(margins - margin) > 1e-9
        np.testing.assert_array_equal(flagged[clear], margins[clear] < margin)
        assert 0.05 < flagged.mean() < 0.95  # both answers occur


def test_c_checks_the_robot_alone_and_an_empty_batch():
    robot = Robot.load("ur5_dh")
    cm, sm = robot.collision, robot.collision.spheres
    rng = np.random.default_rng(22)
    Q = np.array([robot.random_q(rng) for _ in range(200)])
    fast = cm.checks(None).sphere_candidates(Q)
    margins = np.array([brute_force_margin(robot, sm, [], q) for q in Q])
    clear = np.abs(margins) > 1e-9
    np.testing.assert_array_equal(fast[clear], margins[clear] < 0)
    assert cm.checks(None).sphere_candidates(Q[:0]).shape == (0,)


def test_the_kernel_refuses_arrays_that_do_not_fit():
    robot = Robot.load("ur5_dh")
    packed = list(robot.collision.spheres._c_model())
    Q = np.zeros((2, robot.nq))
    checker = C.Checker(*packed, np.zeros((0, 20)))
    assert len(checker.candidates(Q)) == 2
    bad = list(packed)
    bad[3] = np.full_like(packed[3], 99)  # a sphere on a joint that does not exist
    with pytest.raises(ValueError, match="sjoint"):
        C.Checker(*bad, np.zeros((0, 20)))
    # dtype, shape, layout and writability are the binding's (a TypeError, never a copy) ...
    with pytest.raises(TypeError, match="obstacles"):
        C.Checker(*packed, np.zeros((1, 7)))
    with pytest.raises(TypeError, match="float64"):
        checker.candidates(Q.astype(np.float32))
    with pytest.raises(TypeError):
        checker.candidates(np.zeros((2, 2 * robot.nq))[:, ::2])  # not C-contiguous
    with pytest.raises(TypeError):
        checker.clear(Q, 0.0)  # two configurations where one is asked for
    codes = np.zeros(64, dtype=np.int32)
    codes.flags.writeable = False
    with pytest.raises(TypeError):
        checker.uncleared(Q[0], 0.0, codes)  # an output that cannot be written
    # ... sizes and values the code's (a ValueError)
    with pytest.raises(ValueError, match="margin"):
        checker.clear(Q[0], -1.0)
    with pytest.raises(ValueError, match="one configuration"):
        checker.clear(np.zeros(robot.nq + 1), 0.0)
    with pytest.raises(ValueError, match="nq"):
        checker.candidates(np.zeros((2, robot.nq + 1)))


def test_sphere_clearance_certifies_the_margin_on_the_meshes():
    """Where the spheres clear a margin, coal's distance on the geometry is at least that."""
    robot = Robot.load("puma560")
    cm = robot.collision
    s = scene()
    clear = cm.checks(s).sphere_checker.clear
    rng = np.random.default_rng(23)
    certified = 0
    for _ in range(150):
        q = robot.random_q(rng)
        for margin in (0.0, 0.01, 0.05):
            if clear(q, margin):
                certified += 1
                assert cm.distance(q, scene=s, model="meshes").distance >= margin - 1e-9
    assert certified > 50


def test_batch_and_single_checks_agree_with_the_meshes_alone(monkeypatch):
    """The sphere broad phase changes no answer of in_collision(_batch)."""
    robot = Robot.load("kr5")
    s = scene()
    rng = np.random.default_rng(24)
    Q = np.array([robot.random_q(rng) for _ in range(200)])
    fast = robot.in_collision_batch(Q, scene=s)
    single = [robot.in_collision(q, scene=s) for q in Q]
    monkeypatch.setattr(spheres_module, "_C", None)
    robot2 = Robot.load("kr5")  # a fresh collision model, without the kernel
    slow = np.array([robot2.collision.checks(s).hit_test()(q) for q in Q])
    np.testing.assert_array_equal(fast, slow)
    np.testing.assert_array_equal(single, slow)
    assert 0 < slow.sum() < len(Q)


@pytest.mark.parametrize("name", ["kr5", "puma560", "stanford"])
def test_the_c_bisection_checks_motions_exactly_as_the_python_one(name):
    """Same verdict, first colliding state, pairs and number of checks, state for state."""
    from armkit.collision.motion import _tests, segment

    robot = Robot.load(name)
    cm, s = robot.collision, scene()
    rng = np.random.default_rng(25)
    verdicts = set()
    for _ in range(60):
        a = robot.random_q(rng)
        b = a + rng.uniform(0.05, 0.6) * (robot.random_q(rng) - a)
        for res, ends in ((0.01, False), (0.002, True)):
            t = _tests(cm.checks(s), res)
            fast = segment(cm.checks(s), a, b, res, ends=ends)
            native, t.native = t.native, None
            try:
                slow = segment(cm.checks(s), a, b, res, ends=ends)
            finally:
                t.native = native
            assert native is not None
            assert motion_fields(fast) == motion_fields(slow)
            if fast.q is not None:
                np.testing.assert_array_equal(fast.q, slow.q)
            verdicts.add(fast.free)
    assert verdicts == {True, False}


def test_uncleared_lists_every_pair_the_meshes_find_within_the_margin():
    """Checker.uncleared's codes name each pair closer than the margin on the geometry.

    (The pairs the spheres do not clear, less those GJK finds at least the margin apart.)
    """
    robot = Robot.load("puma560")
    cm, s = robot.collision, scene()
    checker, tests = cm.checks(s).pair_tests
    names = cm.checks(s).geometry[2]
    rng = np.random.default_rng(26)
    listed = 0
    for _ in range(150):
        q = robot.random_q(rng)
        for margin in (0.0, 0.01, 0.05):
            n = checker.uncleared(q, margin, tests.codes)
            codes = tests.codes[:n].tolist()
            assert len(set(codes)) == n and all(0 <= k < len(names) for k in codes)
            assert set(cm.checks(s).pairs_at(q, margin)) <= {names[k] for k in codes}
            if checker.clear(q, margin):  # GJK may clear more pairs than the spheres
                assert n == 0
            listed += n
    assert listed > 50
    with pytest.raises(ValueError, match="writable int32"):
        checker.uncleared(q, 0.0, np.zeros(1, dtype=np.int32))


@pytest.mark.parametrize("name", ["kr5", "puma560", pytest.param("panda", marks=pytest.mark.erd)])
def test_motion_checks_on_the_uncleared_pairs_equal_the_broad_phase(name, monkeypatch):
    """coal on the pairs the spheres leave (C bisection) = the broad phase on all (Python).

    On the Panda's meshes the C bisection also decides collisions without coal where a hull
    vertex (a vertex of the mesh) is inside an obstacle (``vertex_inside``).
    """
    from armkit.collision.motion import _tests, segment

    robot, plain = Robot.load(name), Robot.load(name)
    s = scene()
    cm = robot.collision
    monkeypatch.setattr(plain.collision.checks(s), "pair_tests", None)  # no kernel there
    assert _tests(cm.checks(s), 0.01).native is not None
    assert _tests(plain.collision.checks(s), 0.01).native is None
    t = _tests(cm.checks(s), 0.01)
    by_coal = []  # the collisions coal found for the C bisection
    meshes = t.meshes

    def counted(q, margin, n=None):
        found = meshes(q, margin, n)
        by_coal.append(found[0] < 0.0)
        return found

    monkeypatch.setattr(t, "meshes", counted)
    rng = np.random.default_rng(27)
    inside = 0  # collisions the C bisection found without coal
    for _ in range(40):
        a = robot.random_q(rng)
        b = a + rng.uniform(0.05, 0.6) * (robot.random_q(rng) - a)
        by_coal.clear()
        fast = segment(cm.checks(s), a, b, 0.01)
        slow = segment(plain.collision.checks(s), a, b, 0.01)
        assert motion_fields(fast) == motion_fields(slow)
        inside += fast.s is not None and fast.s not in (0.0, 1.0) and not any(by_coal)
    assert (inside > 0) == (name == "panda")  # the DH robots have no meshes


def checking_geometry(cm, s):
    """The scene checker's geometry with each robot mesh replaced by its hull (GJK's shapes)."""
    from armkit.collision.hulls import robot_hulls

    geom = cm.checks(s).geometry[0]
    hulls = robot_hulls(cm)
    out = pin.GeometryModel()
    for k, o in enumerate(geom.geometryObjects):
        if k < len(hulls) and hulls[k] is not None:
            o = o.copy()
            o.geometry = hulls[k]
        out.addGeometryObject(o)
    for pair in geom.collisionPairs:
        out.addCollisionPair(pair)
    return out


@pytest.mark.parametrize("name", ["puma560", "kr5", pytest.param("panda", marks=pytest.mark.erd)])
def test_gjk_verdicts_agree_with_coal_distances(name):
    """GJK's "apart" and "closer" on every checked pair against coal's distance on the checking
    geometry (hulls, boxes, cylinders; and the scene's box, sphere and cylinder)."""
    robot = Robot.load(name)
    cm, s = robot.collision, scene()
    checker, tests = cm.checks(s).pair_tests
    fast = checking_geometry(cm, s)
    data = fast.createData()
    model, mdata = robot.model.model, robot.model.model.createData()
    rng = np.random.default_rng(28)
    decided = total = 0
    for _ in range(40):
        q = robot.random_q(rng)
        pin.updateGeometryPlacements(model, mdata, fast, data, q)
        for k in range(len(fast.collisionPairs)):
            d = pin.computeDistance(fast, data, k).min_distance
            for margin in (0.0, 0.004, 0.02, 0.05):
                verdict = checker.verdict(q, k, margin)
                total += 1
                decided += verdict != 0
                if verdict == 1:
                    assert d >= margin - 1e-6, (k, margin, d)
                elif verdict == -1:
                    assert margin > 0 and d < margin + 1e-6, (k, margin, d)
    assert decided > 0.95 * total


@pytest.mark.erd
def test_hill_climbing_supports_are_the_farthest_hull_vertices():
    """GJK's support on a hull (hill climbing on its edges) is the brute-force farthest vertex."""
    from armkit.collision.spheres import _convex_shapes

    robot = Robot.load("panda")
    cm = robot.collision
    checker = cm.checks(None).sphere_checker
    shapes, verts, _, _ = _convex_shapes(cm)
    model, data = robot.model.model, robot.model.model.createData()
    rng = np.random.default_rng(29)
    climbed = 0
    for _ in range(30):
        q = robot.random_q(rng)
        pin.forwardKinematics(model, data, q)
        for g, row in enumerate(shapes):
            if row[0] != 1:
                continue
            M = data.oMi[int(cm.geometry.geometryObjects[g].parentJoint)]
            local = verts[int(row[1]) : int(row[1] + row[2])]
            world = local @ np.asarray(M.rotation).T + np.asarray(M.translation)
            for u in rng.normal(size=(10, 3)):
                x = np.asarray(checker.support(q, g, tuple(u)))
                assert x @ u >= (world @ u).max() - 1e-12
                climbed += row[2] > 16
    assert climbed > 1000


@pytest.mark.parametrize("name", ["kr5", "puma560", pytest.param("panda", marks=pytest.mark.erd)])
def test_the_c_polyline_check_gives_the_python_verdict(name, monkeypatch):
    """motion.polyline compiled (Checker.polyline) and in Python: the same verdict."""
    from armkit.collision.motion import _tests, polyline

    robot = Robot.load(name)
    cm, s = robot.collision, scene()
    t = _tests(cm.checks(s), 0.01)
    assert t.ladder is not None
    rng = np.random.default_rng(28)
    verdicts = []
    for _ in range(30):
        a, b = robot.random_q(rng), robot.random_q(rng)
        Q = a + np.linspace(0.0, 1.0, int(rng.integers(2, 40)))[:, None] * (b - a)
        Q += rng.normal(0.0, 0.02, Q.shape)  # a bent line: its segments are not colinear
        Q = np.clip(Q, *robot.qlim)
        fast = polyline(cm.checks(s), Q, 0.01)
        with monkeypatch.context() as m:
            m.setattr(t, "ladder", None)
            slow = polyline(cm.checks(s), Q, 0.01)
        assert fast == slow
        if fast:  # and free on the meshes, sampled every 0.002 rad
            assert not collides_along(robot, s, Q, 0.002)
        verdicts.append(fast)
    assert set(verdicts) == {True, False}
