"""A goal that coal's GJK calls free on the hand's convex hull although the hand's mesh passes
through a cylinder (coal 3.0.3, from the initial direction it starts with): armkit must say
"in collision", on every path (the compiled kernel's and coal's broad phase), and refuse to plan to it.

The scene and configuration are a table-pick problem of benchmarks/planning.py's generator
(an IK grasp goal): the cylinder ``obj1`` enters the hand's palm through a face, with no hull
vertex inside it. The truth here is independent of coal: points sampled on the hand mesh's
triangles that lie inside the cylinder.
"""

import numpy as np
import pinocchio as pin
import pytest

from armkit import Robot, Scene
from armkit.collision.meshes import mesh_arrays
from armkit.planning import plan

pytestmark = pytest.mark.erd

YAW = -0.21350423236821978
SCENE = {
    "objects": [
        {"name": "table_top", "shape": "box", "size": [0.6, 1.0, 0.04],
         "xyz": [0.6511821624700257, 0.09009273926518707, 0.41972988942744877]},
        {"name": "leg0", "shape": "box", "size": [0.04, 0.04, 0.3997298894274488],
         "xyz": [1.0146380101394783, 0.4922119340257452, 0.1998649447137244]},
        {"name": "leg1", "shape": "box", "size": [0.04, 0.04, 0.3997298894274488],
         "xyz": [0.8154653012554263, -0.4264448201734435, 0.1998649447137244]},
        {"name": "leg2", "shape": "box", "size": [0.04, 0.04, 0.3997298894274488],
         "xyz": [0.4868990236846251, 0.6066302987038177, 0.1998649447137244]},
        {"name": "leg3", "shape": "box", "size": [0.04, 0.04, 0.3997298894274488],
         "xyz": [0.28772631480057315, -0.31202645549537106, 0.1998649447137244]},
        {"name": "obj0", "shape": "cylinder", "size": [0.03, 0.14091991363691614],
         "xyz": [0.6560718171176166, 0.3572855331670564, 0.5101898462459069]},
        {"name": "obj1", "shape": "cylinder", "size": [0.03, 0.15381433132192784],
         "xyz": [0.5081226317958072, 0.32863168319375424, 0.5166370550884127]},
        {"name": "obj2", "shape": "cylinder", "size": [0.03, 0.14534978894806516],
         "xyz": [0.6920475324119615, -0.07986927765774376, 0.5124047839014814]},
    ]
}  # fmt: skip
for _o in SCENE["objects"]:
    _o["rpy"] = [0.0, 0.0, YAW]
GOAL = [2.0791789821434308, -0.4046167924839397, -1.481135570425939, -1.9749574086797332,
        -2.8973, 2.722500501470107, 0.15653855665318261]  # fmt: skip
START = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]


@pytest.fixture(scope="module")
def robot():
    return Robot.load("panda")


def hand_points_inside_obj1(robot, n=200_000):
    """Points of the hand mesh's surface inside the cylinder obj1 (NumPy only)."""
    cm = robot.collision
    model, data = robot.model.model, robot.model.model.createData()
    geom = cm.geometry
    gdata = geom.createData()
    pin.updateGeometryPlacements(model, data, geom, gdata, np.array(GOAL))
    k = [o.name for o in geom.geometryObjects].index("panda_hand_0")
    V, T = mesh_arrays(geom.geometryObjects[k].geometry)
    M = gdata.oMg[k]
    W = V @ M.rotation.T + M.translation
    rng = np.random.default_rng(0)
    a, b = rng.random((n, 1)), rng.random((n, 1))
    flip = (a + b > 1)[:, 0]
    a[flip], b[flip] = 1 - a[flip], 1 - b[flip]
    t = rng.integers(0, len(T), n)
    P = W[T[t, 0]] + a * (W[T[t, 1]] - W[T[t, 0]]) + b * (W[T[t, 2]] - W[T[t, 0]])
    radius, length = SCENE["objects"][6]["size"]
    c, s = np.cos(YAW), np.sin(YAW)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    L = (P - SCENE["objects"][6]["xyz"]) @ R  # in the cylinder's frame
    return int(np.sum((np.hypot(L[:, 0], L[:, 1]) < radius) & (np.abs(L[:, 2]) < length / 2)))


def test_the_hand_mesh_really_passes_through_the_cylinder(robot):
    assert hand_points_inside_obj1(robot) > 1000


def test_every_check_calls_the_goal_in_collision(robot):
    cm = robot.collision
    scene = Scene.from_dict(SCENE)
    # first, on a fresh checker (the compiled kernel's path)
    assert cm.in_collision(GOAL, scene=scene)
    assert ("panda_hand", "obj1") in cm.collisions(GOAL, scene=scene)
    assert cm.in_collision_batch(np.array([GOAL]), scene=scene).tolist() == [True]
    assert not cm.checks(scene).free(np.array(GOAL))
    assert cm.checks(scene).hit_test()(np.array(GOAL))  # coal's broad phase alone
    rng = np.random.default_rng(3)  # after other queries too
    for _ in range(200):
        cm.in_collision(robot.random_q(rng), scene=scene)
    assert cm.in_collision(GOAL, scene=scene)


def test_planning_to_it_is_refused(robot):
    res = plan(robot, START, GOAL, scene=Scene.from_dict(SCENE), rng=0, timeout=0.5)
    assert not res.success and res.reason.startswith("goal in collision")
    assert "obj1" in res.reason
