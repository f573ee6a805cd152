"""Planning on generated MotionBenchMaker-style problems, and the collision checks (issue 13).

The planning benchmark is benchmarks/planning.py, on the published problems; these seeded,
generated ones are extra cases.

Run: python benchmarks/generated.py [N] [FAMILY ...]   (default: 100 problems per family, all five)

Protocol (fixed; printed with the results):
  * Robot: Robot.load("panda") with its collision model (SRDF-pruned pairs).
  * Problems: benchmarks/mbm.py, MotionBenchMaker-style scene families (bookshelf, table_pick,
    table_under_pick, box, cage) generated with seeded randomness; problem k of a family is a
    function of (family, k); start at the ready configuration, a collision-free joint goal.
  * Check rows (on the first bookshelf scene): mean wall time of one mesh check (coal's
    broad phase and narrow phase on the meshes: the collision model's exact test) and of
    robot.in_collision(q) (the sphere broad phase first when the kernels are compiled)
    over 2000 random configurations inside the limits (default_rng(0)), self only and with
    the scene; the sphere model's cost per configuration in batches of 1000.
  * armkit: armkit.planning.plan(robot, start, goal, scene, rng=k, timeout=2.0), RRT-Connect,
    motion checks certified continuously at 1 cm resolution (armkit.collision.motion),
    planning_time: the whole call (since issue 24: validation, goal IK, the new scene's
    collision structures, search, shortcutting and timing; before it, search and
    shortcutting only).
  * Baseline, in the same run: plain OMPL (the same wheel) as a user writes it from OMPL's
    Python tutorial: SimpleSetup on a RealVectorStateSpace, a validity checker calling
    pinocchio.computeCollisions on the same GeometryModel and scene (pair loop),
    OMPL's discrete motion validator at setStateValidityCheckingResolution(0.005) (0.5 % of
    the space's extent: 0.065 rad steps, up to ~6 cm at the hand), RRT-Connect, timeout 2 s,
    simplifySolution; seed k through ompl.util.RNG.setSeed.
  * Re-check: every path edge (armkit's and the baseline's) and every consecutive pair of
    armkit's trajectory samples is re-checked with pinocchio.computeCollisions (not armkit's
    checker) at joint steps of at most 0.002 rad; plans with any state in collision count.
  * Columns: success %, median / mean / p95 planning time [ms] (failures count at their
    time), joint-space path length [rad], collision checks per plan.
Targets (issue 13): success >= 99.5 %, median <= 5 ms, mean <= 25 ms per plan; a mesh check
<= 15 us; the sphere model <= 2 us per configuration in batches of 1000.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from mbm import FAMILIES, problems
from planning import ompl_baseline, unsafe

from armkit import Robot, Scene
from armkit._native import compiled
from armkit.planning import plan

TIMEOUT = 2.0


def mean_us(fn, items) -> float:
    t0 = time.perf_counter()
    for x in items:
        fn(x)
    return (time.perf_counter() - t0) / len(items) * 1e6


def check_rows(robot: Robot, scene: Scene) -> None:
    rng = np.random.default_rng(0)
    Q = rng.uniform(robot.qlim[0], robot.qlim[1], size=(2000, robot.nq))
    cm = robot.collision
    mean_us(lambda q: cm.in_collision(q, scene=scene), Q[:200])  # warm-up, builds the scene cache
    self_us = mean_us(cm.in_collision, Q)
    scene_us = mean_us(lambda q: cm.in_collision(q, scene=scene), Q)
    # the meshes alone
    mesh_self, mesh_scene = cm.checks(None).hit_test(), cm.checks(scene).hit_test()
    mesh_self_us = mean_us(mesh_self, Q)
    mesh_scene_us = mean_us(mesh_scene, Q)
    batches = Q.reshape(2, 1000, robot.nq)
    cm.checks(scene).sphere_candidates(batches[0])
    t0 = time.perf_counter()
    for B in batches:
        cm.checks(scene).sphere_candidates(B)
    sphere_us = (time.perf_counter() - t0) / Q.shape[0] * 1e6
    print(f"compiled kernels: {compiled()}")
    print(
        f"mesh check per configuration: self {mesh_self_us:.1f} us, with the scene "
        f"{mesh_scene_us:.1f} us"
    )
    print(
        f"robot.in_collision (the sphere broad phase first, when compiled): self "
        f"{self_us:.1f} us, with the scene {scene_us:.1f} us"
    )
    print(f"sphere model: {sphere_us:.2f} us per configuration in batches of 1000")


def row(name: str, times, ok, lengths, checks) -> str:
    t = np.array(times) * 1e3
    return (
        f"{name:18s} {100 * np.mean(ok):7.1f} {np.median(t):8.1f} {t.mean():8.1f} "
        f"{np.percentile(t, 95):8.1f} {np.mean(lengths) if lengths else float('nan'):7.2f} "
        f"{np.mean(checks):8.0f}"
    )


def main(n: int, families: list[str]) -> None:
    print(__doc__.split("Protocol", 1)[1].split("Targets")[0].rstrip())
    robot = Robot.load("panda")
    check_rows(robot, problems(robot, "bookshelf", 1)[0].scene)
    header = f"{'family / planner':18s} {'succ %':>7s} {'median':>8s} {'mean':>8s} {'p95':>8s} "
    header += f"{'length':>7s} {'checks':>8s}"
    print(f"\n{n} problems per family, timeout {TIMEOUT} s; times in ms")
    print(header)
    every = {"armkit": [], "plain OMPL": []}
    unsafe_plans = {"armkit": 0, "plain OMPL": 0}
    walls = []
    for fam in families:
        res = {"armkit": ([], [], [], []), "plain OMPL": ([], [], [], [])}
        for p in problems(robot, fam, n):
            t0 = time.perf_counter()
            r = plan(robot, p.q_start, p.q_goal, scene=p.scene, rng=p.index, timeout=TIMEOUT)
            walls.append(time.perf_counter() - t0)
            b_ok, b_t, b_n, b_path = ompl_baseline(
                robot, p.scene, p.q_start, p.q_goal, p.index, TIMEOUT
            )
            runs = {
                "armkit": (r.planning_time, r.success, r.checks, r.path),
                "plain OMPL": (b_t, b_ok, b_n, b_path),
            }
            for name, (elapsed, ok, checks, path) in runs.items():
                t, oks, ln, ch = res[name]
                t.append(elapsed)
                oks.append(ok)
                ch.append(checks)
                if ok:
                    ln.append(float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
                    unsafe_plans[name] += unsafe(robot, p.scene, path)
            if r.success:
                unsafe_plans["armkit"] += unsafe(robot, p.scene, r.trajectory.q)
        for name, (t, ok, ln, ch) in res.items():
            print(row(fam[:9] + " " + name, t, ok, ln, ch))
            every[name].append((t, ok, ln, ch))
    print()
    for name, parts in every.items():
        t, ok, ln, ch = ([x for p in parts for x in p[i]] for i in range(4))
        print(row("all " + name, t, ok, ln, ch))
    w = np.array(walls) * 1e3
    print(
        f"armkit plan() wall time (also building each new scene's collision structures and "
        f"the timed, checked trajectory): median {np.median(w):.1f} ms, mean {w.mean():.1f} ms"
    )
    print(
        "plans with a state in collision on the independent re-check: "
        + ", ".join(f"{k} {v}" for k, v in unsafe_plans.items())
        + " (armkit: path or trajectory; plain OMPL: path)"
    )


if __name__ == "__main__":
    args = sys.argv[1:]
    count = int(args[0]) if args else 100
    main(count, args[1:] or list(FAMILIES))
