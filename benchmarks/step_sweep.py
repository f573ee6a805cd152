"""The compiled RRT-Connect's extension step, swept on the published MotionBenchMaker problems.

Run: python benchmarks/step_sweep.py [FRACTION ...]
     (default: 0.025 0.035 0.05 0.07 0.1, as fractions of the joint box's diagonal)

plan() as a user calls it (timeout 1 s, rng = the problem's index) on every usable problem of
benchmarks/published.py, once per step, with armkit.planning.planner.STEP_FRACTION set to
each value; the scenes' collision structures are built before the first step, so each run
times the same work. Prints per step: solved, the whole call's median / mean / p95, and the
search and shortcut phases' medians and means [ms].
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from published import panda, problems

from armkit.planning import plan, planner


def main() -> None:
    fractions = [float(a) for a in sys.argv[1:]] or [0.025, 0.035, 0.05, 0.07, 0.1]
    robot = panda()
    tried = [p for p in problems(robot) if p.skip is None]
    for p in tried:  # each scene's collision structures, before any run
        robot.collision.checks(p.scene)
    plan(robot, tried[0].start, tried[0].goal, scene=tried[0].scene, rng=0)  # imports
    print(f"{len(tried)} problems; step as a fraction of the joint box's diagonal")
    print(f"{'step':>6s} {'solved':>8s} {'whole: median':>14s} {'mean':>7s} {'p95':>7s} "
          f"{'search: median':>15s} {'mean':>7s} {'shortcut: median':>17s} {'mean':>7s}")  # fmt: skip
    for fraction in fractions:
        planner.STEP_FRACTION = fraction
        whole, search, short, ok = [], [], [], 0
        for p in tried:
            res = plan(robot, p.start, p.goal, scene=p.scene, rng=p.index, timeout=1.0)
            ok += res.success
            whole.append(res.planning_time)
            search.append(res.phases.get("search", 0.0))
            short.append(res.phases.get("shortcut", 0.0))
        w, s, c = (1e3 * np.array(x) for x in (whole, search, short))
        print(f"{fraction:6.3f} {ok:>4d}/{len(tried):<3d} {np.median(w):14.1f} {w.mean():7.1f} "
              f"{np.percentile(w, 95):7.1f} {np.median(s):15.1f} {s.mean():7.1f} "
              f"{np.median(c):17.1f} {c.mean():7.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
