"""MotionBenchMaker-style planning problems for the Panda, generated with seeded randomness.

The five scene families of MotionBenchMaker (Chamzas et al., IEEE RA-L 2022), rebuilt from
boxes and cylinders in the Panda's base frame (x forward, z up, metres):

  * bookshelf: a shelf unit (back, sides, top, four boards) in front of the arm, moved by up to
    +-10 cm in x, +-15 cm in y and turned by up to +-0.3 rad; the goal reaches into a
    compartment, the hand pointing into it.
  * table_pick: a table with 3-6 cylinders and boxes on it; the goal is a side pre-grasp 4 cm
    from one object, hand horizontal.
  * table_under_pick: a table at 0.55-0.7 m; the goal is under the table top, hand horizontal.
  * box: an open box (bottom and four walls) in front of the arm; the goal is inside it, hand
    pointing down.
  * cage: four posts and two rings of bars around a cell; the goal reaches in between the
    bars, hand horizontal.

Every problem starts at the Panda's ready configuration and ends at a joint goal, an IK solution
of the target pose that is free of collision on the meshes (armkit's collision-aware IK); a
problem whose target has none within a few restarts is drawn again. Problem k of a family is
a function of (family, k) and of armkit's IK (which of a redundant arm's solutions it finds
depends on its restart bank): so that the problems do not move when the IK changes, the first
100 of each family are stored as generated at commit f615a20 (``mbm_problems.json.gz``:
scenes and goals) and read from there, each goal re-checked free. Writing the file anew:
``python benchmarks/mbm.py --write``.
"""

from __future__ import annotations

import gzip
import json
import math
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from armkit import SE3, SO3, Robot, Scene

#: The Panda's ready configuration (MotionBenchMaker's start).
READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
FAMILIES = ("bookshelf", "table_pick", "table_under_pick", "box", "cage")


@dataclass(frozen=True)
class Problem:
    family: str
    index: int
    scene: Scene
    q_start: np.ndarray
    q_goal: np.ndarray


def _hand(p: np.ndarray, approach: np.ndarray, side: np.ndarray) -> SE3:
    """The tool pose at p with its z axis along ``approach`` and x along ``side``."""
    z = approach / np.linalg.norm(approach)
    x = side - (side @ z) * z
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    return SE3.from_rotation_translation(SO3.from_matrix(R), p)


def _frame(rng: np.random.Generator, x: float, dx: float, dy: float, yaw: float) -> SE3:
    return SE3.Trans(x + rng.uniform(-dx, dx), rng.uniform(-dy, dy), 0.0) @ SE3.Rz(
        rng.uniform(-yaw, yaw)
    )


def bookshelf(rng: np.random.Generator) -> tuple[Scene, SE3]:
    s = Scene()
    T = _frame(rng, 0.75, 0.1, 0.15, 0.3)  # the shelf's front-centre at floor level
    depth, width, t = 0.3, 0.8, 0.02
    boards = [0.15 + 0.3 * k + rng.uniform(-0.03, 0.03) for k in range(4)]
    s.add_box("back", (t, width, 1.2), T @ SE3.Trans(depth, 0.0, 0.6))
    s.add_box("left", (depth, t, 1.2), T @ SE3.Trans(depth / 2, width / 2, 0.6))
    s.add_box("right", (depth, t, 1.2), T @ SE3.Trans(depth / 2, -width / 2, 0.6))
    s.add_box("top", (depth, width, t), T @ SE3.Trans(depth / 2, 0.0, 1.2))
    for k, z in enumerate(boards):
        s.add_box(f"board{k}", (depth, width, t), T @ SE3.Trans(depth / 2, 0.0, z))
    k = int(rng.integers(0, 3))
    z = boards[k] + rng.uniform(0.08, 0.16)
    p = T @ np.array([rng.uniform(0.08, 0.15), rng.uniform(-0.25, 0.25), z])
    ax = T.rotation.as_matrix()[:, 0]
    return s, _hand(p, ax, np.array([0.0, 0.0, -1.0]))


def _table(s: Scene, T: SE3, height: float, size=(0.6, 1.0)) -> None:
    t = 0.04
    s.add_box("table_top", (size[0], size[1], t), T @ SE3.Trans(0.0, 0.0, height - t / 2))
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        leg = SE3.Trans(sx * (size[0] / 2 - 0.03), sy * (size[1] / 2 - 0.03), (height - t) / 2)
        s.add_box(f"leg{i}", (0.04, 0.04, height - t), T @ leg)


def table_pick(rng: np.random.Generator) -> tuple[Scene, SE3]:
    s = Scene()
    T = _frame(rng, 0.65, 0.05, 0.1, 0.3)
    h = rng.uniform(0.25, 0.45)
    _table(s, T, h)
    spots = []
    for i in range(int(rng.integers(3, 7))):
        for _ in range(50):
            xy = np.array([rng.uniform(-0.2, 0.15), rng.uniform(-0.4, 0.4)])
            if all(np.linalg.norm(xy - o) > 0.15 for o in spots):
                break
        spots.append(xy)
        tall = rng.uniform(0.1, 0.2)
        if rng.random() < 0.6:
            s.add_cylinder(f"obj{i}", 0.03, tall, T @ SE3.Trans(*xy, h + tall / 2))
        else:
            s.add_box(f"obj{i}", (0.05, 0.05, tall), T @ SE3.Trans(*xy, h + tall / 2))
    k = int(rng.integers(0, len(spots)))
    centre = T @ np.array([*spots[k], h + 0.06])
    ax = np.array([centre[0], centre[1], 0.0])
    ax /= np.linalg.norm(ax)  # towards the object from the base
    return s, _hand(centre - (0.03 + 0.04 + 0.0) * ax, ax, np.array([0.0, 0.0, -1.0]))


