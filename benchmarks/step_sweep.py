"""The compiled RRT-Connect's settings, swept on the published MotionBenchMaker problems.

Run: python benchmarks/step_sweep.py [--seeds N] [STEP ...]
     STEP: fractions of the joint box's diagonal (default: 0.05 0.07 0.1 0.13)

plan() as a user calls it (timeout 1 s, rng = the problem's index, plus 1000 k for the k-th
of N seeds) on every usable problem of benchmarks/published.py, on a copy of its scene that
armkit has not seen, once per setting of armkit.planning.planner: first each step alone (the
trees in turn, no dynamic domain: RRT-Connect as OMPL runs it), then each step with balanced
trees, then with balanced trees and the dynamic domain (planner.DOMAIN; native/rrtconnect.h).
Prints per setting and seed: solved, the whole call's median / mean / p95, the search's
median / mean, the checks per plan and the worst family's mean [ms].
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from published import panda, problems

from armkit import Scene
from armkit.planning import plan, planner


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("steps", nargs="*", type=float, default=[0.05, 0.07, 0.1, 0.13])
    ap.add_argument("--seeds", type=int, default=1)
    args = ap.parse_args()
    robot = panda()
    tried = [p for p in problems(robot) if p.skip is None]
    plan(robot, tried[0].start, tried[0].goal, scene=tried[0].scene, rng=0)  # imports
    domain = planner.DOMAIN
    settings = [(s, (0.0, 0.0, 0.0), False) for s in args.steps]
    settings += [(s, (0.0, 0.0, 0.0), True) for s in args.steps]
    settings += [(s, domain, True) for s in args.steps]
    print(
        f"{len(tried)} problems; step as a fraction of the joint box's diagonal, domain "
        f"(radius, least radius as fractions of it, alpha)"
    )
    print(f"{'step':>5s} {'balance':>7s} {'domain':>20s} {'seed':>4s} {'solved':>8s} "
          f"{'whole: median':>14s} {'mean':>6s} {'p95':>6s} {'search: median':>15s} "
          f"{'mean':>6s} {'checks':>7s}  worst family (mean)")  # fmt: skip
    for step, dom, balance in settings:
        planner.STEP_FRACTION, planner.DOMAIN, planner.BALANCE = step, dom, balance
        for k in range(args.seeds):
            whole, search, checks, family, ok = [], [], [], {}, 0
            for p in tried:
                scene = Scene.from_dict(p.scene.to_dict())  # new to armkit
                res = plan(robot, p.start, p.goal, scene=scene, rng=p.index + 1000 * k, timeout=1.0)
                ok += res.success
                whole.append(res.planning_time)
                search.append(res.phases.get("search", 0.0))
                checks.append(res.checks)
                family.setdefault(p.family, []).append(1e3 * res.planning_time)
            w, s = (1e3 * np.array(x) for x in (whole, search))
            worst = max(family, key=lambda f: np.mean(family[f]))
            print(f"{step:5.3f} {balance!s:>7s} {dom!s:>20s} {k:4d} {ok:>4d}/{len(tried):<3d} "
                  f"{np.median(w):14.1f} {w.mean():6.1f} {np.percentile(w, 95):6.1f} "
                  f"{np.median(s):15.1f} {s.mean():6.1f} {np.mean(checks):7.0f}  "
                  f"{worst} ({np.mean(family[worst]):.1f})", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
