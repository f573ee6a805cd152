"""Collision checking on the robot's URDF collision geometry (coal, through Pinocchio).

The only package that uses coal's collision queries: the robot's self-collision model
(:class:`CollisionModel`, ``robot.collision``) and scenes of obstacles (:class:`Scene`);
distances, a sphere model and planning build on them.
"""

from .model import CollisionModel, PairsRemoved
from .motion import MotionCheck
from .results import Distance
from .scene import Scene, SceneObject

__all__ = ["CollisionModel", "Distance", "MotionCheck", "PairsRemoved", "Scene", "SceneObject"]