def table_under_pick(rng: np.random.Generator) -> tuple[Scene, SE3]:
    s = Scene()
    T = _frame(rng, 0.7, 0.05, 0.1, 0.3)
    h = rng.uniform(0.55, 0.7)
    _table(s, T, h, size=(0.6, 1.2))
    p = T @ np.array([rng.uniform(-0.2, 0.0), rng.uniform(-0.3, 0.3), rng.uniform(0.2, 0.35)])
    ax = np.array([p[0], p[1], 0.0])
    return s, _hand(p, ax / np.linalg.norm(ax), np.array([0.0, 0.0, -1.0]))


def box(rng: np.random.Generator) -> tuple[Scene, SE3]:
    s = Scene()
    T = _frame(rng, 0.55, 0.08, 0.2, math.pi / 4)
    base = rng.uniform(0.0, 0.2)  # the box stands on something of this height
    L, W, H, t = 0.4, 0.4, rng.uniform(0.2, 0.3), 0.02
    s.add_box("box_bottom", (L, W, t), T @ SE3.Trans(0.0, 0.0, base + t / 2))
    s.add_box("box_front", (t, W, H), T @ SE3.Trans(-L / 2, 0.0, base + H / 2))
    s.add_box("box_back", (t, W, H), T @ SE3.Trans(L / 2, 0.0, base + H / 2))
    s.add_box("box_left", (L, t, H), T @ SE3.Trans(0.0, W / 2, base + H / 2))
    s.add_box("box_right", (L, t, H), T @ SE3.Trans(0.0, -W / 2, base + H / 2))
    p = T @ np.array([rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), base + 0.08])
    yaw = rng.uniform(-math.pi, math.pi)
    return s, _hand(p, np.array([0.0, 0.0, -1.0]), np.array([math.cos(yaw), math.sin(yaw), 0]))


def cage(rng: np.random.Generator) -> tuple[Scene, SE3]:
    s = Scene()
    T = _frame(rng, 0.6, 0.05, 0.15, 0.4)
    half, z0, z1, r = 0.2, rng.uniform(0.1, 0.3), 0.0, 0.015
    z1 = z0 + rng.uniform(0.35, 0.45)
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        s.add_cylinder(f"post{i}", r, z1 - z0, T @ SE3.Trans(sx * half, sy * half, (z0 + z1) / 2))
    for lvl, z in enumerate((z0, z1)):
        for k, (x, y, along_x) in enumerate(
            [(0, half, True), (0, -half, True), (half, 0, False), (-half, 0, False)]
        ):
            rot = SE3.Ry(math.pi / 2) if along_x else SE3.Rx(math.pi / 2)
            s.add_cylinder(f"bar{lvl}{k}", r, 2 * half, T @ SE3.Trans(x, y, z) @ rot)
    p = T @ np.array([rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), (z0 + z1) / 2])
    ax = np.array([p[0], p[1], 0.0])
    return s, _hand(p, ax / np.linalg.norm(ax), np.array([0.0, 0.0, -1.0]))


GENERATORS = {
    "bookshelf": bookshelf,
    "table_pick": table_pick,
    "table_under_pick": table_under_pick,
    "box": box,
    "cage": cage,
}


def problem(robot: Robot, family: str, index: int) -> Problem:
    """Problem ``index`` of ``family``: a scene and a collision-free joint goal."""
    rng = np.random.default_rng([FAMILIES.index(family), index])
    for _ in range(100):
        scene, target = GENERATORS[family](rng)
        if robot.in_collision(READY, scene=scene):
            continue
        for k in range(6):
            q0 = None if k == 0 else robot.random_q(rng)
            res = robot.ik(target, q0, scene=scene, rng=k)
            if res.success:
                return Problem(family, index, scene, READY.copy(), np.array(res.q))
    raise RuntimeError(f"no feasible {family} problem for index {index}")


STORED = Path(__file__).with_name("mbm_problems.json.gz")
STORED_PER_FAMILY = 100


def problems(robot: Robot, family: str, n: int) -> list[Problem]:
    """The first n problems of a family: the stored ones, then any more generated."""
    stored = _stored().get(family, [])
    out = []
    for k in range(n):
        if k >= len(stored):
            out.append(problem(robot, family, k))
            continue
        scene, goal = Scene.from_dict(stored[k]["scene"]), np.array(stored[k]["goal"])
        if robot.in_collision(READY, scene=scene) or robot.in_collision(goal, scene=scene):
            raise RuntimeError(f"stored {family} problem {k}: start or goal in collision")
        out.append(Problem(family, k, scene, READY.copy(), goal))
    return out


@cache
def _stored() -> dict:
    if not STORED.is_file():
        return {}
    with gzip.open(STORED, "rt", encoding="utf-8") as f:
        return json.load(f)


def write_stored(robot: Robot) -> None:
    """Generate the first STORED_PER_FAMILY problems of every family and store them."""
    data = {
        family: [
            {"scene": p.scene.to_dict(), "goal": p.q_goal.tolist()}
            for p in (problem(robot, family, k) for k in range(STORED_PER_FAMILY))
        ]
        for family in FAMILIES
    }
    with gzip.open(STORED, "wt", encoding="utf-8") as f:
        json.dump(data, f, separators=(",", ":"))


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python benchmarks/mbm.py --write")
    write_stored(Robot.load("panda"))
