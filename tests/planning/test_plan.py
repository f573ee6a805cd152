"""Planning: paths and trajectories re-checked independently, reproducible, honest failures."""

import time

import numpy as np
import pytest

from armkit import SE3, InvalidInput, Robot, Scene
from armkit.planning import PLANNERS, plan

ROBOT = Robot.load("planar2")
START, GOAL = np.array([-2.0, 0.5]), np.array([2.0, -0.5])


def obstacle_scene():
    s = Scene()
    s.add_sphere("post", 0.25, SE3.Trans(1.2, 0.9, 0.0))  # in the way of a direct swing
    return s


def assert_really_free(robot, res, scene, resolution=0.01):
    """Every edge at a four times finer resolution, and every trajectory sample."""
    assert res.success, res.reason
    P = res.path
    np.testing.assert_allclose(P[0], START, atol=1e-9)
    assert not robot.in_collision(P[-1], scene=scene)
    for a, b in zip(P[:-1], P[1:], strict=True):
        assert robot.check_motion(a, b, scene=scene, resolution=resolution / 4).free
    Q = res.trajectory.q
    assert not robot.in_collision_batch(Q, scene=scene).any()
    np.testing.assert_allclose(Q[0], P[0], atol=1e-9)
    np.testing.assert_allclose(Q[-1], P[-1], atol=1e-9)


def test_the_straight_swing_collides_and_the_plan_goes_around():
    scene = obstacle_scene()
    assert not ROBOT.check_motion(START, GOAL, scene=scene).free
    res = plan(ROBOT, START, GOAL, scene=scene, rng=3, timeout=2.0)
    assert_really_free(ROBOT, res, scene)
    np.testing.assert_allclose(res.path[-1], GOAL, atol=1e-9)
    assert res.checks > 0 and res.planning_time > 0


def test_equal_seeds_give_equal_plans():
    scene = obstacle_scene()
    a = plan(ROBOT, START, GOAL, scene=scene, rng=5, timeout=2.0)
    b = plan(ROBOT, START, GOAL, scene=scene, rng=5, timeout=2.0)
    assert a.success and b.success
    np.testing.assert_array_equal(a.path, b.path)


@pytest.mark.parametrize("planner", sorted(set(PLANNERS) - {"rrtconnect"}))
def test_other_planners(planner):
    scene = obstacle_scene()
    # 2 s as in the tests above: FMT* checks ~24,000 motions here, about 0.55 s with or without
    # the compiled core (OMPL's callbacks dominate), so 0.5 s failed whenever the machine was busy
    res = plan(ROBOT, START, GOAL, scene=scene, planner=planner, rng=1, timeout=2.0)
    assert_really_free(ROBOT, res, scene)


def test_a_pose_goal_becomes_collision_free_ik_goals():
    robot = Robot.load("planar3")
    scene = Scene()
    scene.add_sphere("post", 0.3, SE3.Trans(0.0, 1.6, 0.0))
    goal_q = np.array([0.3, 0.4, -0.2])
    res = plan(robot, np.array([-1.5, 0.5, 0.2]), robot.fk(goal_q), scene=scene, rng=2, timeout=2.0)
    assert res.success, res.reason
    assert robot.fk(res.path[-1]).isclose(robot.fk(goal_q), atol=1e-6)


def test_failures_are_results_with_reasons():
    scene = Scene()
    scene.add_sphere("on_link1", 0.1, SE3.Trans(0.5, 0.0, 0.0))
    bad = plan(ROBOT, np.array([0.0, 0.0]), GOAL, scene=scene, rng=1)
    assert not bad.success and bad.reason.startswith("start in collision")
    assert "on_link1" in bad.reason and bad.path.shape == (0, 2) and bad.trajectory is None
    bad = plan(ROBOT, GOAL, np.array([0.0, 0.0]), scene=scene, rng=1)
    assert not bad.success and bad.reason.startswith("goal in collision")
    # link 1 boxed in on both sides: nothing can move joint 1, so no plan exists
    cage = Scene()
    cage.add_box("above", (0.8, 0.05, 0.5), SE3.Trans(0.6, 0.12, 0.0))
    cage.add_box("below", (0.8, 0.05, 0.5), SE3.Trans(0.6, -0.12, 0.0))
    q0 = np.array([0.0, 0.0])
    assert not ROBOT.in_collision(q0, scene=cage)
    res = plan(ROBOT, q0, np.array([1.5, 0.0]), scene=cage, rng=1, timeout=0.3)
    assert not res.success and res.reason.startswith("timeout")


def test_bad_requests_raise():
    with pytest.raises(InvalidInput, match="planner"):
        plan(ROBOT, START, GOAL, planner="astar")
    with pytest.raises(InvalidInput):
        plan(ROBOT, START, GOAL, timeout=0)
    with pytest.raises(InvalidInput):
        plan("robot", START, GOAL)
    with pytest.raises(InvalidInput):
        plan(ROBOT, START, "goal")
    assert "rrtconnect" in PLANNERS


