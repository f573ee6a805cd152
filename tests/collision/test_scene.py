"""Scenes (building, files, MoveIt YAML) and the robot checked against them."""

import numpy as np
import pytest

from armkit import SE3, SO3, InvalidInput, Robot, Scene

MOVEIT_YAML = """
name: shelf
world:
  collision_objects:
    - id: shelf
      header: {frame_id: world}
      pose:
        position: {x: 1.0, y: 0.0, z: 0.0}
        orientation: {x: 0.0, y: 0.0, z: 0.7071067811865476, w: 0.7071067811865476}
      primitives:
        - type: box
          dimensions: [0.4, 0.2, 0.02]
        - type: 3
          dimensions: [0.5, 0.05]
      primitive_poses:
        - position: {x: 0.1, y: 0.0, z: 0.3}
          orientation: {x: 0, y: 0, z: 0, w: 1}
        - position: {x: 0.0, y: 0.0, z: 0.0}
          orientation: {x: 0, y: 0, z: 0, w: 1}
    - id: ball
      primitives:
        - type: SPHERE
          dimensions: [0.1]
      primitive_poses:
        - position: {x: 0.2, y: 0.3, z: 0.4}
          orientation: {x: 0, y: 0, z: 0, w: 1}
"""


def test_building_removing_and_bad_objects():
    s = Scene()
    s.add_box("b", (0.1, 0.2, 0.3), SE3.Trans(1, 0, 0))
    s.add_sphere("s", 0.1)
    s.add_cylinder("c", 0.05, 0.4, np.eye(4))
    assert s.names == ["b", "s", "c"] and len(s) == 3 and "b" in s
    s.remove("b")
    assert "b" not in s
    for bad in [("s", 0.1), ("", 0.1), ("x", -1.0), ("x", np.nan), ("x", "big"), ("x", 1e9)]:
        with pytest.raises(InvalidInput):
            s.add_sphere(*bad)
    with pytest.raises(InvalidInput):
        s.add_box("y", (0.1, 0.2), None)
    with pytest.raises(InvalidInput):
        s.add_box("y", (0.1, 0.2, 0.3), "pose")
    with pytest.raises(InvalidInput):
        s.remove("nothing")
    with pytest.raises(InvalidInput):
        s.add_mesh("m", "/no/such/file.stl")


def test_dict_round_trip_keeps_objects_and_poses():
    s = Scene()
    T = SE3.from_xyz_rpy([0.3, -0.2, 0.5], [0.1, -0.4, 2.0])
    s.add_box("b", (0.1, 0.2, 0.3), T)
    s.add_cylinder("c", 0.05, 0.4, T.inverse())
    s.add_sphere("held", 0.02)
    s.attach("held", "tool", SE3.Trans(0, 0, 0.05), touch_links=("link6",))
    t = Scene.from_dict(s.to_dict())
    assert t.names == s.names
    for a, b in zip(s, t, strict=True):
        assert (a.shape, a.size, a.attached_to, a.touch_links) == (
            b.shape,
            b.size,
            b.attached_to,
            b.touch_links,
        )
        assert a.pose.isclose(b.pose, atol=1e-12)
    with pytest.raises(InvalidInput):
        Scene.from_dict({"objects": [{"name": "x", "shape": "cone", "size": [1]}]})
    with pytest.raises(InvalidInput):
        Scene.from_dict([])
    for shape in ("sphere", "mesh"):  # a one-number size that is no number
        with pytest.raises(InvalidInput, match="size"):
            Scene.from_dict({"objects": [{"name": "x", "shape": shape, "size": {"r": 1}}]})


def test_moveit_yaml_primitives_and_poses():
    s = Scene.from_moveit_yaml(MOVEIT_YAML)
    assert s.names == ["shelf", "shelf/1", "ball"]
    box, cyl, ball = s["shelf"], s["shelf/1"], s["ball"]
    assert box.shape == "box" and box.size == (0.4, 0.2, 0.02)
    assert cyl.shape == "cylinder" and cyl.size == (0.05, 0.5)  # (radius, length) from (h, r)
    assert ball.shape == "sphere" and ball.size == (0.1,)
    # the object pose turns the primitive offsets by 90° about z: (0.1, 0, 0.3) -> (0, 0.1, 0.3)
    np.testing.assert_allclose(box.pose.translation, [1.0, 0.1, 0.3], atol=1e-12)
    assert box.pose.rotation.isclose(SO3.Rz(np.pi / 2), atol=1e-12)
    np.testing.assert_allclose(ball.pose.translation, [0.2, 0.3, 0.4], atol=1e-12)
    for bad in (
        "world: 3",
        "not: [a, scene]",
        "world:\n  collision_objects:\n    - id: x\n      "
        "primitives: [{type: cone, dimensions: [1]}]\n      primitive_poses: [{}]",
    ):
        with pytest.raises(InvalidInput):
            Scene.from_moveit_yaml(bad)


