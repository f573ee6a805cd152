"""The robot's self-collision model: pairs (adjacency, SRDF, sampling) and queries."""

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, FrameNotFound, InvalidInput, ModelError, Robot, Scene
from armkit.collision import CollisionModel
from armkit.models.library import BUNDLED


def adjacent_links(robot):
    """Link pairs joined by one joint, read from the URDF text (independent of Pinocchio)."""
    root = ET.fromstring(robot.urdf)
    return {
        frozenset((j.find("parent").get("link"), j.find("child").get("link")))
        for j in root.iter("joint")
        if j.find("parent") is not None
    }


def rigidly_adjacent_links(robot):
    """Link pairs that move together or across one movable joint, from the URDF text.

    MoveIt's "Adjacent": links joined by fixed joints form one rigid body; two links are
    adjacent if they are on one rigid body or on two joined by one movable joint.
    """
    root = ET.fromstring(robot.urdf)
    body = {link.get("name"): link.get("name") for link in root.iter("link")}

    def find(x):
        while body[x] != x:
            x = body[x]
        return x

    movable = []
    for j in root.iter("joint"):
        if j.find("parent") is None:
            continue
        a, b = j.find("parent").get("link"), j.find("child").get("link")
        if j.get("type") == "fixed":
            body[find(b)] = find(a)
        else:
            movable.append((a, b))
    joined = {frozenset((find(a), find(b))) for a, b in movable}
    names = list(body)
    return {
        frozenset((x, y))
        for x in names
        for y in names
        if x != y and (find(x) == find(y) or frozenset((find(x), find(y))) in joined)
    }


@pytest.mark.erd
def test_panda_pairs_honour_the_srdf_and_skip_adjacent_links():
    robot = Robot.load("panda")
    assert robot.srdf_path
    disabled = {
        frozenset((e.get("link1"), e.get("link2")))
        for e in ET.parse(robot.srdf_path).getroot().iter("disable_collisions")
    }
    pairs = {frozenset(p) for p in robot.collision.pairs}
    assert pairs and not pairs & disabled
    assert not pairs & adjacent_links(robot)
    assert all(len(p) == 2 for p in pairs)  # no link against itself


@pytest.mark.erd
def test_panda_neutral_is_free_and_a_folded_arm_collides():
    robot = Robot.load("panda")
    assert not robot.in_collision(robot.neutral())
    assert robot.collisions(robot.neutral()) == []
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(200):
        q = robot.random_q(rng)
        found = robot.collisions(q)
        assert bool(found) == robot.in_collision(q)
        assert set(map(frozenset, found)) <= set(map(frozenset, robot.collision.pairs))
        hits += bool(found)
    assert 0 < hits < 200  # some random configurations fold the arm into itself


@pytest.mark.erd
def test_queries_agree_with_a_plain_pinocchio_check_of_the_same_pairs():
    robot = Robot.load("ur5")
    cm = robot.collision
    model, geom = robot.model.model, robot.model.collision_geometry()
    names = cm.geometry_names
    geom.removeAllCollisionPairs()
    link = {o.name: model.frames[o.parentFrame].name for o in geom.geometryObjects}
    for a, b in cm.pairs:
        ia = [k for k, n in enumerate(names) if link[n] == a]
        ib = [k for k, n in enumerate(names) if link[n] == b]
        for i in ia:
            for j in ib:
                geom.addCollisionPair(pin.CollisionPair(min(i, j), max(i, j)))
    data, gdata = model.createData(), geom.createData()
    rng = np.random.default_rng(4)
    for _ in range(100):
        q = robot.random_q(rng)
        ref = pin.computeCollisions(model, data, geom, gdata, q, False)
        assert cm.in_collision(q) == bool(ref)


def plain_pair_loop(cm, q, scene):
    """Every checked pair tested one by one (no broad phase): the reference answer."""
    geom, data, _ = cm.checks(scene).geometry
    model = cm.km.model
    return bool(pin.computeCollisions(model, model.createData(), geom, data, q, False))


