"""Collision checking and planning benchmark (issue 13; first version, one scene).

Run: python benchmarks/planning.py [SEEDS]        (default: 5 seeds, 0 .. SEEDS-1)

Protocol (fixed; printed with the results):
  * Robot: Robot.load("panda") with its collision model (SRDF-pruned pairs).
  * Scene "wall": one box 0.05 x 1.0 x 0.8 m at (0.55, 0, 0.5) m, between the arm swung to
    q1 = -1.2 and to q1 = +1.2 (the other joints at the neutral configuration); the straight
    joint-space swing hits it.
  * Check rows: mean wall time of robot.in_collision(q) (self) and robot.in_collision(q, wall)
    over 2000 random configurations inside the limits (default_rng(0)); the sphere model's
    cost per configuration in batches of 1000 (its conservative pre-test, in_collision_batch's
    first stage).
  * Plan rows: armkit.planning.plan(..., rng=seed, timeout=10) with RRT-Connect and 1 cm motion
    resolution (no point of the robot moves more than 1 cm between two checked states) for each
    seed; wall time of the planner call (planning_time), checks, waypoints.
  * Baseline: plain OMPL (the same ompl wheel) as a user writes it from OMPL's Python tutorial:
    SimpleSetup on a RealVectorStateSpace, a state validity checker calling
    pinocchio.computeCollisions on the same GeometryModel and scene, OMPL's own discrete motion
    validator at setStateValidityCheckingResolution(0.005) (0.5 % of the space's extent:
    steps of 0.065 rad in joint space, up to about 6 cm at the hand -- coarser, so cheaper
    and less safe, than armkit's 1 cm bound in metres),
    RRT-Connect, simplifySolution. Same seeds through ompl.util.RNG.setSeed.
Targets (issue 13): mesh check <= 15 us, sphere model <= 2 us per configuration in batches of
1000, median plan <= 5 ms on this scene.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np
import pinocchio as pin

from armkit import SE3, Robot, Scene
from armkit.planning import plan


def wall_scene() -> Scene:
    s = Scene()
    s.add_box("wall", (0.05, 1.0, 0.8), SE3.Trans(0.55, 0.0, 0.5))
    return s


def endpoints(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    qa, qb = robot.neutral(), robot.neutral()
    qa[0], qb[0] = -1.2, 1.2
    return qa, qb


def mean_us(fn, items) -> float:
    t0 = time.perf_counter()
    for x in items:
        fn(x)
    return (time.perf_counter() - t0) / len(items) * 1e6


def check_rows(robot: Robot, scene: Scene) -> None:
    rng = np.random.default_rng(0)
    Q = rng.uniform(robot.qlim[0], robot.qlim[1], size=(2000, robot.nq))
    cm = robot.collision
    mean_us(lambda q: cm.in_collision(q, scene), Q[:200])  # warm-up, builds the scene cache
    self_us = mean_us(cm.in_collision, Q)
    wall_us = mean_us(lambda q: cm.in_collision(q, scene), Q)
    batches = Q.reshape(2, 1000, robot.nq)
    cm._sphere_candidates(batches[0], scene)
    t0 = time.perf_counter()
    for B in batches:
        cm._sphere_candidates(B, scene)
    sphere_us = (time.perf_counter() - t0) / Q.shape[0] * 1e6
    print(f"mesh check per configuration: self {self_us:.1f} us, with the wall {wall_us:.1f} us")
    print(f"sphere model: {sphere_us:.2f} us per configuration in batches of 1000")


def ompl_baseline(robot: Robot, scene: Scene, qa, qb, seed: int) -> tuple[bool, float, int]:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(seed + 1)
    n = robot.nq
    geom, gdata, _ = robot.collision._checker(scene)
    model, mdata = robot.model.model, robot.model.model.createData()
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(robot.qlim[0][i]))
        bounds.setHigh(i, float(robot.qlim[1][i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    count = [0]

    def valid(s) -> bool:
        count[0] += 1
        q = np.array([s[i] for i in range(n)])
        return not pin.computeCollisions(model, mdata, geom, gdata, q, True)

    ss.setStateValidityChecker(valid)
    ss.getSpaceInformation().setStateValidityCheckingResolution(0.005)
    start, goal = space.allocState(), space.allocState()
    for i in range(n):
        start[i], goal[i] = float(qa[i]), float(qb[i])
    ss.setStartAndGoalStates(start, goal)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    t0 = time.perf_counter()
    ss.solve(10.0)
    solved = bool(ss.haveExactSolutionPath())
    if solved:
        ss.simplifySolution()
    elapsed = time.perf_counter() - t0
    ss.clear()
    return solved, elapsed, count[0]


def main(seeds: int) -> None:
    print(__doc__.split("Protocol", 1)[1].split("Targets")[0].rstrip())
    robot = Robot.load("panda")
    scene = wall_scene()
    qa, qb = endpoints(robot)
    assert not robot.check_motion(qa, qb, scene).free, "the wall must block the straight swing"
    check_rows(robot, scene)
    ours, base = [], []
    for seed in range(seeds):
        r = plan(robot, qa, qb, scene, rng=seed, timeout=10.0)
        ours.append(r.planning_time)
        print(
            f"seed {seed}: armkit {r.success} {r.planning_time * 1e3:7.0f} ms, "
            f"{r.checks} checks, {len(r.path)} waypoints"
        )
        ok, t, n = ompl_baseline(robot, scene, qa, qb, seed)
        base.append(t)
        print(f"        plain OMPL {ok} {t * 1e3:7.0f} ms, {n} checks")
    mo, mb = statistics.median(ours), statistics.median(base)
    print(
        f"median plan: armkit {mo * 1e3:.0f} ms, plain OMPL {mb * 1e3:.0f} ms, ratio {mo / mb:.2f}"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
