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
        scene.add_sphere("obstacle", 0.06, SE3.Trans(robot.fk(q, frame="forearm_link").translation))
        if not robot.in_collision(q, scene=scene):
            continue
        res = robot.ik(T, q, scene=scene)
        if not res.success:  # every branch blocked: then the reason says so
            assert res.reason == "in collision" and res.collisions
            continue
        checked += 1
        assert not robot.in_collision(res.q, scene=scene)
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


def test_ik_path_and_cartesian_motion_report_the_first_sample_in_collision():
    from armkit import TrajectoryError
    from armkit import trajectory as tj

    robot = Robot.load("ur5")
    q0 = free_config(robot, np.random.default_rng(20))
    T0 = robot.fk(q0)
    T1 = SE3.Trans(0.0, 0.0, 0.3) @ T0
    blocker = Scene()
    blocker.add_sphere("blocker", 0.03, SE3.Trans(0.5 * (T0.translation + T1.translation)))
    limits = dict(
        max_linear_velocity=0.2,
        max_linear_acceleration=1.0,
        max_linear_jerk=10.0,
        max_angular_velocity=1.0,
        max_angular_acceleration=3.0,
        max_angular_jerk=30.0,
    )
    ok = tj.cartesian(robot, q0, T1, dt=0.01, scene=Scene(), **limits)  # free without obstacle
    assert not robot.in_collision_batch(ok.joint.q).any()
    with pytest.raises(TrajectoryError, match="collision") as err:
        tj.cartesian(robot, q0, T1, dt=0.01, scene=blocker, **limits)
    d = err.value.details
    assert 0.0 < d["t"] < ok.duration and any("blocker" in p for p in d["pairs"])
    assert robot.in_collision(d["q"], scene=blocker)
    poses = [T0.interpolate(T1, s) for s in np.linspace(0, 1, 11)]
    path = robot.ik_path(poses, q0, scene=blocker)
    assert path.collision_index is not None and 0 < path.collision_index < 10
    assert any("blocker" in p for p in path.collision_pairs)
    clear = robot.ik_path(poses, q0, scene=Scene())
    assert clear.collision_index is None and clear.all_success
