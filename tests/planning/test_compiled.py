"""The compiled RRT-Connect and shortcuts (native/rrtconnect.h, native/shortcut.h).

Its paths are re-checked independently: every edge sampled at 0.002 rad steps with plain
Pinocchio on the meshes (pinocchio.computeCollisions, the pair loop), none of armkit's checks.
"""

import numpy as np
import pytest

from armkit import SE3, Robot, Scene
from armkit._native import kernel
from armkit.collision.motion import segment
from armkit.planning import compiled, plan, planner, shortcut
from tests.helpers import collides_along

pytestmark = pytest.mark.skipif(
    kernel("spheres") is None,
    reason="the compiled core is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


def walls() -> Scene:
    s = Scene()
    s.add_box("wall", (0.1, 0.8, 0.6), SE3.Trans(0.55, 0.0, 0.3))
    s.add_cylinder("post", 0.06, 0.8, SE3.Trans(-0.4, 0.4, 0.4))
    return s


def touches(robot: Robot, scene: Scene, Q: np.ndarray, step: float = 0.002) -> bool:
    """Any state in collision along the polyline Q, on the meshes with plain Pinocchio."""
    return collides_along(robot, scene, Q, step)


def free_pair(robot: Robot, scene: Scene, rng: np.random.Generator) -> tuple:
    """A start and a goal, both free on the meshes, the straight segment between them not."""
    checks = robot.collision.checks(scene)
    while True:
        a, b = robot.random_q(rng), robot.random_q(rng)
        if checks.free(a) and checks.free(b) and touches(robot, scene, np.array([a, b]), 0.02):
            return a, b


#: The planner's settings (the step, dynamic domain and balanced trees), and RRT-Connect as
#: OMPL runs it (half the step, the trees in turn, no domain).
PLANNER = (None, None, None)
PLAIN = (0.05, (0.0, 0.0, 0.0), False)


def search(robot, scene, a, goals, seed, seconds=2.0, settings=PLANNER):
    fraction, domain, balance = settings
    box = planner._box(robot)
    diagonal = float(np.linalg.norm(box[1] - box[0]))
    step = (fraction or planner.STEP_FRACTION) * diagonal
    radius, least, alpha = domain or planner.DOMAIN
    checks = robot.collision.checks(scene)
    found = compiled.rrtconnect(
        checks, a, goals, box, step, seed, seconds, 0.01,
        domain=(radius * diagonal, least * diagonal, alpha),
        balance=planner.BALANCE if balance is None else balance,
    )  # fmt: skip
    return found, step


@pytest.mark.parametrize("settings", [PLANNER, PLAIN], ids=["planner", "plain"])
@pytest.mark.parametrize("name", ["kr5", "puma560"])
def test_its_paths_join_start_and_goal_by_free_edges_no_longer_than_the_step(name, settings):
    robot, scene = Robot.load(name), walls()
    rng = np.random.default_rng(2612)
    solved_count = 0
    for k in range(6):
        a, b = free_pair(robot, scene, rng)
        (path, checks, solved), step = search(
            robot, scene, a, [b], seed=k + 1, seconds=0.5, settings=settings
        )
        assert checks > 0
        if not solved:  # some pairs are not joined in this scene (OMPL fails on them too)
            assert path.shape == (0, robot.nq)
            continue
        solved_count += 1
        np.testing.assert_array_equal(path[0], a)
        np.testing.assert_array_equal(path[-1], b)
        assert np.all(np.linalg.norm(np.diff(path, axis=0), axis=1) <= step * (1 + 1e-12))
        assert all(robot.within_limits(q) for q in path)
        assert not touches(robot, scene, path)
    assert solved_count >= 4


def test_equal_seeds_give_equal_paths_and_other_seeds_others():
    robot, scene = Robot.load("kr5"), walls()
    a, b = free_pair(robot, scene, np.random.default_rng(7))
    first, _ = search(robot, scene, a, [b], seed=11)
    again, _ = search(robot, scene, a, [b], seed=11)
    np.testing.assert_array_equal(first[0], again[0])
    assert first[1] == again[1]
    others = [search(robot, scene, a, [b], seed=s)[0][0] for s in (12, 13, 14)]
    assert any(len(p) != len(first[0]) or not np.array_equal(p, first[0]) for p in others)


def test_the_dynamic_domain_and_balanced_trees_repeat_for_a_seed():
    robot, scene = Robot.load("kr5"), walls()
    a, b = free_pair(robot, scene, np.random.default_rng(8))
    for settings in [(0.1, (0.25, 0.077, 1e-4), False), (0.1, (0.0, 0.0, 0.0), True)]:
        first, _ = search(robot, scene, a, [b], seed=21, settings=settings)
        again, _ = search(robot, scene, a, [b], seed=21, settings=settings)
        np.testing.assert_array_equal(first[0], again[0])
        assert first[1] == again[1]


@pytest.mark.parametrize(
    "domain", [(-1.0, 0.5, 1e-4), (2.0, -0.5, 1e-4), (2.0, 0.5, -1e-4), (2.0, 0.5, 1.0)]
)
def test_the_kernel_refuses_a_dynamic_domain_out_of_range(domain):
    robot, scene = Robot.load("kr5"), walls()
    a, b = free_pair(robot, scene, np.random.default_rng(9))
    checks = robot.collision.checks(scene)
    with pytest.raises(ValueError, match="alpha < 1"):
        compiled.rrtconnect(
            checks, a, [b], planner._box(robot), 0.5, 1, 1.0, 0.01, domain=domain, balance=True
        )


def test_any_of_several_goals_ends_the_path():
    robot, scene = Robot.load("puma560"), walls()
    rng = np.random.default_rng(3)
    a, b = free_pair(robot, scene, rng)
    _, c = free_pair(robot, scene, rng)
    (path, _, solved), _ = search(robot, scene, a, [b, c], seed=5)
    assert solved
    assert any(np.array_equal(path[-1], g) for g in (b, c))
    assert not touches(robot, scene, path)


def test_no_time_no_search():
    robot, scene = Robot.load("kr5"), walls()
    a, b = free_pair(robot, scene, np.random.default_rng(4))
    (path, _, solved), _ = search(robot, scene, a, [b], seed=1, seconds=0.0)
    assert not solved and path.shape == (0, robot.nq)


def test_the_kernel_refuses_ends_in_collision_and_goals_that_do_not_fit():
    robot, scene = Robot.load("kr5"), walls()
    checks = robot.collision.checks(scene)
    rng = np.random.default_rng(5)
    hit = next(q for q in (robot.random_q(rng) for _ in range(1000)) if not checks.free(q))
    a, b = free_pair(robot, scene, rng)
    with pytest.raises(ValueError, match="goal is in collision"):
        search(robot, scene, a, [hit], seed=1)
    with pytest.raises(ValueError, match="start is in collision"):
        search(robot, scene, hit, [b], seed=1)
    with pytest.raises(ValueError, match="goals must be"):
        search(robot, scene, a, [b[:-1]], seed=1)


def test_plan_searches_with_it_holding_parts_too(monkeypatch):
    robot = Robot.load("puma560")
    held = walls()
    held.add_box("part", (0.04, 0.04, 0.1), SE3.Trans(0.0, 0.0, 0.0))
    held.attach("part", "tool", SE3.Trans(0.0, 0.0, 0.3))  # clear of the wrist's hub
    rng = np.random.default_rng(6)

    def no_ompl(*args, **kwargs):
        raise AssertionError("OMPL was called")

    for scene in (walls(), held):
        a, b = free_pair(robot, scene, rng)
        with monkeypatch.context() as m:
            m.setattr(planner, "_solve", no_ompl)
            res = plan(robot, a, b, scene=scene, rng=3, timeout=5.0)
        assert res.success and not touches(robot, scene, res.path)
        assert not touches(robot, scene, res.trajectory.q)


def planned_path(robot, scene, seed):
    a, b = free_pair(robot, scene, np.random.default_rng(seed))
    (path, _, solved), _ = search(robot, scene, a, [b], seed=seed)
    assert solved and len(path) > 3
    return path


def length(path):
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_compiled_string_pulling_keeps_the_waypoints_the_python_one_keeps(seed):
    robot, scene = Robot.load("kr5"), walls()
    checks = robot.collision.checks(scene)
    path = planned_path(robot, scene, seed)

    def free(a, b):
        return segment(checks, a, b, 0.01, ends=False, pairs=False).free

    fast, count = compiled.shortcut(checks, path, 7, 0, 10.0, 0.01)
    np.testing.assert_array_equal(fast, shortcut.greedy(path, free))
    assert count > 0


def test_compiled_shortcuts_shorten_by_free_edges_and_repeat_for_a_seed():
    robot, scene = Robot.load("puma560"), walls()
    checks = robot.collision.checks(scene)
    for seed in (4, 5):
        path = planned_path(robot, scene, seed)
        pulled, _ = compiled.shortcut(checks, path, 1, 0, 10.0, 0.01)
        out, _ = compiled.shortcut(checks, path, 9, 40, 10.0, 0.01)
        again, _ = compiled.shortcut(checks, path, 9, 40, 10.0, 0.01)
        np.testing.assert_array_equal(out, again)
        np.testing.assert_array_equal(out[[0, -1]], path[[0, -1]])
        assert length(out) <= length(pulled) + 1e-12 <= length(path) + 2e-12
        assert not touches(robot, scene, out)


def test_compiled_shortcuts_past_their_time_keep_the_path():
    robot, scene = Robot.load("kr5"), walls()
    path = planned_path(robot, scene, 6)
    out, count = compiled.shortcut(robot.collision.checks(scene), path, 1, 10, 0.0, 0.01)
    np.testing.assert_array_equal(out, path)
    assert count == 0