def test_the_fallback_timing_follows_the_straight_segments_within_the_limits():
    """The re-timing used when a blend collides: rest at each waypoint, on the segments."""
    from armkit.planning.planner import _straight

    robot = Robot.load("planar3")
    path = np.array([[0.0, 0.0, 0.0], [1.0, -0.5, 0.2], [1.2, 0.4, -0.6]])
    v, a, j = np.array([1.0, 0.8, 2.0]), 3.0, 20.0
    traj = _straight(robot, path, v, a, j)
    Q = traj.q
    np.testing.assert_allclose(Q[0], path[0], atol=1e-12)
    np.testing.assert_allclose(Q[-1], path[-1], atol=1e-12)

    # every sample on one of the two segments (zero distance to the nearer segment)
    def dist(p, q0, q1):
        s = np.clip(np.dot(p - q0, q1 - q0) / np.dot(q1 - q0, q1 - q0), 0.0, 1.0)
        return np.linalg.norm(p - (q0 + s * (q1 - q0)))

    gaps = [min(dist(p, path[0], path[1]), dist(p, path[1], path[2])) for p in Q]
    assert max(gaps) < 1e-9
    # the middle waypoint is passed at rest (found on a 0.1 ms grid: within j/6 (50 µs)³)
    fine = traj.resample(1e-4)
    k = int(np.argmin(np.linalg.norm(fine.q - path[1], axis=1)))
    np.testing.assert_allclose(fine.q[k], path[1], atol=1e-9)
    np.testing.assert_allclose(fine.qd[k], 0.0, atol=1e-6)
    # limits, by finite differences of the sampled positions (independent of the polynomials)
    dt = traj.t[1] - traj.t[0]
    qd = np.diff(Q, axis=0) / dt
    qdd = np.diff(qd, axis=0) / dt
    assert np.all(np.abs(qd) <= v * (1 + 1e-6) + 1e-9)
    assert np.all(np.abs(qdd) <= a * (1 + 1e-2))


def _timed_plan(*args, **kwargs):
    import time

    plan(*args, **kwargs)  # warm: the scene's structures and the IK bank, built once
    t0 = time.perf_counter()
    res = plan(*args, **kwargs)
    return res, time.perf_counter() - t0


@pytest.mark.parametrize("timeout", [0.001, 0.02, 0.1])
def test_the_timeout_covers_the_goal_ik(timeout):
    """A pose goal inside a box: every IK solution collides, and the solves count against
    the budget (issue 24, item 5)."""
    robot = Robot.load("panda_mdh")
    q_goal = np.array([0.3, 0.4, 0.0, -1.8, 0.0, 1.9, 0.6])
    T_goal = robot.fk(q_goal)
    scene = Scene()
    scene.add_box("block", (0.3, 0.3, 0.3), T_goal)
    start = np.array([-1.5, 0.0, 0.0, -1.8, 0.0, 1.9, 0.6])
    assert not robot.in_collision(start, scene=scene)
    res, elapsed = _timed_plan(robot, start, T_goal, scene, rng=0, timeout=timeout)
    assert not res.success and res.reason.startswith(("timeout", "no valid goal"))
    assert elapsed <= timeout + 0.05
    assert res.planning_time <= elapsed


@pytest.mark.parametrize("timeout", [0.001, 0.05])
def test_the_timeout_covers_the_whole_search(timeout):
    """A goal no path reaches: the call, not only OMPL's search, ends at the budget."""
    cage = Scene()
    cage.add_box("above", (0.8, 0.05, 0.5), SE3.Trans(0.6, 0.12, 0.0))
    cage.add_box("below", (0.8, 0.05, 0.5), SE3.Trans(0.6, -0.12, 0.0))
    q0 = np.array([0.0, 0.0])
    res, elapsed = _timed_plan(ROBOT, q0, np.array([1.5, 0.0]), cage, rng=1, timeout=timeout)
    assert not res.success and res.reason.startswith("timeout")
    assert elapsed <= timeout + 0.05


def test_the_phases_are_the_parts_of_the_call_in_order():
    """The parts that ran, in order, each measured, together no longer than the whole call."""
    scene = obstacle_scene()
    t0 = time.perf_counter()
    res = plan(ROBOT, START, GOAL, scene=scene, rng=3, timeout=2.0)
    wall = time.perf_counter() - t0
    assert list(res.phases) == ["setup", "goals", "search", "shortcut", "timing"]
    assert all(t >= 0.0 for t in res.phases.values())
    assert sum(res.phases.values()) <= res.planning_time <= wall
    blocked = Scene()
    blocked.add_sphere("on the start", 0.3, SE3.Trans(*ROBOT.fk(START).translation))
    failed = plan(ROBOT, START, GOAL, scene=blocked, rng=3, timeout=2.0)
    assert not failed.success and list(failed.phases) == ["setup"]
    assert failed.phases["setup"] <= failed.planning_time
    raw = plan(ROBOT, START, GOAL, scene=scene, rng=3, timeout=2.0, simplify=False)
    assert list(raw.phases) == ["setup", "goals", "search", "timing"]
