"""coal on one pair at a time (narrow.PairTests) gives Pinocchio's answer for that pair.

The reference is ``pinocchio.computeCollision`` on the pair in the scene's own GeometryModel
(the blocks of ``model._with_scene``), with the same collision request and margin. The pair
tests build no GeometryModel, so a new scene's first plan does not pay for one.
"""

import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, Robot, Scene
from armkit._native import kernel
from armkit.collision import model as collision_model
from armkit.collision.narrow import PairTests
from armkit.planning import plan


def near_scene(held: bool) -> Scene:
    """Boxes, balls and cans around the Puma's reach, a sphere held at the tool if asked."""
    rng = np.random.default_rng(3)
    s = Scene()
    for k in range(9):
        xyz = rng.uniform([-0.6, -0.6, -0.1], [0.6, 0.6, 0.8])
        if k % 3 == 0:
            s.add_box(f"box{k}", rng.uniform(0.1, 0.3, 3), SE3.Trans(*xyz) @ SE3.Rz(k))
        elif k % 3 == 1:
            s.add_sphere(f"ball{k}", rng.uniform(0.05, 0.15), SE3.Trans(*xyz))
        else:
            s.add_cylinder(f"can{k}", 0.06, 0.3, SE3.Trans(*xyz) @ SE3.Rx(k))
        if held and k == 4:
            s.add_sphere("held", 0.04)
            s.attach("held", "tool", SE3.Trans(0, 0, 0.06))
    return s


@pytest.mark.parametrize("held", [False, True])
def test_each_pair_is_tested_as_pinocchio_tests_it(held, monkeypatch):
    monkeypatch.setattr(collision_model, "BLOCK", 4)  # three blocks: the indices differ in each
    robot = Robot.load("puma560")
    cm, scene = robot.collision, near_scene(held)
    entry = cm.checks(scene)._entry
    assert len(entry.blocks) == 3
    tests = PairTests(robot.model.model, entry.objects, entry.sides, cm.request, len(entry.names))
    model, mdata = robot.model.model, robot.model.model.createData()
    rng = np.random.default_rng(4)
    seen = set()
    for _ in range(40):
        q = robot.random_q(rng)
        tests.place(q)
        for block in entry.blocks:
            pin.updateGeometryPlacements(model, mdata, block.geom, block.data, q)
        for margin in (0.0, 0.02):
            request = tests.request(margin)
            for k, (b, j) in enumerate(entry.where):
                tests.codes[0] = k
                got = tests.hit(1, margin)
                block = entry.blocks[b]
                request.cached_gjk_guess = np.array([1.0, 0.0, 0.0])
                want = pin.computeCollision(block.geom, block.data, j, request)
                assert got == want, (entry.names[k], margin)
                seen.add(got)
    assert seen == {True, False}


@pytest.mark.skipif(kernel("spheres") is None, reason="without the kernel coal checks all")
def test_a_new_scene_is_planned_without_coal_models():
    """When the spheres and GJK decide every state, no GeometryModel of the scene is built."""
    robot = Robot.load("puma560")
    s = Scene()
    s.add_box("wall", (0.05, 1.0, 1.0), SE3.Trans(0.55, 0.0, 0.4))
    qa, qb = np.array([0.6, 0.5, -0.4, 0, 0.3, 0]), np.array([-0.6, 0.5, -0.4, 0, 0.3, 0])
    res = plan(robot, qa, qb, scene=s, rng=1)
    assert res.success
    assert robot.collision.checks(s)._entry._blocks is None