@pytest.mark.erd
def test_robot_against_obstacles():
    robot = Robot.load("panda")
    q = robot.neutral()
    far = Scene()
    far.add_box("far", (0.1, 0.1, 0.1), SE3.Trans(3, 3, 3))
    assert not robot.in_collision(q, scene=far) and robot.collisions(q, scene=far) == []
    base = Scene()
    base.add_sphere("at_base", 0.05, SE3.Trans(0.0, 0.0, 0.05))  # inside the base's housing
    assert ("panda_link0", "at_base") in robot.collisions(q, scene=base)
    assert robot.in_collision(q, scene=base)
    # batch equals one by one
    rng = np.random.default_rng(6)
    Q = np.array([robot.random_q(rng) for _ in range(30)])
    table = Scene()
    table.add_box("table", (2.0, 2.0, 0.05), SE3.Trans(0.0, 0.0, 0.3))
    np.testing.assert_array_equal(
        robot.in_collision_batch(Q, scene=table), [robot.in_collision(x, scene=table) for x in Q]
    )


@pytest.mark.erd
def test_an_attached_object_moves_with_the_tool():
    robot = Robot.load("panda")
    q = robot.neutral()
    s = Scene()
    tcp = robot.fk(q)
    s.add_sphere("part", 0.03, tcp)  # a part between the fingers
    s.add_box("table", (1.0, 1.0, 0.05), SE3.Trans(tcp.translation[0], 0.0, 0.05))
    robot.attach(s, "part", q)
    assert s["part"].attached_to == robot.tool_frame
    assert "part" not in {
        n for pair in robot.collisions(q, scene=s) for n in pair
    }  # fingers may touch
    # lower the tool until the part (not the hand) touches the table
    res = robot.ik(tcp @ SE3.Trans(0.0, 0.0, 0.0), q)  # (same pose: a sanity check of the path)
    assert res.success
    lowered = SE3.Trans(0.0, 0.0, -(tcp.translation[2] - 0.09)) @ tcp
    q_low = robot.ik(lowered, q).q
    hits = robot.collisions(q_low, scene=s)
    assert ("part", "table") in hits or ("table", "part") in hits
    with pytest.raises(InvalidInput):
        robot.attach(s, "part", q)  # already attached
    s.detach("part", lowered)
    assert s["part"].attached_to is None


def test_every_scene_state_is_checked_as_it_is():
    """Scenes made and dropped in a loop reuse memory addresses; none inherits another's answer."""
    robot = Robot.load("planar2")
    q = np.array([0.0, 0.0])
    on_link1, far = SE3.Trans(0.5, 0.0, 0.0), SE3.Trans(5.0, 5.0, 0.0)
    for i in range(400):
        scene = Scene()
        scene.add_sphere("ball", 0.1, on_link1 if i % 2 else far)
        assert robot.in_collision(q, scene=scene) == bool(i % 2)
        assert robot.check_motion(q, q + 0.01, scene=scene).free != bool(i % 2)
        del scene


@pytest.mark.parametrize("how", ["copy", "deepcopy", "pickle"])
def test_a_copied_scene_is_its_own(how):
    import copy
    import pickle

    robot = Robot.load("planar2")
    q = np.array([0.0, 0.0])
    scene = Scene()
    scene.add_sphere("ball", 0.1, SE3.Trans(0.5, 0.0, 0.0))
    assert robot.in_collision(q, scene=scene)
    dup = {
        "copy": copy.copy,
        "deepcopy": copy.deepcopy,
        "pickle": lambda s: pickle.loads(pickle.dumps(s)),
    }[how](scene)
    assert robot.in_collision(q, scene=dup)
    dup.remove("ball")
    assert not robot.in_collision(q, scene=dup)
    assert "ball" in scene and robot.in_collision(q, scene=scene)
