"""Planning on the published MotionBenchMaker Panda problems: armkit and plain OMPL, one run.

Run: python benchmarks/planning.py [TIMEOUT] [LIMIT]
     (defaults: plan()'s own timeout, 1 s; every problem of each family)

Protocol (printed with the results):
  * Problems: benchmarks/published.py (problems 51-100 of the seven families, the hand-open
    Panda with its SRDF; the problems skipped are counted by reason).
  * armkit: plan(robot, start, goal, scene=scene, rng=index, timeout=TIMEOUT) as a user calls
    it, on a copy of the problem's scene that armkit has not seen (the skip checks built the
    original's structures). "whole": the wall time of the call (plan_result.planning_time is
    the same: validation, the start and goal checks, the scene's collision structures, search,
    shortcuts, timing);
    "search": the search and the shortcuts alone (phases "search" + "shortcut").
  * armkit, no SRDF: the same, on the same Panda URDF loaded without its SRDF (armkit's own
    allowed pairs: adjacent, always colliding, proven apart; armkit.collision.allowed).
  * armkit, holding a part: the same, with a 2 cm cube attached to the hand between the open
    fingers (scene.attach); problems where it collides at the start or goal are left out and
    counted. The ratios to armkit are over the problems both tried.
  * plain OMPL, problem by problem after armkit: as a user writes it from OMPL's Python
    tutorial: SimpleSetup on a RealVectorStateSpace, a validity checker calling
    pinocchio.computeCollisions on the same GeometryModel and scene (the pair loop), OMPL's
    discrete motion validator at setStateValidityCheckingResolution(0.005) (0.065 rad steps on
    the Panda), RRT-Connect, the same timeout, then simplifySolution; seed index + 1. It has no
    goal IK or timing, so its "whole" and "search" are both solve + simplify.
  * RoboPlan (benchmarks/roboplan_peer.py; `pip install -e ".[bench]"`, else its rows are
    left out), problem by problem after those: RRT-Connect and its path shortcutter, seeded
    by the index, the same timeout, at its default edge-check step (0.05 rad) and at 0.01
    rad. "whole": adding the obstacles to its scene, the search and the shortcuts; "search":
    the search and the shortcuts. It has no timing: its shortcut path is re-checked.
  * Re-check: every path, and armkit's trajectory (its samples joined by straight segments),
    is re-checked on the meshes with plain Pinocchio at 0.01 rad steps; a plan that touches an
    obstacle is counted in "through" against its planner.
  * Columns: solved / tried; median, mean and p95 [ms] of "whole" and of "search" over the
    problems tried (a failure counts at its time); through.
Targets (issue 26, whole plan() call): success >= 99.5 % of the usable problems, 0 through;
median <= 2 ms, mean <= 10 ms, every family's mean <= 40 ms; search and shortcut alone: median
<= 1 ms.
"""

from __future__ import annotations

import itertools
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).parent))
from published import in_collision, panda, problems
from roboplan_peer import RoboPlan, available

from armkit import SE3, Robot, Scene
from armkit._native import compiled
from armkit.planning import plan

#: Where the held part sits in the hand (between the open fingers, near the palm).
PART_IN_HAND = SE3.Trans(0.0, 0.0, 0.07)


def unsafe(robot: Robot, scene: Scene, Q: np.ndarray, step: float = 0.002) -> bool:
    """Any state in collision along the polyline Q, re-checked with plain Pinocchio."""
    geom, gdata, _ = robot.collision.checks(scene).geometry
    model = robot.model.model
    mdata = model.createData()
    for a, b in itertools.pairwise(Q):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for s in np.linspace(0.0, 1.0, n + 1):
            if pin.computeCollisions(model, mdata, geom, gdata, a + s * (b - a), True):
                return True
    return False


def ompl_baseline(robot: Robot, scene: Scene, qa, qb, seed: int, timeout: float) -> tuple:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(seed + 1)
    n = robot.nq
    geom, gdata, _ = robot.collision.checks(scene).geometry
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
    ss.solve(timeout)
    solved = bool(ss.haveExactSolutionPath())
    path = np.zeros((0, n))
    if solved:
        ss.simplifySolution()
        sol = ss.getSolutionPath()
        path = np.array(
            [[sol.getState(k)[i] for i in range(n)] for k in range(sol.getStateCount())]
        )
    elapsed = time.perf_counter() - t0
    ss.clear()
    return solved, elapsed, count[0], path


def run_armkit(robot: Robot, p, kwargs: dict) -> tuple:
    scene = Scene.from_dict(p.scene.to_dict())  # new to armkit, as a user's scene is
    t0 = time.perf_counter()
    res = plan(robot, p.start, p.goal, scene=scene, rng=p.index, **kwargs)
    whole = time.perf_counter() - t0
    search = res.phases.get("search", 0.0) + res.phases.get("shortcut", 0.0)
    through = res.success and (
        unsafe(robot, p.scene, res.path, 0.01) or unsafe(robot, p.scene, res.trajectory.q, 0.01)
    )
    return res.success, whole, search, through


