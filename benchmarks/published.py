"""The published MotionBenchMaker Panda problems (../shared/data/mbm_panda_dev.json.gz).

Used by benchmarks/planning.py and benchmarks/gjk.py. The data's README says how the set meets
armkit's Panda:
  * example-robot-data's Panda, hand open (both fingers locked at 0.04 m), its SRDF;
  * problems 51-100 of each of the seven families; each problem's obstacles become a Scene
    (boxes by half extents, cylinders, spheres; xyzw quaternions), its first goal the goal;
  * skipped, and counted by reason: problems not marked valid, a start or goal outside the
    joint limits, and a start or goal in collision on the meshes (pinocchio.computeCollisions,
    the pair loop).
"""

from __future__ import annotations

import gzip
import json
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from armkit import SE3, SO3, Robot, Scene

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "mbm_panda_dev.json.gz"
OPEN = {"panda_finger_joint1": 0.04, "panda_finger_joint2": 0.04}


class Problem(NamedTuple):
    family: str
    index: int
    start: np.ndarray
    goal: np.ndarray
    scene: Scene
    skip: str | None  # why it is not tried (None: tried)


def panda() -> Robot:
    return Robot.load("panda", locked_joints=OPEN)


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


def skip_reason(robot: Robot, scene: Scene, qs: np.ndarray, qg: np.ndarray, valid: bool = True):
    """Why a problem is not tried, or None (see the top)."""
    if not valid:
        return "not valid in the set"
    if not robot.within_limits(qs) or not robot.within_limits(qg):
        return "start or goal outside the joint limits"
    if in_collision(robot, scene, qs) or in_collision(robot, scene, qg):
        return "start or goal in collision on the meshes"
    return None


def problems(robot: Robot, limit: int | None = None) -> Iterator[Problem]:
    """Every problem of the set (the first ``limit`` of each family), with its skip reason."""
    data = json.loads(gzip.open(DATA).read())
    for family, items in data["problems"].items():
        for p in items[:limit]:
            qs, qg = np.array(p["start"]), np.array(p["goals"][0])
            scene = scene_of(p)
            skip = skip_reason(robot, scene, qs, qg, p["valid"])
            yield Problem(family, int(p["index"]), qs, qg, scene, skip)
