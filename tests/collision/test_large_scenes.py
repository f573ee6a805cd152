"""Scenes of more than BLOCK free objects (several GeometryModels) answer as one model does.

The reference is one Pinocchio GeometryModel holding the robot and every object with every
checked pair, tested pair by pair (``computeCollisions`` / ``computeDistances`` without a
broad phase); a few hundred objects keep it cheap to build.
"""

import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, Robot, Scene
from armkit.collision import model as collision_model

N_OBJECTS = 450  # three blocks of BLOCK = 200


def crowded_scene(held=False):
    rng = np.random.default_rng(5)
    s = Scene()
    for k in range(N_OBJECTS):
        xyz = rng.uniform([-0.9, -0.9, -0.2], [0.9, 0.9, 1.0])
        kind = k % 3
        if kind == 0:
            s.add_box(f"box{k}", rng.uniform(0.02, 0.08, 3), SE3.Trans(*xyz))
        elif kind == 1:
            s.add_sphere(f"ball{k}", rng.uniform(0.01, 0.05), SE3.Trans(*xyz))
        else:
            s.add_cylinder(f"can{k}", 0.02, 0.1, SE3.Trans(*xyz) @ SE3.Rx(rng.uniform(0, 3)))
        if held and k == 7:
            s.add_sphere("held", 0.03)
            s.attach("held", "tool", SE3.Trans(0, 0, 0.05))
    return s


def reference(robot, scene):
    """One model: the robot, then the objects in scene order, every checked pair."""
    cm = robot.collision
    geom = pin.GeometryModel()
    for o in cm.geometry.geometryObjects:
        geom.addGeometryObject(o)
    for obj in scene:
        go = (
            collision_model._free_object(obj)
            if obj.attached_to is None
            else collision_model._held_object(cm, obj)
        )
        geom.addGeometryObject(go)
    names = list(cm.geometry_links) + scene.names
    wanted = set(cm.checks(scene).names)  # the pairs armkit checks, by name
    n_robot = len(cm.geometry_links)
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if (names[i], names[j]) in wanted and (i >= n_robot or j >= n_robot):
                geom.addCollisionPair(pin.CollisionPair(i, j))
    for i, j in cm.pair_indices:
        geom.addCollisionPair(pin.CollisionPair(i, j))
    return geom, geom.createData(), names


@pytest.mark.parametrize("held", [False, True])
def test_blocks_give_the_one_model_answers(held):
    robot = Robot.load("puma560")
    scene = crowded_scene(held)
    cm = robot.collision
    assert cm.checks(scene).blocks == 3
    geom, gdata, names = reference(robot, scene)
    model, data = robot.model.model, robot.model.model.createData()
    rng = np.random.default_rng(9)
    Q = np.array([robot.random_q(rng) for _ in range(200)])
    ref_hit, ref_pairs = [], []
    for q in Q:
        ref_hit.append(bool(pin.computeCollisions(model, data, geom, gdata, q, False)))
        hit = {
            (names[p.first], names[p.second])
            for p, r in zip(geom.collisionPairs, gdata.collisionResults, strict=True)
            if r.isCollision()
        }
        ref_pairs.append(hit)
    assert any(ref_hit) and not all(ref_hit)
    assert [robot.in_collision(q, scene=scene) for q in Q] == ref_hit
    np.testing.assert_array_equal(robot.in_collision_batch(Q, scene=scene), ref_hit)
    for q, want in zip(Q, ref_pairs, strict=True):
        assert set(robot.collisions(q, scene=scene)) == want
    for q in Q[:10]:
        pin.computeDistances(model, data, geom, gdata, q)
        d = min(r.min_distance for r in gdata.distanceResults)
        assert robot.distance(q, scene=scene, model="meshes").distance == pytest.approx(
            d, abs=1e-12
        )


def test_no_model_grows_with_the_scene():
    """The build is linear because no GeometryModel holds more than BLOCK free objects
    (one holding them all cost O(n³); the time and memory bars are in
    benchmarks/scene_scale.py)."""
    robot = Robot.load("puma560")
    s = Scene()
    for k in range(1000):
        s.add_box(f"b{k}", (0.05, 0.05, 0.05), SE3.Trans(k * 0.01, 3.0, 3.0))
    s.add_sphere("held", 0.02)
    s.attach("held", "tool", SE3.Trans(0, 0, 0.05))
    cm = robot.collision
    c = collision_model._with_scene(cm, s)  # the function that builds the blocks
    n_robot = len(cm.geometry_links)
    assert len(c.blocks) == 5
    assert all(b.geom.ngeoms <= n_robot + 1 + collision_model.BLOCK for b in c.blocks)
    assert sum(len(b.pairs) for b in c.blocks) == len(c.names) == len(c.where)