@pytest.mark.parametrize(
    "name", ["puma560", "panda_mdh", pytest.param("panda", marks=pytest.mark.erd)]
)
def test_the_broad_phase_gives_the_pair_loop_answer_with_and_without_a_scene(name):
    robot = Robot.load(name)
    cm = CollisionModel(robot.model, robot.srdf_path)
    wall = Scene()
    wall.add_box("wall", (0.05, 1.0, 0.8), SE3.Trans(0.45, 0.0, 0.4))
    rng = np.random.default_rng(11)
    Q = np.array([robot.random_q(rng) for _ in range(300)])
    for sampling_seed in (1, 2):  # new pairs each time: the broad phase must follow them
        cm.disable_pairs_by_sampling(200, rng=sampling_seed)
        for scene in (None, wall):
            ref = np.array([plain_pair_loop(cm, q, scene) for q in Q])
            if scene is wall:
                assert ref.any() and not ref.all()  # both answers occur
            assert [cm.in_collision(q, scene=scene) for q in Q] == ref.tolist()
            np.testing.assert_array_equal(cm.in_collision_batch(Q, scene=scene), ref)


def test_sampling_removes_always_and_never_colliding_pairs_reproducibly():
    robot = Robot.load("ur5_dh")
    a = CollisionModel(robot.model)
    b = CollisionModel(robot.model)
    n0 = len(a.pairs)
    ra = a.disable_pairs_by_sampling(200, rng=5)
    rb = b.disable_pairs_by_sampling(200, rng=5)
    assert ra == rb and a.pairs == b.pairs
    assert ra.remaining == len(a.pairs) == n0 - len(ra.always) - len(ra.never)
    removed = set(map(frozenset, ra.always + ra.never))
    assert not removed & set(map(frozenset, a.pairs))
    assert "disabled" in str(ra)
    with pytest.raises(InvalidInput):
        a.disable_pairs_by_sampling(3)
    with pytest.raises(InvalidInput):
        a.disable_pairs_by_sampling(100, always=1.5)


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_bundled_dh_robots_have_collision_geometry_and_a_free_neutral(name):
    robot = Robot.load(name)
    assert ET.fromstring(robot.urdf).find(".//collision") is not None
    cm = robot.collision
    assert cm.sampled.proven and cm.sampled.samples == 1000  # allowed.SAMPLES, no SRDF
    if name != "panda_mdh":  # its mid-range q4 folds the stick model's links 4 and 7
        assert not robot.in_collision(robot.neutral())


def test_bad_queries_and_models_raise():
    robot = Robot.load("planar3")
    for bad in (None, "q", [0.0, 0.0], np.full(3, np.nan), np.zeros(3, dtype=complex)):
        with pytest.raises(InvalidInput):
            robot.in_collision(bad)
        with pytest.raises(InvalidInput):
            robot.collisions(bad)
    with pytest.raises(InvalidInput):
        CollisionModel("not a model")
    no_collision = robot.urdf.replace("<collision", "<!--c").replace("</collision>", "-->")
    with pytest.raises(ModelError, match="no <collision>"):
        _ = Robot.from_urdf(no_collision).collision


@pytest.mark.erd
def test_distances_spheres_bound_the_meshes_and_witness_points_agree():
    from armkit import SE3, Scene

    robot = Robot.load("panda")
    scene = Scene()
    scene.add_box("block", (0.2, 0.2, 0.2), SE3.Trans(0.6, 0.0, 0.5))
    scene.add_sphere("ball", 0.1, SE3.Trans(0.0, 0.6, 0.5))
    scene.add_cylinder("post", 0.05, 1.0, SE3.Trans(-0.5, 0.0, 0.5))
    rng = np.random.default_rng(18)
    for _ in range(20):
        q = robot.random_q(rng)
        exact = robot.distance(q, scene=scene, model="meshes")
        fast = robot.distance(q, scene=scene, model="spheres")
        assert fast.distance <= exact.distance + 1e-9  # the spheres contain the geometry
        if exact.distance > 1e-6:
            gap = np.linalg.norm(exact.points[0] - exact.points[1])
            assert gap == pytest.approx(exact.distance, abs=1e-6)
            assert not robot.in_collision(q, scene=scene)
    with pytest.raises(InvalidInput):
        robot.distance(robot.neutral(), scene=scene, model="octree")


