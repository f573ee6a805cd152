"""Planning with and without armkit's compiled core, on the published problems.

Run: python benchmarks/core_planning.py [LIMIT]            (with the core)
     ARMKIT_NO_NATIVE=1 python benchmarks/core_planning.py [LIMIT]   (armkit's Python paths)

The first LIMIT (default 6) problems of each family of benchmarks/published.py that are
usable, plan(robot, start, goal, scene=scene, rng=index, timeout=10.0) on a copy of the scene
that armkit has not seen (as benchmarks/planning.py), each whole call timed; prints the
kernels in use, solved, median and mean [ms]. Run once each way, in two processes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from published import panda, problems

from armkit import Scene
from armkit._native import compiled
from armkit.planning import plan


def main() -> None:
    limit = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    robot = panda()
    times, ok = [], 0
    for p in problems(robot, limit):
        if p.skip:
            continue
        scene = Scene.from_dict(p.scene.to_dict())  # new to armkit, as a user's scene is
        res = plan(robot, p.start, p.goal, scene=scene, rng=p.index, timeout=10.0)
        ok += res.success
        times.append(res.planning_time)
    t = 1e3 * np.array(times)
    print(f"kernels {compiled()}: {ok}/{len(t)} solved, median {np.median(t):.1f} ms, "
          f"mean {t.mean():.1f} ms")  # fmt: skip


if __name__ == "__main__":
    main()
