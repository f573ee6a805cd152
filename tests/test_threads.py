"""One Robot shared by several threads gives the answers it gives serially (issue 24, item 1).

The calls mix every query that touches shared scratch (Pinocchio's Data, the collision
model's GeometryData and broad-phase managers, the sphere kernel's workspace, the IK
problem's buffers, OMPL's global seed): FK, Jacobians, IK from a seed, collision checks of
states and of motions, and seeded plans. The switch interval is cut to a microsecond so the
threads interleave inside calls, where a shared buffer shows.
"""

import sys
import threading

import numpy as np
import pytest

from armkit import SE3, Robot, Scene

N_THREADS = 4
N_CALLS = 5000


def _scene():
    scene = Scene()
    scene.add_box("crate", (0.5, 0.5, 0.6), SE3.Trans(0.5, 0.3, 0.1))
    scene.add_box("wall", (0.05, 1.0, 1.0), SE3.Trans(-0.6, 0.0, 0.4))
    scene.add_sphere("ball", 0.12, SE3.Trans(0.2, -0.45, 0.45))
    return scene


def _calls(robot, scene, n, seed=0):
    """``n`` (name, args) calls, seeded: mostly cheap queries, some motions and plans."""
    gen = np.random.default_rng(seed)
    Q = np.array([robot.random_q(gen) for _ in range(n + 1)])
    free = Q[~robot.in_collision_batch(Q, scene=scene)]
    targets = robot.fk_batch(np.array([robot.random_q(gen) for _ in range(n)]))
    kinds = gen.choice(
        ["fk", "jacobian", "ik", "in_collision", "in_collision_batch", "check_motion", "plan"],
        size=n,
        p=[0.25, 0.2, 0.2, 0.2, 0.05, 0.094, 0.006],
    )
    calls = []
    for k, kind in enumerate(kinds):
        if kind in ("fk", "jacobian", "in_collision"):
            calls.append((kind, (Q[k],)))
        elif kind == "in_collision_batch":
            calls.append((kind, (Q[k : k + 16],)))
        elif kind == "ik":
            calls.append((kind, (SE3(targets[k]), Q[k], int(k))))
        elif kind == "check_motion":
            calls.append((kind, (Q[k], Q[k + 1])))
        else:
            a, b = gen.choice(len(free), 2, replace=False)
            calls.append((kind, (free[a], free[b], int(k))))
    return calls


def _run(robot, scene, call):
    kind, args = call
    if kind == "fk":
        return robot.fk(args[0]).as_matrix()
    if kind == "jacobian":
        return robot.jacobian(args[0])
    if kind == "ik":
        res = robot.ik(args[0], args[1], rng=args[2], max_restarts=3, timeout=None)  # no clock
        return (res.success, res.q, res.iterations)
    if kind == "in_collision":
        return robot.in_collision(args[0], scene=scene)
    if kind == "in_collision_batch":
        return robot.in_collision_batch(args[0], scene=scene)
    if kind == "check_motion":
        m = robot.check_motion(args[0], args[1], scene=scene)
        return (m.free, m.states)
    from armkit.planning import plan

    res = plan(robot, args[0], args[1], scene=scene, rng=args[2], timeout=5.0)
    return (res.success, res.path)


def _same(a, b):
    if isinstance(a, tuple):
        return isinstance(b, tuple) and len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    return a == b


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "n_calls"),
    [("puma560", N_CALLS), ("panda_mdh", N_CALLS // 5)],  # closed-form IK; iterated IK
)
def test_one_robot_many_threads_matches_serial(name, n_calls):
    robot = Robot.load(name)
    scene = _scene()
    calls = _calls(robot, scene, n_calls)
    expected = [_run(robot, scene, c) for c in calls]
    assert sum(e is True for e in expected) > n_calls // 50  # colliding states in the mix

    mismatches = [0] * N_THREADS
    errors: list = []

    def worker(t):
        order = np.random.default_rng(100 + t).permutation(len(calls))  # each its own order
        try:
            for i in order:
                if not _same(_run(robot, scene, calls[i]), expected[i]):
                    mismatches[t] += 1
        except Exception as e:  # reported below, with the thread
            errors.append((t, repr(e)))

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        threads = [threading.Thread(target=worker, args=(t,)) for t in range(N_THREADS)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    finally:
        sys.setswitchinterval(interval)
    assert not errors
    assert mismatches == [0] * N_THREADS