@pytest.mark.erd
def test_ik_with_a_margin_keeps_its_clearance():
    from armkit import SE3, Scene

    robot = Robot.load("ur5")
    rng = np.random.default_rng(19)
    q = robot.random_q(rng)
    while robot.in_collision(q):
        q = robot.random_q(rng)
    T = robot.fk(q)
    scene = Scene()
    scene.add_sphere("near", 0.05, SE3.Trans(robot.fk(q, frame="forearm_link").translation + 0.12))
    res = robot.ik(T, q, scene=scene, margin=0.02)
    if res.success:
        assert robot.distance(res.q, scene=scene, model="meshes").distance >= 0.02
    else:
        assert res.reason in ("in collision", "timeout", "max_restarts", "unreachable-looking")
    with pytest.raises(InvalidInput):
        robot.ik(T, q, margin=-1.0)


READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])  # the hand clear of the arm


@pytest.mark.erd
def test_an_open_hand_from_load_moves_the_fingers_and_their_collision_geometry():
    def panda(width):
        return Robot.load(
            "panda", locked_joints={"panda_finger_joint1": width, "panda_finger_joint2": width}
        )

    for width in (0.0, 0.04):
        robot = panda(width)
        hand = robot.fk(READY, frame="panda_hand").inverse()
        # the Panda URDF: finger joints at (0, 0, 0.0584) in the hand, sliding along +y / -y
        for finger, sign in (("panda_leftfinger", 1.0), ("panda_rightfinger", -1.0)):
            t = (hand @ robot.fk(READY, frame=finger)).translation
            np.testing.assert_allclose(t, [0.0, sign * width, 0.0584], atol=1e-12)
        part = Scene()
        part.add_box("part", (0.02, 0.02, 0.02), robot.fk(READY))  # between the fingertips
        hits = {frozenset(p) for p in robot.collisions(READY, scene=part)}
        fingers = {frozenset((f, "part")) for f in ("panda_leftfinger", "panda_rightfinger")}
        assert (hits == fingers) if width == 0.0 else not hits
        assert robot.in_collision(READY, scene=part) == (width == 0.0)
    with pytest.raises(InvalidInput, match="outside its limits"):
        panda(0.05)
    with pytest.raises(InvalidInput):
        panda(float("nan"))
    with pytest.raises(FrameNotFound):
        Robot.load("panda", locked_joints={"no_such_joint": 0.0})
    with pytest.raises(InvalidInput, match="must be a dict"):
        Robot.load("panda", locked_joints=[("panda_finger_joint1", 0.04)])


def test_locked_joints_on_a_bundled_robot_or_not_a_dict_raise():
    with pytest.raises(InvalidInput, match="bundled DH robot"):
        Robot.load("puma560", locked_joints={"q1": 0.0})
    with pytest.raises(InvalidInput, match="must be a dict"):
        Robot.from_urdf(Robot.load("planar2").urdf, locked_joints=[("q1", 0.0)])


@pytest.mark.parametrize("name", ["puma560", "ur5_dh"])
def test_write_srdf_round_trips_the_disabled_pairs_with_moveit_reasons(name, tmp_path):
    """The written file is a MoveIt SRDF; a model built from it checks the same link pairs."""
    robot = Robot.load(name)
    cm = robot.collision  # DH robots: adjacent pairs, then sampling (always / never)
    path = cm.write_srdf(tmp_path / f"{name}.srdf")
    root = ET.parse(path).getroot()
    assert root.tag == "robot" and root.get("name")
    rows = [(e.get("link1"), e.get("link2"), e.get("reason")) for e in root]
    rows = [r for r in rows if r[0] is not None]
    assert rows and all(r[2] in {"Adjacent", "Always", "Never"} for r in rows)
    links = set(cm.geometry_links)
    assert all({a, b} <= links for a, b, _ in rows)
    adjacent = {k for k in rigidly_adjacent_links(robot) if len(k) == 2 and k <= links}
    assert {frozenset(r[:2]) for r in rows if r[2] == "Adjacent"} == adjacent
    again = CollisionModel(robot.model, srdf=str(path))
    assert {frozenset(p) for p in again.pairs} == {frozenset(p) for p in cm.pairs}
    # a model built with the written file writes the same pairs, the sampled ones as "User"
    back = again.write_srdf(tmp_path / "again.srdf")
    rows2 = [(e.get("link1"), e.get("link2"), e.get("reason")) for e in ET.parse(back).getroot()]
    rows2 = [r for r in rows2 if r[0] is not None]
    assert [r[:2] for r in rows2] == [r[:2] for r in rows]
    assert {r[2] for r in rows2} <= {"Adjacent", "User"}
