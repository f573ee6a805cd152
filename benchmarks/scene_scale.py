"""Scene size: time and memory to build a scene's collision structures (issue 24, item 6).

Run: python benchmarks/scene_scale.py [N ...] [--robot NAME] [--baseline-all]
     (default: 1000 2000 4000 boxes, the Puma560)

Protocol (printed with the results):
  * The Puma560 (bundled DH robot, its generated collision geometry: 5 geometries) or
    --robot (e.g. panda: example-robot-data meshes, its SRDF); a scene of N boxes
    of 5 cm at uniform positions in a 6 m cube above the robot (default_rng(0)).
  * Each N runs in a fresh process: the robot's own structures are built first
    (robot.in_collision at the neutral configuration, with a one-box scene: imports, the
    sphere model), then the first robot.in_collision(q, scene) builds the scene's
    structures; its wall time and the rise of the process's peak resident memory
    (ru_maxrss) are reported, and the mean of 1,000 further in_collision calls.
  * Baseline, in the same run: the same build with the whole scene in one Pinocchio
    GeometryModel (armkit.collision.model.BLOCK set above N), as before issue 24; only
    up to 2,000 boxes unless --baseline-all (4,000 took 110 s and 1.3 GB).
  * Target: 4,000 boxes within 6x the time and the memory of 1,000.
"""

from __future__ import annotations

import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
from armkit import SE3, Robot, Scene
import armkit.collision.model as M
n, one_model, name = int(sys.argv[1]), sys.argv[2] == "1", sys.argv[3]
if one_model:
    M.BLOCK = 10**9
robot = Robot.load(name)
warm = Scene(); warm.add_box("w", (0.05, 0.05, 0.05), SE3.Trans(0, 0, 5))
q = robot.neutral()
robot.in_collision(q, warm)
s = Scene()
rng = np.random.default_rng(0)
for i in range(n):
    s.add_box(f"b{i}", (0.05, 0.05, 0.05), SE3.Trans(*(rng.uniform(-3, 3, 3) + [0, 0, 5])))
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter(); robot.in_collision(q, s); build = time.perf_counter() - t0
rss = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) / 1024
Q = np.array([robot.random_q(rng) for _ in range(1000)])
t0 = time.perf_counter()
for x in Q:
    robot.in_collision(x, s)
query = (time.perf_counter() - t0) / len(Q)
print(json.dumps({"build": build, "rss": rss, "query": query}))
"""


def run(n: int, one_model: bool, robot: str) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, str(n), "1" if one_model else "0", robot],
                         capture_output=True, text=True, check=True)  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    argv = sys.argv[1:]
    robot = argv[argv.index("--robot") + 1] if "--robot" in argv else "puma560"
    if "--robot" in argv:
        del argv[argv.index("--robot") : argv.index("--robot") + 2]
    args = [a for a in argv if not a.startswith("--")]
    sizes = [int(a) for a in args] or [1000, 2000, 4000]
    all_baselines = "--baseline-all" in sys.argv
    print(__doc__.split("Protocol")[0].strip())
    print(f"robot: {robot}")
    print(f"\n{'boxes':>6} {'build [s]':>10} {'memory [MB]':>12} {'query [us]':>11}   "
          f"{'one model: build [s]':>20} {'memory [MB]':>12}")  # fmt: skip
    rows = {}
    for n in sizes:
        r = run(n, False, robot)
        base = run(n, True, robot) if n <= 2000 or all_baselines else None
        rows[n] = r
        b = f"{base['build']:20.3f} {base['rss']:12.0f}" if base else f"{'-':>20} {'-':>12}"
        print(f"{n:6d} {r['build']:10.3f} {r['rss']:12.0f} {1e6 * r['query']:11.1f}   {b}")
    if 1000 in rows and 4000 in rows:
        t, m = rows[4000]["build"] / rows[1000]["build"], rows[4000]["rss"] / rows[1000]["rss"]
        print(f"\n4,000 / 1,000 boxes: {t:.2f}x the time, {m:.2f}x the memory (target <= 6x)")


if __name__ == "__main__":
    main()
