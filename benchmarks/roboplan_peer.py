"""RoboPlan (the `roboplan` wheel, the `bench` extra) on the same problems as armkit.

A user's RoboPlan setup for the hand-open Panda of benchmarks/published.py: a roboplan Scene
from example-robot-data's Panda URDF and SRDF, the seven arm joints as a group "arm", the
fingers at 0.04 m. Per problem: the obstacles added to the scene (in the world frame; pairs of
obstacles are not checked against each other, as armkit does not check them), its RRT
with RRT-Connect and the problem's time budget, then its path shortcutter; both at RoboPlan's
default edge-check step (0.05 rad) or at a given one. The obstacles are removed afterwards.
"""

from __future__ import annotations

import itertools
import time

import numpy as np

from armkit.models.erd import locate

ARM = [f"panda_joint{i}" for i in range(1, 8)]
GREY = np.array([0.5, 0.5, 0.5, 1.0])


def available() -> bool:
    try:
        import roboplan.rrt  # noqa: F401
    except ImportError:
        return False
    return True


class RoboPlan:
    """RoboPlan's RRT-Connect and shortcutter on the Panda, at an edge-check step [rad]."""

    def __init__(self, step: float | None = None):
        from roboplan.core import Scene, loadTextFile, loadUrdfSceneDescription

        urdf, package_dir, arm = locate("panda")
        self.scene = Scene("panda", loadUrdfSceneDescription(urdf, [package_dir]))
        if arm.srdf_path:
            self.scene.importSrdf(loadTextFile(arm.srdf_path))
        self.scene.addGroup("arm", ARM)
        q = self.scene.getCurrentJointPositions()
        names = self.scene.getJointNames()
        q[names.index("panda_finger_joint1")] = 0.04  # the hand open (joint 2 mimics it)
        self.scene.setJointPositions(q)
        self.step = step

    def _add(self, problem) -> list[str]:
        from roboplan.core import Box, Cylinder, Sphere

        names = []
        for o in problem.scene:
            T = np.asfortranarray(o.pose.as_matrix())
            if o.shape == "box":
                self.scene.addBoxGeometry(o.name, "universe", Box(*o.size), T, GREY)
            elif o.shape == "cylinder":
                self.scene.addCylinderGeometry(o.name, "universe", Cylinder(*o.size), T, GREY)
            elif o.shape == "sphere":
                self.scene.addSphereGeometry(o.name, "universe", Sphere(o.size[0]), T, GREY)
            else:
                raise ValueError(f"RoboPlan peer: no {o.shape!r} obstacles")
            names.append(o.name)
        # obstacles touching obstacles (a can on its shelf) are not collisions
        self.scene.setCollisions(list(itertools.combinations(names, 2)), False)
        return names

    def plan(self, problem, timeout: float) -> tuple[bool, float, float, np.ndarray]:
        """(solved, whole [s], search [s], the shortcut path (K, 7)) for one problem."""
        from roboplan.core import JointConfiguration, PathShortcutter, PathShortcuttingOptions
        from roboplan.rrt import RRT, RRTOptions

        t0 = time.perf_counter()
        added = self._add(problem)
        try:
            opts = RRTOptions(group_name="arm", rrt_connect=True, max_planning_time=timeout)
            short = PathShortcuttingOptions(group_name="arm", seed=problem.index)
            if self.step is not None:
                opts.collision_check_step_size = self.step
                short.max_step_size = self.step
            rrt = RRT(self.scene, opts)
            rrt.setRngSeed(problem.index)
            t1 = time.perf_counter()
            try:
                path = rrt.plan(
                    JointConfiguration(ARM, problem.start), JointConfiguration(ARM, problem.goal)
                )
                path = PathShortcutter(self.scene, short).shortcut(path)
                Q = np.array(path.positions)
            except RuntimeError:
                Q = np.zeros((0, 7))
            t2 = time.perf_counter()
        finally:
            for name in added:
                self.scene.removeGeometry(name)
        solved = len(Q) >= 2
        return solved, t2 - t0, t2 - t1, Q[:, :7] if solved else Q
