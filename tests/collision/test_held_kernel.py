"""Held parts in the compiled sphere kernel (armkit.collision.held).

The references: coal's broad phase on the meshes with the parts (``Checks.hit_test``), the
Python motion check without the kernel, and the pair names of the scene checker.
"""

import numpy as np
import pytest

from armkit import SE3, Robot, Scene
from armkit._native import kernel
from armkit.collision.motion import _tests, segment
from tests.helpers import motion_fields

pytestmark = pytest.mark.skipif(
    kernel("spheres") is None,
    reason="the compiled sphere check is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


def holding(tool: str) -> Scene:
    s = Scene()
    s.add_box("wall", (0.1, 0.8, 0.6), SE3.Trans(0.55, 0.0, 0.3))
    s.add_cylinder("post", 0.05, 0.8, SE3.Trans(-0.4, 0.4, 0.4))
    s.add_box("bar", (0.04, 0.04, 0.3), SE3.Trans(0, 0, 0))
    s.attach("bar", tool, SE3.Trans(0.0, 0.0, 0.12))
    s.add_sphere("ball", 0.04, SE3.Trans(0, 0, 0))
    s.attach("ball", tool, SE3.Trans(0.0, 0.08, 0.05))
    return s


ROBOTS = [("kr5", "tool"), pytest.param("panda", "panda_hand", marks=pytest.mark.erd)]


@pytest.mark.parametrize(("name", "tool"), ROBOTS)
def test_the_kernel_models_the_parts_and_agrees_with_the_meshes(name, tool):
    robot = Robot.load(name)
    s = holding(tool)
    checks = robot.collision.checks(s)
    assert checks.sphere_checker is not None and checks.pair_tests is not None
    rng = np.random.default_rng(31)
    Q = np.array([robot.random_q(rng) for _ in range(1500)])
    fast = robot.collision.in_collision_batch(Q, scene=s)
    hit = checks.hit_test()
    np.testing.assert_array_equal(fast, [hit(q) for q in Q])
    assert 0 < fast.sum() < len(Q)
    # the parts count: some configurations collide only through them
    alone = Scene()
    alone.add_box("wall", (0.1, 0.8, 0.6), SE3.Trans(0.55, 0.0, 0.3))
    alone.add_cylinder("post", 0.05, 0.8, SE3.Trans(-0.4, 0.4, 0.4))
    assert (fast & ~robot.collision.in_collision_batch(Q, scene=alone)).any()


def test_each_kernel_code_names_the_same_pair_as_the_scene_checker():
    robot = Robot.load("kr5")
    s = holding("tool")
    checks = robot.collision.checks(s)
    entry = checks._entry
    _, code_map = checks._held_kernel
    arrays = checks.cm.spheres.kernel_arrays()
    links = [*robot.collision.geometry_links, "bar", "ball"]  # the kernel's geometries
    G, free = len(links), ["wall", "post"]
    from armkit.collision.held import packed

    gpairs = packed(arrays, entry.held, entry.n_free)[0][6]
    expected = [frozenset((links[a], links[b])) for a, b in gpairs]
    expected += [frozenset((free[o], links[g])) for o in range(len(free)) for g in range(G)]
    assert len(code_map) == len(entry.names) == len(expected)
    assert sorted(code_map.tolist()) == list(range(len(entry.names)))
    for code, pair in enumerate(expected):
        assert frozenset(entry.names[code_map[code]]) == pair


@pytest.mark.parametrize(("name", "tool"), ROBOTS)
def test_motion_checks_with_parts_equal_the_broad_phase_ones(name, tool, monkeypatch):
    """The compiled bisection with the parts in the kernel = the Python one on the meshes."""
    robot, plain = Robot.load(name), Robot.load(name)
    s = holding(tool)
    checks = robot.collision.checks(s)
    monkeypatch.setattr(plain.collision.checks(s), "pair_tests", None)  # no kernel there
    assert _tests(checks, 0.01).native is not None
    assert _tests(plain.collision.checks(s), 0.01).native is None
    rng = np.random.default_rng(32)
    verdicts = set()
    for _ in range(30):
        a = robot.random_q(rng)
        b = a + rng.uniform(0.05, 0.6) * (robot.random_q(rng) - a)
        fast = segment(checks, a, b, 0.01)
        slow = segment(plain.collision.checks(s), a, b, 0.01)
        assert motion_fields(fast) == motion_fields(slow)
        verdicts.add(fast.free)
    assert verdicts == {True, False}


def test_the_same_parts_held_in_another_scene_reuse_their_arrays_and_check_alike():
    """The kernel arrays and reach are kept per parts held; a scene with other free objects
    holding the same parts uses them and gives the meshes' verdicts; other parts do not."""
    robot = Robot.load("kr5")
    first = holding("tool")
    checks = robot.collision.checks(first)
    checks.free(robot.neutral())
    assert checks.reach is not None
    cache = robot.collision.cache
    assert len(cache["held.arrays"]) == 1 and len(cache["held.reach"]) == 1
    moved = holding("tool")
    moved.remove("post")
    moved.add_box("shelf", (0.5, 0.3, 0.02), SE3.Trans(0.3, -0.4, 0.5))
    checks = robot.collision.checks(moved)
    assert checks.sphere_checker is not None and checks.reach is not None
    assert len(cache["held.arrays"]) == 1 and len(cache["held.reach"]) == 1  # reused
    fresh = Robot.load("kr5").collision.checks(moved)  # built from nothing
    np.testing.assert_array_equal(checks.reach, fresh.reach)
    rng = np.random.default_rng(33)
    Q = np.array([robot.random_q(rng) for _ in range(800)])
    fast = robot.collision.in_collision_batch(Q, scene=moved)
    np.testing.assert_array_equal(fast, [fresh.hit_test()(q) for q in Q])
    assert 0 < fast.sum() < len(Q)
    other = holding("tool")
    other.remove("ball")  # other parts held: their own arrays
    robot.collision.checks(other).free(robot.neutral())
    assert len(cache["held.arrays"]) == 2
