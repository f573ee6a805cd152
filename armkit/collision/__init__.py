"""Collision checking on the robot's URDF collision geometry (coal, through Pinocchio).

The only package that uses coal's collision queries. Part 1 of issue 13: the robot's
self-collision model (:class:`CollisionModel`, ``robot.collision``); scenes, distances, a
sphere model and planning build on it.
"""

from .model import CollisionModel, PairsRemoved

__all__ = ["CollisionModel", "PairsRemoved"]
