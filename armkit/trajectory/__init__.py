"""Trajectories in true seconds: Ruckig-timed joint and Cartesian motion, and classic profiles.

``ruckig`` is imported only by :mod:`armkit.trajectory.ruckig_`.
"""

from .cartesian_space import CartesianTrajectory, cartesian
from .core import Trajectory, concatenate, time_grid
from .joint_space import joint, quintic, trapezoidal

__all__ = [
    "CartesianTrajectory",
    "Trajectory",
    "cartesian",
    "concatenate",
    "joint",
    "quintic",
    "time_grid",
    "trapezoidal",
]
