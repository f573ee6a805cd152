"""Does armkit need its hand-written GJK? The same plans with it and with coal alone.

Run: python benchmarks/gjk.py [published|generated] [LIMIT]   (default: published, all problems)

Two Panda robots in one process, alternated problem by problem with the same seeds:
  * "GJK + coal": today's narrow phase. The pairs the spheres do not clear go to the
    hand-written GJK in native/spheres.cpp (on hulls, boxes, cylinders, the scene's primitives),
    which decides most; only the pairs it leaves go to coal on the meshes.
  * "coal only": every geometry marked as a shape the kernel's GJK does not model (kind 0), so
    every pair the spheres do not clear goes straight to coal on the meshes
    (coal on that pair, narrow.PairTests, from its default GJK guess) -- the path concave
    meshes already take.
Everything else (spheres, planner, shortcutting, timing) is the same. Each plan is a whole
plan() call; every path and trajectory is re-checked on the meshes at 0.01 rad.
"published": benchmarks/published.py's problems (as benchmarks/planning.py) (../shared/data); "generated":
benchmarks/mbm.py's seeded problems.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import armkit.collision.spheres as spheres
from armkit import Robot
from armkit.planning import plan

sys.path.insert(0, str(Path(__file__).parent))
from planning import unsafe
from published import OPEN, Problem, problems, skip_reason

_convex_shapes = spheres._convex_shapes


def coal_only(cm):
    """The kernel's shapes with every geometry left to coal (kind 0)."""
    shapes, verts, adj_start, adj = _convex_shapes(cm)
    shapes = shapes.copy()
    shapes[:, 0] = 0
    return shapes, verts, adj_start, adj


def robots():
    """(name, robot) pairs whose sphere kernels are built with and without the GJK shapes."""
    with_gjk = Robot.load("panda", locked_joints=OPEN)
    with_gjk.in_collision(with_gjk.neutral())  # builds its kernel model with the GJK shapes
    spheres._convex_shapes = coal_only
    try:
        without = Robot.load("panda", locked_joints=OPEN)
        without.in_collision(without.neutral())
    finally:
        spheres._convex_shapes = _convex_shapes
    return [("GJK + coal", with_gjk), ("coal only", without)]


def generated_problems(robot, limit):
    import mbm

    for family in mbm.FAMILIES:
        for p in mbm.problems(robot, family, limit or 30):
            skip = skip_reason(robot, p.scene, p.q_start, p.q_goal)
            yield Problem(family, p.index, p.q_start, p.q_goal, p.scene, skip)


def main() -> None:
    which = sys.argv[1] if len(sys.argv) > 1 else "published"
    limit = int(sys.argv[2]) if len(sys.argv) > 2 else None
    pair = robots()
    ref = pair[0][1]
    source = problems(ref, limit) if which == "published" else generated_problems(ref, limit)
    times = {name: [] for name, _ in pair}
    solved = {name: 0 for name, _ in pair}
    bad = {name: 0 for name, _ in pair}
    tried = skipped = 0
    families = []
    for family, index, qs, qg, scene, skip in source:
        if skip:
            skipped += 1
            continue
        tried += 1
        families.append(family)
        order = pair if tried % 2 else pair[::-1]  # alternate which runs first
        for name, robot in order:
            t0 = time.perf_counter()
            res = plan(robot, qs, qg, scene=scene, rng=int(index))
            times[name].append(time.perf_counter() - t0)
            if res.success:
                solved[name] += 1
                if unsafe(ref, scene, res.path, 0.01) or unsafe(ref, scene, res.trajectory.q, 0.01):
                    bad[name] += 1
    print(__doc__.split("Run:")[0].strip())
    print(f"\n{which} problems: {tried} tried, {skipped} skipped (as benchmarks/published.py)")
    print(
        f"{'narrow phase':14s} {'solved':>9s} {'median':>8s} {'mean':>8s} {'p95':>8s} {'through':>8s}   (ms, whole plan() call)"
    )
    for name, _ in pair:
        t = 1e3 * np.array(times[name])
        print(f"{name:14s} {f'{solved[name]}/{tried}':>9s} {np.median(t):8.1f} {t.mean():8.1f} "
              f"{np.percentile(t, 95):8.1f} {bad[name]:8d}")  # fmt: skip
    a, b = (np.array(times[n]) for n, _ in pair)
    fam = np.array(families)
    print(f"\n{'family':18s} {'GJK + coal':>11s} {'coal only':>10s}   (median ms)")
    for f in dict.fromkeys(families):
        m = fam == f
        print(f"{f:18s} {1e3 * np.median(a[m]):11.1f} {1e3 * np.median(b[m]):10.1f}")
    print(
        f"\ncoal only / GJK + coal, per problem: median ratio {np.median(b / a):.2f}, "
        f"total time ratio {b.sum() / a.sum():.2f}"
    )


if __name__ == "__main__":
    main()
