"""Bad input never gets a non-armkit error or a non-finite value (issue 12, item 4).

Every public function and constructor (the names in ``armkit.__all__`` and the subpackages'
``__all__``), and the methods a user calls on the objects they return, has a valid example
call below. A seeded hypothesis test replaces one argument of that call at a time by a
malformed value (None, strings, bytes, dicts, NaN/inf, ±1e308, complex arrays, wrong shapes,
empty arrays, objects) and asserts the outcome: an ``ArmkitError`` subclass, or a finite,
valid result. ``test_every_public_callable_has_a_case`` keeps the table complete.

Booleans where a number is expected are numbers (Python's ``True == 1``), as the README says;
they are not in the garbage set.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import numbers
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import armkit
import armkit.collision
import armkit.navigation as nav
import armkit.planning
from armkit import SE2, SE3, SO3, ArmkitError, DHLink, DHRobot, Robot, course, ik
from armkit import estimation as es
from armkit import kinematics as kin
from armkit import mobile as mo
from armkit import trajectory as tj
from armkit import workspace as ws

SUBPACKAGES = (
    "spatial",
    "models",
    "kinematics",
    "ik",
    "trajectory",
    "viz",
    "mobile",
    "estimation",
    "collision",
    "planning",
    "navigation",
    "workspace",
    "course",
)

PUMA = Robot.load("puma560")
P2 = Robot.load("planar2")
KM = PUMA.model
Q = np.array([0.1, -0.4, 0.5, 0.2, 0.6, -0.3])
T_TOOL = PUMA.fk(Q)
T_NEAR = T_TOOL @ SE3.Trans(0.01, 0.0, 0.0)
TRAJ = tj.quintic(np.zeros(2), np.ones(2), 1.0, dt=0.01)
LMAP = mo.LandmarkMap(np.array([[1.0, 2.0], [3.0, -1.0], [-2.0, 0.5]]))
W2 = np.diag([0.1, 0.02]) ** 2
SENSOR = mo.RangeBearingSensor(LMAP, W2, rng=1)
X3 = np.array([0.1, 0.2, 0.3])
P3 = np.eye(3) * 0.01
V2 = np.diag([0.02, 0.01]) ** 2
READINGS = SENSOR.reading(X3)
R_ROT = SO3.from_rpy(0.1, 0.2, 0.3)
SCENE = armkit.collision.Scene()
SCENE.add_box("box", (0.2, 0.2, 0.2), SE3.Trans(1.0, 1.0, 0.0))
OCC = np.zeros((12, 16), dtype=bool)
OCC[3:9, 7] = True
GRID = nav.OccupancyGrid(OCC, cell_size=0.5)
RMAP = ws.reachability_map(P2, resolution=0.5, extent=2.5, n_orientations=2, progress=False)
RMAP_FILE = str(RMAP.save(Path(tempfile.mkdtemp()) / "map.h5"))
NAV_PATH = nav.AStarPlanner(GRID).query((1, 1), (14, 10))


@dataclasses.dataclass
class Case:
    """A valid call ``fn(*args, **kwargs)``; one argument at a time is replaced by garbage."""

    label: str
    fn: Callable[..., Any]
    args: tuple = ()
    kwargs: dict = dataclasses.field(default_factory=dict)
    covers: tuple[str, ...] = ()  # public names this case stands for (default: the label)


def C(label, fn, *args, covers=(), **kwargs):
    return Case(label, fn, args, kwargs, covers)


def _held_scene():
    s = armkit.collision.Scene()
    s.add_sphere("p", 0.02, SE3.Trans(1.5, 0.0, 0.0))
    return s


def _dstar(grid, start, goal, cells):
    planner = nav.DStarLitePlanner(grid)
    planner.query(start, goal)
    planner.set_occupied(cells)
    return planner.query(start)


def new_ekf():
    return es.EKF(X3.copy(), P3.copy())


def new_kf():
    I1 = np.eye(1)
    return es.KalmanFilter(I1, I1, I1, I1 * 0.1, I1 * 0.2, np.zeros(1), I1)


CASES = [
    # ---------------------------------------------------------------- pose types
    C("SO3", SO3, np.eye(3)),
    C("SO3.from_matrix", SO3.from_matrix, np.eye(3)),
    C("SO3.Rx", SO3.Rx, 0.3),
    C("SO3.from_rpy", SO3.from_rpy, 0.1, 0.2, 0.3),
    C("SO3.from_euler", SO3.from_euler, "ZYZ", [0.1, 0.2, 0.3]),
    C("SO3.from_quaternion_wxyz", SO3.from_quaternion_wxyz, [1.0, 0.0, 0.0, 0.0]),
    C("SO3.from_quaternion_xyzw", SO3.from_quaternion_xyzw, [0.0, 0.0, 0.0, 1.0]),
    C("SO3.from_angle_axis", SO3.from_angle_axis, 0.3, [0.0, 0.0, 1.0]),
    C("SO3.exp", SO3.exp, [0.1, 0.2, 0.3]),
    C("SO3.sample_uniform", SO3.sample_uniform, np.random.default_rng(0)),
    C("SO3.as_euler", R_ROT.as_euler, "ZYX"),
    C("SO3 @", R_ROT.__matmul__, np.array([1.0, 2.0, 3.0])),
    C("SO3.interpolate", R_ROT.interpolate, SO3.Rz(1.0), 0.5),
    C("SO3.isclose", R_ROT.isclose, SO3(), 1e-9),
    C("SE3", SE3, np.eye(4)),
    C("SE3.from_matrix", SE3.from_matrix, np.eye(4)),
    C("SE3.from_rotation_translation", SE3.from_rotation_translation, np.eye(3), [1.0, 2, 3]),
    C("SE3.Trans", SE3.Trans, 1.0, 2.0, 3.0),
    C("SE3.Rx", SE3.Rx, 0.3),
    C("SE3.from_xyz_rpy", SE3.from_xyz_rpy, [1.0, 2, 3], [0.1, 0.2, 0.3]),
    C("SE3.exp", SE3.exp, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]),
    C("SE3.sample_uniform", SE3.sample_uniform, np.random.default_rng(0), 1.0),
    C("SE3.from_pin", SE3.from_pin, T_TOOL.to_pin()),
    C("SE3 @", T_TOOL.__matmul__, np.array([1.0, 2.0, 3.0])),
    C("SE3 @ points", T_TOOL.__matmul__, np.ones((4, 3))),
    C("SE3.interpolate", T_TOOL.interpolate, T_NEAR, 0.5),
    C("SE3.isclose", T_TOOL.isclose, T_NEAR, 1e-9),
    C("SE2", SE2, 1.0, 2.0, 0.3),
    C("SE2.from_vector", SE2.from_vector, [1.0, 2.0, 0.3]),
    C("SE2.from_matrix", SE2.from_matrix, np.eye(3)),
    C("SE2 @", SE2(1.0, 2.0, 0.3).__matmul__, np.array([1.0, 2.0])),
    C("SE2.exp", SE2.exp, [0.1, 0.2, 0.3]),
    C("SE2.isclose", SE2(1.0, 2.0, 0.3).isclose, SE2(0.0, 0.0, 0.0), 1e-9),
    C("skew", armkit.spatial.skew, [1.0, 2.0, 3.0]),
    C("vex", armkit.spatial.vex, np.zeros((3, 3))),
    C("wrap_angle", armkit.spatial.wrap_angle, 4.0),
    # ---------------------------------------------------------------- models
    C("DHLink", DHLink, covers=("DHLink",), a=0.5, alpha=0.1, d=0.2, offset=0.1, qlim=(-1.0, 1.0)),
    C("DHRobot", DHRobot, [DHLink(a=0.5, qlim=(-1, 1))], name="x"),
    C("DHRobot.fk", PUMA.dh.fk, Q),
    C("Robot.from_dh", Robot.from_dh, P2.dh),
    C("Robot.from_urdf", Robot.from_urdf, P2.urdf),
    C("Robot.load", Robot.load, "planar2"),
    C("Robot", Robot, P2.model),
    C("KinematicModel", armkit.KinematicModel, P2.urdf),
    C("KinematicModel.check_q", KM.check_q, Q),
    C("KinematicModel.frame_id", KM.frame_id, "tool"),
    C("KinematicModel.random_q", KM.random_q, np.random.default_rng(0)),
    # ---------------------------------------------------------------- kinematics
    C("robot.fk", PUMA.fk, Q, frame="tool"),
    C("robot.fk_all", PUMA.fk_all, Q),
    C("robot.fk_batch", PUMA.fk_batch, np.tile(Q, (3, 1))),
    C("robot.jacobian", PUMA.jacobian, Q, frame="tool", reference="world"),
    C("robot.jacobian_batch", PUMA.jacobian_batch, np.tile(Q, (3, 1))),
    C("robot.jacobian_analytical", PUMA.jacobian_analytical, Q, "rpy"),
    C("robot.jacobian_dot", PUMA.jacobian_dot, Q, 0.1 * Q),
    C("robot.manipulability", PUMA.manipulability, Q, "yoshikawa", "trans"),
    C("robot.velocity_ellipsoid", PUMA.velocity_ellipsoid, Q, "trans"),
    C("robot.within_limits", PUMA.within_limits, Q, 0.0),
    C("robot.random_q", PUMA.random_q, np.random.default_rng(0)),
    C("fk", kin.fk, KM, Q),
    C("fk_batch", kin.fk_batch, KM, np.tile(Q, (2, 1))),
    C("fk_frames", kin.fk_frames, KM, Q, ["tool", "link2"]),
    C("jacobian", kin.jacobian, KM, Q),
    C("jacobian_batch", kin.jacobian_batch, KM, np.tile(Q, (2, 1))),
    C("jacobian_analytical", kin.jacobian_analytical, KM, Q, "euler"),
    C("jacobian_dot", kin.jacobian_dot, KM, Q, Q),
    C("manipulability", kin.manipulability, KM, Q, "invcondition"),
    C("velocity_ellipsoid", kin.velocity_ellipsoid, KM, Q, "rot"),
    C("rate_matrix", kin.rate_matrix, np.eye(3), "rpy"),
    # ---------------------------------------------------------------- inverse kinematics
    C("robot.ik", PUMA.ik, T_NEAR, Q, timeout=0.05),
    C(
        "robot.ik numerical",
        PUMA.ik,
        T_NEAR,
        Q,
        method="numerical",
        mask="position",
        joint_weights=np.ones(6),
        posture=Q,
        max_step=0.2,
        timeout=0.05,
    ),
    C("robot.ik_analytic", PUMA.ik_analytic, T_TOOL),
    C("robot.ik_path", PUMA.ik_path, [T_TOOL, T_NEAR], Q),
    C("robot.ik_batch", PUMA.ik_batch, [T_TOOL, T_NEAR], Q),
    C("robot.resolved_rate", PUMA.resolved_rate, T_NEAR),
    C("solve_ik", ik.solve_ik, KM, T_NEAR, Q, timeout=0.05),
    C("ik_batch", ik.ik_batch, KM, [T_NEAR], Q),
    C("ik_path", ik.ik_path, KM, [T_NEAR], Q),
    C("solve_analytic", ik.solve_analytic, KM, T_TOOL),
    C("solve_box_qp", ik.solve_box_qp, np.eye(2), np.ones(2), -np.ones(2), np.ones(2)),
    C("pose_error", ik.pose_error, KM, Q, T_NEAR),
    C("parse_mask", ik.parse_mask, "position"),
    C("copies_within_limits", ik.copies_within_limits, KM, Q),
    C("nearest_copies", ik.nearest_copies, KM, np.tile(Q, (2, 1)), Q),
    C("ResolvedRateController", ik.ResolvedRateController, KM, T_NEAR, dt=0.01),
    C("ResolvedRateController.run", PUMA.resolved_rate(T_NEAR).run, Q, 50),
    C("ResolvedRateController.step", PUMA.resolved_rate(T_NEAR).step, Q),
    # ---------------------------------------------------------------- collision
    C("CollisionModel", armkit.collision.CollisionModel, P2.model),
    C("robot.in_collision", P2.in_collision, np.array([0.1, 0.2])),
    C("robot.collisions", P2.collisions, np.array([0.1, 0.2])),
    C(
        "robot.check_motion",
        P2.check_motion,
        np.array([0.1, 0.2]),
        np.array([0.3, 0.1]),
        scene=SCENE,
        resolution=0.01,
    ),
    C(
        "plan",
        armkit.planning.plan,
        P2,
        np.array([-2.0, 0.5]),
        np.array([2.0, -0.5]),
        scene=SCENE,
        timeout=0.5,
        rng=1,
    ),
    C("robot.distance", P2.distance, np.array([0.1, 0.2]), scene=SCENE, model="spheres"),
    C("robot.distance meshes", P2.distance, np.array([0.1, 0.2]), scene=SCENE, model="meshes"),
    C(
        "robot.ik scene",
        P2.ik,
        P2.fk(np.array([0.3, 0.4])),
        np.array([0.1, 0.2]),
        scene=SCENE,
        margin=0.01,
        mask="position",
    ),
    C("Scene", armkit.collision.Scene),
    C(
        "Scene.add_box",
        lambda *a: armkit.collision.Scene().add_box(*a),
        "b",
        (0.1, 0.2, 0.3),
        np.eye(4),
        covers=("add_box",),
    ),
    C(
        "Scene.add_sphere",
        lambda *a: armkit.collision.Scene().add_sphere(*a),
        "s",
        0.1,
        np.eye(4),
        covers=("add_sphere",),
    ),
    C(
        "Scene.add_cylinder",
        lambda *a: armkit.collision.Scene().add_cylinder(*a),
        "c",
        0.1,
        0.3,
        np.eye(4),
        covers=("add_cylinder",),
    ),
    C(
        "Scene.from_dict",
        armkit.collision.Scene.from_dict,
        {"objects": [{"name": "b", "shape": "box", "size": [0.1, 0.2, 0.3]}]},
    ),
    C(
        "Scene.from_moveit_yaml",
        armkit.collision.Scene.from_moveit_yaml,
        "world:\n  collision_objects: []\n",
    ),
    C("robot.in_collision scene", P2.in_collision, np.array([0.1, 0.2]), scene=SCENE),
    C("robot.in_collision_batch", P2.in_collision_batch, np.zeros((2, 2)), scene=SCENE),
    C(
        "robot.attach",
        lambda n, q, link: P2.attach(_held_scene(), n, q, link),
        "p",
        np.array([0.1, 0.2]),
        "tool",
        covers=("attach",),
    ),
    C(
        "CollisionModel.disable_pairs_by_sampling",
        lambda n, rng: armkit.collision.CollisionModel(P2.model).disable_pairs_by_sampling(n, rng),
        20,
        1,
        covers=("disable_pairs_by_sampling",),
    ),
    # ---------------------------------------------------------------- trajectories
    C(
        "trajectory.joint",
        tj.joint,
        np.zeros(2),
        np.ones(2),
        max_velocity=1.0,
        max_acceleration=2.0,
        max_jerk=10.0,
        dt=0.01,
    ),
    C(
        "trajectory.joint robot",
        tj.joint,
        Q,
        Q + 0.1,
        robot=PUMA,
        max_velocity=1.0,
        max_acceleration=[2.0] * 6,
        max_jerk=20.0,
        dt=0.01,
    ),
    C("trajectory.quintic", tj.quintic, np.zeros(2), np.ones(2), 1.0, dt=0.01),
    C("trajectory.trapezoidal", tj.trapezoidal, np.zeros(2), np.ones(2), 1.0, dt=0.01),
    C("trajectory.time_grid", tj.time_grid, 1.0, 0.01),
    C(
        "trajectory.concatenate",
        tj.concatenate,
        [TRAJ, tj.quintic(np.ones(2), np.zeros(2), 1.0, dt=0.01)],
    ),
    C(
        "trajectory.cartesian",
        tj.cartesian,
        PUMA,
        Q,
        T_NEAR,
        max_linear_velocity=0.2,
        max_linear_acceleration=1.0,
        max_linear_jerk=10.0,
        max_angular_velocity=1.0,
        max_angular_acceleration=3.0,
        max_angular_jerk=30.0,
        dt=0.01,
    ),
    C("Trajectory.sample", TRAJ.sample, 0.5),
    C("Trajectory.sample_many", TRAJ.sample_many, [0.0, 0.5]),
    C("Trajectory.resample", TRAJ.resample, 0.05),
    C("Trajectory.check_limits", TRAJ.check_limits, 1e-9),
    # ---------------------------------------------------------------- mobile robots
    C("Bicycle", mo.Bicycle, 1.0, steer_max=0.5),
    C("Unicycle", mo.Unicycle, speed_max=2.0),
    C("DifferentialDrive", mo.DifferentialDrive, 0.5),
    C("Bicycle.step", mo.Bicycle().step, X3, [0.5, 0.1], 0.1),
    C("Bicycle.deriv", mo.Bicycle().deriv, X3, [0.5, 0.1]),
    C("Bicycle.odometry", mo.Bicycle().odometry, [0.5, 0.1], 0.1),
    C("Bicycle.icr", mo.Bicycle().icr, X3, 0.2),
    C("Bicycle.turning_radius", mo.Bicycle().turning_radius, 0.2),
    C("Unicycle.step_with_odometry", mo.Unicycle().step_with_odometry, X3, [0.5, 0.1], 0.1),
    C("MoveToPoint", mo.MoveToPoint, (3.0, 2.0)),
    C("MoveToPose", mo.MoveToPose, (3.0, 2.0, 0.5)),
    C("FollowLine", mo.FollowLine, (1.0, -2.0, 4.0)),
    C("PurePursuit", mo.PurePursuit, np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 1.0]])),
    C("MoveToPoint.command", mo.MoveToPoint((3.0, 2.0)).command, X3),
    C(
        "simulate",
        mo.simulate,
        mo.Unicycle(),
        mo.MoveToPoint((1.0, 1.0)),
        (0.0, 0.0, 0.0),
        2.0,
        0.05,
    ),
    C("LandmarkMap", mo.LandmarkMap, np.array([[1.0, 2.0]])),
    C("LandmarkMap.random", mo.LandmarkMap.random, 5, 10.0, rng=1),
    C("LandmarkMap.landmark", LMAP.landmark, 1),
    C("RangeBearingSensor", mo.RangeBearingSensor, LMAP, W2, rng=1),
    C("RangeBearingSensor.h", SENSOR.h, X3, np.array([1.0, 2.0])),
    C("RangeBearingSensor.g", SENSOR.g, X3, np.array([1.0, 0.2])),
    C("RangeBearingSensor.reading", SENSOR.reading, X3),
    C("RangeBearingSensor.residual", SENSOR.residual, np.array([1.0, 3.0]), np.array([1.1, -3.0])),
    C("CompassSensor", mo.CompassSensor, 0.01, rng=1),
    C("CompassSensor.reading", mo.CompassSensor(0.01, rng=1).reading, X3),
    C("f", mo.f, X3, [0.1, 0.01]),
    C("Fx", mo.Fx, X3, [0.1, 0.01]),
    C("Fv", mo.Fv, X3, [0.1, 0.01]),
    # ---------------------------------------------------------------- estimation
    C("kf_predict", es.kf_predict, np.zeros(2), np.eye(2), np.eye(2), np.eye(2)),
    C("ekf_predict", es.ekf_predict, X3, P3, X3, np.eye(3), np.eye(3, 2), V2),
    C(
        "ekf_update",
        es.ekf_update,
        X3,
        P3,
        np.array([1.0, 0.1]),
        np.array([1.1, 0.2]),
        np.ones((2, 3)),
        W2,
    ),
    C("nees", es.nees, X3, X3 + 0.01, P3),
    C("uncertainty", es.uncertainty, P3),
    C("check_covariance", es.check_covariance, P3, 3, "P"),
    C("dead_reckoning_1d", es.dead_reckoning_1d, 0.0, 0.1, [1.0, 1.0], 0.1),
    C("localization_1d", es.localization_1d, 0.0, 0.1, [1.0, 1.0], [4.0, None], 5.0, 0.1, 0.2),
    C("mapping_1d", es.mapping_1d, [0.0, 1.0], [[(0, 5.0)], [(0, 4.1)]], 0.2),
    C("slam_1d", es.slam_1d, 0.0, 0.1, [1.0, 1.0], [[(0, 5.0)], [(0, 4.1)]], 0.1, 0.2),
    C(
        "KalmanFilter",
        es.KalmanFilter,
        np.eye(1),
        np.eye(1),
        np.eye(1),
        np.eye(1) * 0.1,
        np.eye(1) * 0.2,
        np.zeros(1),
        np.eye(1),
    ),
    C("KalmanFilter.predict", lambda u: new_kf().predict(u), [0.5], covers=()),
    C("KalmanFilter.update", lambda z: new_kf().update(z), [0.5], covers=()),
    C("EKF", es.EKF, X3, P3),
    C(
        "EKF.predict",
        lambda fx, F, Fv, V: new_ekf().predict(fx, F, Fv, V),
        X3,
        np.eye(3),
        np.eye(3, 2),
        V2,
        covers=(),
    ),
    C(
        "EKF.update",
        lambda z, zh, H, W: new_ekf().update(z, zh, H, W),
        np.array([1.0, 0.1]),
        np.array([1.1, 0.2]),
        np.ones((2, 3)),
        W2,
        covers=(),
    ),
    C("DeadReckoning", es.DeadReckoning, V2, X3, P3),
    C(
        "DeadReckoning.predict",
        lambda odo: es.DeadReckoning(V2, X3, P3).predict(odo),
        [0.1, 0.01],
        covers=(),
    ),
    C("MapLocalization", es.MapLocalization, V2, SENSOR, X3, P3),
    C(
        "MapLocalization.step",
        lambda odo, r: es.MapLocalization(V2, SENSOR, X3, P3).step(odo, r),
        [0.1, 0.01],
        READINGS,
        covers=(),
    ),
    C("MapBuilding", es.MapBuilding, SENSOR),
    C(
        "MapBuilding.update",
        lambda x, r: es.MapBuilding(SENSOR).update(x, r),
        X3,
        READINGS,
        covers=(),
    ),
    C("EKFSLAM", es.EKFSLAM, V2, SENSOR, X3, np.eye(3) * 1e-6),
    C(
        "EKFSLAM.step",
        lambda odo, r: es.EKFSLAM(V2, SENSOR, X3, np.eye(3) * 1e-6).step(odo, r),
        (0.1, 0.0),
        READINGS,
        covers=(),
    ),
    C("ParticleFilter", es.ParticleFilter, LMAP, V2, W2, 50, X3, P3, rng=1),
    # ---------------------------------------------------------------- navigation
    C("OccupancyGrid", nav.OccupancyGrid, OCC, cell_size=0.5, origin=(0.0, 0.0)),
    C("OccupancyGrid.random", nav.OccupancyGrid.random, (9, 11), "clutter", 0.2, rng=1),
    C("OccupancyGrid.world_to_cell", GRID.world_to_cell, (1.0, 2.0)),
    C("OccupancyGrid.is_occupied", GRID.is_occupied, (7, 4)),
    C("OccupancyGrid.inflate", GRID.inflate, 0.5),
    C("AStarPlanner", lambda g, a, b: nav.AStarPlanner(g).query(a, b), GRID, (1, 1), (14, 10)),
    C(
        "DistanceTransformPlanner",
        lambda g, a, b, metric: nav.DistanceTransformPlanner(g, metric).query(a, b),
        GRID,
        (1, 1),
        (14, 10),
        "manhattan",
    ),
    C(
        "DStarLitePlanner",
        _dstar,
        GRID,
        (1, 1),
        (14, 10),
        [(10, 5)],
    ),
    C("Bug2", lambda g, a, b: nav.Bug2(g).query(a, b), GRID, (1, 1), (14, 10)),
    C(
        "PRMPlanner",
        lambda g, n, k, a, b: nav.PRMPlanner(g, n_samples=n, k=k, rng=1).query(a, b),
        GRID,
        60,
        8,
        (1, 1),
        (14, 10),
    ),
    C(
        "RRTPlanner",
        lambda g, r, a, b: nav.RRTPlanner(g, turning_radius=r, rng=1, timeout=0.5).query(a, b),
        GRID,
        0.6,
        (0.5, 0.5, 0.0),
        (7.0, 5.0, 1.0),
    ),
    C("drive", nav.drive, GRID, NAV_PATH, mo.Unicycle(), speed=1.0, dt=0.1),
    C("house", nav.house, 0.2),
    C("rvc_house", nav.rvc_house, 0.05),
    # ---------------------------------------------------------------- workspace
    C(
        "reachability_map",
        lambda *a, **k: ws.reachability_map(*a, **k).index,  # manipulability is NaN where 0
        P2,
        resolution=1.0,
        extent=1.0,
        n_orientations=2,
        progress=False,
        rng=0,
    ),
    C("ReachabilityMap.index_at", RMAP.index_at, [0.1, 0.2, 0.0]),
    C("ReachabilityMap.layer", RMAP.layer, "z", 0.1),
    C("ReachabilityMap.poses", RMAP.poses, 0),
    C("ReachabilityMap.load", lambda p: ws.ReachabilityMap.load(p).index, RMAP_FILE),
    C("orientation_set", ws.orientation_set, 4, 2),
    C("sphere_directions", ws.sphere_directions, 8),
    C(
        "base_placement",
        ws.base_placement,
        P2,
        [SE3.Trans(1.2, 0.3, 0.0)],
        rmap=RMAP,
        n_candidates=2,
        n_yaw=2,
    ),
    C(
        "plot_placement",
        lambda *a: ws.plot_placement(*a) is not None,
        [ws.BaseCandidate(SE3(), 1, 10.0)],
        [SE3.Trans(0.5, 0.0, 0.0)],
    ),
    C("run_chunks", ws.run_chunks, lambda init, c: [1.0] * len(c), [1.0, 2.0, 3.0], {}, size=2),
    # ---------------------------------------------------------------- course
    C("check", course.check, "turning_radius", 8.08),
    C("exercise", course.exercise, "turning_radius"),
    C("exercises", course.exercises),
]


# Constructors of result records (armkit builds them; a user reads them) and abstract bases
# are listed here instead of fuzzed.
NOT_FUZZED = {
    "IKResult",
    "IKPathResult",
    "RRMCResult",
    "RRMCStep",
    "Trajectory",
    "CartesianTrajectory",
    "SimulationResult",
    "Step",
    "Run1D",
    "Controller",
    "Vehicle",
    "Viewer",
    "PairsRemoved",
    "SceneObject",
    "MotionCheck",
    "PlanResult",
    "Distance",
    "SphereModel",
    "Ellipsoid",
    "AnalyticSolution",
    "NavPath",
    "Drive",
    "StaticScene",  # Viewer.embed's output
    "ReachabilityMap",  # reachability_map's output; its methods have cases
    "BaseCandidate",
    "Feedback",  # course.check's output
}


def _garbage() -> list[object]:
    nan, inf = float("nan"), float("inf")
    return [
        None,
        "abc",
        "1.5",
        b"12",
        {},
        {"a": 1},
        [],
        (),
        object(),
        nan,
        inf,
        -inf,
        1e308,
        -1e308,
        1 + 2j,
        np.array([]),
        np.zeros((0, 3)),
        np.full(3, nan),
        np.full(6, inf),
        np.full(6, 1e308),
        np.array([1j, 2j, 3j]),
        np.zeros(6, dtype=complex),
        np.zeros((2, 2, 2)),
        np.ones(7),
        np.ones((4, 4)) * nan,
        [1, "a"],
        [[1, 2], [3]],
        np.eye(3) * 1e308,
        np.array(["a", "b"]),
        -1,
        10**30,
        np.float64(nan),
        np.int64(-5),
        lambda x: x,
    ]


GARBAGE = _garbage()
SLOTS = [(case, slot) for case in CASES for slot in [*range(len(case.args)), *case.kwargs]]


def assert_finite_valid(value: Any, where: str, depth: int = 0) -> None:
    """A returned value must be finite numbers all the way down (records and lists too)."""
    if depth > 6 or value is None or isinstance(value, (str, bool, np.bool_)):
        return
    if isinstance(value, numbers.Number):
        assert not isinstance(value, complex), f"{where}: complex {value!r}"
        assert math.isfinite(float(value)), f"{where}: non-finite {value!r}"  # type: ignore[arg-type]
        return
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biuf":
            assert np.all(np.isfinite(value)), f"{where}: non-finite array {value!r}"
        else:
            assert value.dtype.kind in "OUS", f"{where}: array of dtype {value.dtype}"
            for v in value.flat:
                assert_finite_valid(v, where, depth + 1)
        return
    if isinstance(value, (SE3, SO3, SE2)):
        assert np.all(np.isfinite(value.as_matrix())), f"{where}: non-finite pose"
        return
    if isinstance(value, dict):
        for v in value.values():
            assert_finite_valid(v, where, depth + 1)
        return
    if isinstance(value, (list, tuple)):
        for v in value[:50]:
            assert_finite_valid(v, where, depth + 1)
        return
    if dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            assert_finite_valid(getattr(value, f.name), f"{where}.{f.name}", depth + 1)


def call(case: Case, slot: int | str, bad: object) -> None:
    args, kwargs = list(case.args), dict(case.kwargs)
    if isinstance(slot, int):
        args[slot] = bad
    else:
        kwargs[slot] = bad
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a NumPy warning is a defect too (e.g. ComplexWarning)
        try:
            out = case.fn(*args, **kwargs)
        except ArmkitError:
            return
        except Exception as e:
            raise AssertionError(
                f"{case.label}: argument {slot!r} = {bad!r:.80} raised {type(e).__name__}: {e}"
            ) from e
    assert_finite_valid(out, f"{case.label}(argument {slot!r} = {bad!r:.60})")


@pytest.mark.parametrize("case", CASES, ids=[c.label for c in CASES])
def test_the_valid_call_works(case):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = case.fn(*case.args, **case.kwargs)
    assert_finite_valid(out, case.label)


@pytest.mark.parametrize("case, slot", SLOTS, ids=[f"{c.label}-{s}" for c, s in SLOTS])
def test_each_garbage_value(case, slot):
    for bad in GARBAGE:
        call(case, slot, bad)


@settings(
    max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    pick=st.integers(0, len(SLOTS) - 1),
    shape=st.lists(st.integers(0, 5), min_size=0, max_size=3),
    fill=st.sampled_from([0.0, 1.0, -1.0, np.nan, np.inf, 1e308, -1e308, 1e-320]),
)
def test_random_arrays_of_any_shape(pick, shape, fill):
    case, slot = SLOTS[pick]
    call(case, slot, np.full(shape, fill))


def test_every_public_callable_has_a_case():
    covered = set()
    for case in CASES:
        covered.update(case.covers or [case.label.split(" ")[0].split(".")[-1]])
        covered.add(case.label.split(" ")[0])
    missing = []
    for modname in ("armkit", *(f"armkit.{m}" for m in SUBPACKAGES)):
        mod = importlib.import_module(modname)
        for name in mod.__all__:
            obj = getattr(mod, name)
            if inspect.ismodule(obj) or not callable(obj) or name in NOT_FUZZED:
                continue
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue
            if name not in covered:
                missing.append(f"{modname}.{name}")
    assert not missing, f"public callables without a fuzz case: {missing}"