def holding(robot: Robot, p) -> Scene | None:
    """p's scene with a 2 cm cube held between the open fingers (``scene.attach``), or None
    when it collides at the start or the goal."""
    s = Scene.from_dict(p.scene.to_dict())
    s.add_box("part", (0.02, 0.02, 0.02), SE3.identity())
    s.attach("part", "panda_hand", PART_IN_HAND)
    if in_collision(robot, s, p.start) or in_collision(robot, s, p.goal):
        return None
    return s


def run_holding(robot: Robot, p, kwargs: dict) -> tuple | None:
    """run_armkit on p holding the part, or None (the part collides at its start or goal)."""
    s = holding(robot, p)
    return None if s is None else run_armkit(robot, p._replace(scene=s), kwargs)


def run_ompl(robot: Robot, p, timeout: float) -> tuple:
    ok, elapsed, _, path = ompl_baseline(robot, p.scene, p.start, p.goal, p.index, timeout)
    return ok, elapsed, elapsed, ok and unsafe(robot, p.scene, path, 0.01)


def run_peer(peer: RoboPlan, robot: Robot, p, timeout: float) -> tuple:
    ok, whole, search, path = peer.plan(p, timeout)
    return ok, whole, search, ok and unsafe(robot, p.scene, path, 0.01)


def stats(t: list[float]) -> str:
    a = 1e3 * np.array(t)
    return f"{np.median(a):8.1f} {a.mean():8.1f} {np.percentile(a, 95):8.1f}"


def line(name: str, rows: list[tuple | None]) -> str:
    ok, whole, search, through = zip(*[r for r in rows if r is not None], strict=True)
    solved = f"{sum(ok)}/{len(ok)}"
    return f"{name:40s} {solved:>9s} {stats(whole)} {stats(search)} {sum(through):8d}"


def main() -> None:
    args = sys.argv[1:]
    kwargs = {"timeout": float(args[0])} if args else {}
    limit = int(args[1]) if len(args) > 1 else None
    timeout = kwargs.get("timeout", 1.0)
    print(__doc__.split("Protocol")[1].split("Targets")[0].rstrip())
    robot, no_srdf = panda(), panda()
    no_srdf.srdf_path = None  # the same URDF without its SRDF: armkit's own allowed pairs
    print(f"compiled kernels: {compiled()}; timeout {timeout:g} s")
    print(f"pairs checked: {len(robot.collision.pairs)} with the SRDF, "
          f"{len(no_srdf.collision.pairs)} without it ({no_srdf.collision.sampled})")  # fmt: skip
    runners = {
        "armkit": lambda p: run_armkit(robot, p, kwargs),
        "armkit, no SRDF": lambda p: run_armkit(no_srdf, p, kwargs),
        "armkit, holding a part": lambda p: run_holding(robot, p, kwargs),
        "plain OMPL": lambda p: run_ompl(robot, p, timeout),
    }
    if available():
        for name, step in (("RoboPlan", None), ("RoboPlan 0.01 rad", 0.01)):
            peer = RoboPlan(step)
            runners[name] = lambda p, peer=peer: run_peer(peer, robot, p, timeout)
    else:
        print('RoboPlan not installed (pip install -e ".[bench]"): its rows are left out')
    print(f"\n{'family / planner':40s} {'solved':>9s} {'whole: median':>14s} {'mean':>8s} "
          f"{'p95':>8s} {'search: median':>15s} {'mean':>8s} {'p95':>8s} {'through':>8s}")  # fmt: skip
    rows: dict = defaultdict(lambda: defaultdict(list))  # planner -> family -> rows
    skipped: Counter = Counter()
    for p in problems(robot, limit):
        if p.skip:
            skipped[(p.family, p.skip)] += 1
            continue
        for name, run in runners.items():
            rows[name][p.family].append(run(p))
    for family in rows["armkit"]:
        for name in runners:
            print(line(f"{family} {name}", rows[name][family]))
    print()
    for name in runners:
        print(line(f"all {name}", [r for f in rows[name].values() for r in f]))
    print("\nratios to armkit (whole call), on the problems both tried:")
    for name in ("armkit, no SRDF", "armkit, holding a part"):
        pairs = [
            (a[1], b[1])
            for f in rows[name]
            for a, b in zip(rows["armkit"][f], rows[name][f], strict=True)
            if b is not None
        ]
        base, other = (np.array(x) for x in zip(*pairs, strict=True))
        print(f"  {name}: {len(pairs)} problems, median {np.median(other) / np.median(base):.2f}x, "
              f"mean {other.mean() / base.mean():.2f}x")  # fmt: skip
    held_skips = sum(r is None for f in rows["armkit, holding a part"].values() for r in f)
    print(
        f"  holding a part: {held_skips} problems left out (the part collides at the start or goal)"
    )
    print(
        "\nskipped: "
        + ("; ".join(f"{f} {n} ({why})" for (f, why), n in sorted(skipped.items())) or "none")
    )


if __name__ == "__main__":
    main()
