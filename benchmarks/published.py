"""Planning on the published MotionBenchMaker Panda problems (../shared/data/mbm_panda_dev.json.gz).

Run: python benchmarks/published.py [TIMEOUT]        (default: plan()'s own timeout, 1 s)

Protocol (printed with the results; the data's README says how the set meets armkit's Panda):
  * example-robot-data's Panda, hand open (both fingers locked at 0.04 m), its SRDF.
  * Problems 51-100 of each of the seven families; each problem's obstacles become a Scene
    (boxes by half extents, cylinders, spheres; xyzw quaternions), its first goal the goal.
  * Skipped, and counted: problems not marked valid, a start or goal outside the joint
    limits, and a start or goal in collision on the meshes (pinocchio.computeCollisions,
    the pair loop), as the README asks.
  * armkit: plan(robot, start, goal, scene, rng=index) as a user calls it; the time is the
    wall time of the whole call (plan_result.planning_time is the same since issue 24).
  * Re-check: every path and every trajectory (its samples joined by straight segments) is
    re-checked on the meshes with plain Pinocchio at 0.01 rad steps (benchmarks/planning.py's
    unsafe); one that touches an obstacle is counted against armkit.
"""

from __future__ import annotations

import gzip
import json
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from armkit import SE3, SO3, Robot, Scene
from armkit.planning import plan

sys.path.insert(0, str(Path(__file__).parent))
from planning import unsafe

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "mbm_panda_dev.json.gz"
OPEN = {"panda_finger_joint1": 0.04, "panda_finger_joint2": 0.04}


def pose(o: dict) -> SE3:
    R = SO3.from_quaternion_xyzw(o.get("orientation_quat_xyzw", [0, 0, 0, 1]), normalize=True)
    return SE3.from_rotation_translation(R, o["position"])


def scene_of(p: dict) -> Scene:
    s = Scene()
    for o in p.get("box", []):
        s.add_box(o["name"], 2.0 * np.asarray(o["half_extents"]), pose(o))
    for o in p.get("cylinder", []):
        s.add_cylinder(o["name"], o["radius"], o["length"], pose(o))
    for o in p.get("sphere", []):
        s.add_sphere(o["name"], o["radius"], SE3.Trans(*o["position"]))
    return s


def in_collision(robot: Robot, scene: Scene, q: np.ndarray) -> bool:
    geom, gdata, _ = robot.collision.checks(scene).geometry
    model = robot.model.model
    return bool(pin.computeCollisions(model, model.createData(), geom, gdata, q, True))


def main() -> None:
    kwargs = {"timeout": float(sys.argv[1])} if len(sys.argv) > 1 else {}
    data = json.loads(gzip.open(DATA).read())
    robot = Robot.load("panda", locked_joints=OPEN)
    print(__doc__.split("Protocol")[0].strip())
    print(f"\n{'family':18s} {'solved':>9s} {'skipped':>8s} {'median':>8s} {'mean':>8s} "
          f"{'p95':>8s} {'through':>8s}   (ms; 'through': paths or trajectories in collision)")  # fmt: skip
    everything, total = [], {"solved": 0, "tried": 0, "unsafe": 0}
    for family, problems in data["problems"].items():
        times, solved, tried, skipped, bad = [], 0, 0, 0, 0
        for p in problems:
            qs, qg = np.array(p["start"]), np.array(p["goals"][0])
            scene = scene_of(p)
            if (not p["valid"] or not robot.within_limits(qs) or not robot.within_limits(qg)
                    or in_collision(robot, scene, qs) or in_collision(robot, scene, qg)):  # fmt: skip
                skipped += 1
                continue
            tried += 1
            t0 = time.perf_counter()
            res = plan(robot, qs, qg, scene=scene, rng=int(p["index"]), **kwargs)
            times.append(time.perf_counter() - t0)
            if res.success:
                solved += 1
                if unsafe(robot, scene, res.path, 0.01) or unsafe(
                    robot, scene, res.trajectory.q, 0.01
                ):
                    bad += 1
        t = 1e3 * np.array(times)
        everything += times
        total["solved"] += solved
        total["tried"] += tried
        total["unsafe"] += bad
        print(f"{family:18s} {f'{solved}/{tried}':>9s} {skipped:8d} {np.median(t):8.1f} "
              f"{t.mean():8.1f} {np.percentile(t, 95):8.1f} {bad:8d}")  # fmt: skip
    t = 1e3 * np.array(everything)
    solved_all = f"{total['solved']}/{total['tried']}"
    print(f"{'all':18s} {solved_all:>9s} {'':8s} {np.median(t):8.1f} "
          f"{t.mean():8.1f} {np.percentile(t, 95):8.1f} {total['unsafe']:8d}")  # fmt: skip


if __name__ == "__main__":
    main()
