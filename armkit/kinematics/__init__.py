"""Kinematics as functions of a :class:`~armkit.models.model.KinematicModel`.

``Robot`` methods are thin wrappers over these.
"""

from .forward import fk, fk_batch, fk_frames
from .jacobians import jacobian, jacobian_analytical, jacobian_batch, jacobian_dot, rate_matrix
from .measures import Ellipsoid, manipulability, velocity_ellipsoid

__all__ = [
    "Ellipsoid",
    "fk",
    "fk_batch",
    "fk_frames",
    "jacobian",
    "jacobian_analytical",
    "jacobian_batch",
    "jacobian_dot",
    "manipulability",
    "rate_matrix",
    "velocity_ellipsoid",
]
