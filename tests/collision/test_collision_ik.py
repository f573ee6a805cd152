"""Collision-aware IK: only collision-free solutions, or a reason naming the pairs."""

import numpy as np
import pytest

from armkit import SE3, Robot, Scene

pytestmark = pytest.mark.erd


def free_config(robot, rng):
    while True:
        q = robot.random_q(rng)
        if not robot.in_collision(q):
            return q


def test_closed_form_solutions_in_collision_are_skipped():
    robot = Robot.load("ur5")
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(20):
        q = free_config(robot, rng)
        T = robot.fk(q)
        scene = Scene()
        scene.add_sphere("obstacle", 0.06, SE3.Trans(robot.fk(q, "forearm_link").translation))
        if not robot.in_collision(q, scene):
            continue
        res = robot.ik(T, q, scene=scene)
        if not res.success:  # every branch blocked: then the reason says so
            assert res.reason == "in collision" and res.collisions
            continue
        checked += 1
        assert not robot.in_collision(res.q, scene)
        assert robot.fk(res.q).isclose(T, atol=1e-6)
        assert np.abs(res.q - q).max() > 1e-3  # not the blocked branch
    assert checked >= 5


def test_a_target_inside_an_obstacle_reports_the_pairs():
    robot = Robot.load("ur5")
    q = free_config(robot, np.random.default_rng(12))
    T = robot.fk(q)
    scene = Scene()
    scene.add_sphere("at_tool", 0.05, SE3.Trans(T.translation))
    res = robot.ik(T, q, scene=scene, timeout=0.05)
    assert not res.success and res.reason == "in collision"
    assert any("at_tool" in pair for pair in res.collisions)


def test_numerical_ik_returns_self_collision_free_solutions():
    robot = Robot.load("panda")
    rng = np.random.default_rng(13)
    for k in range(15):
        T = robot.fk(free_config(robot, rng))
        res = robot.ik(T, robot.random_q(rng), collision_free=True, rng=k)
        assert res.success, res
        assert not robot.in_collision(res.q)
