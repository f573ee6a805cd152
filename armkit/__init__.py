"""armkit: robot-arm kinematics on Pinocchio, with a mobile-robot / estimation companion.

The pose types (:class:`SO3`, :class:`SE3`, :class:`SE2`) and the errors are imported eagerly;
everything that needs a heavy dependency (Pinocchio, qpsolvers, Ruckig, Meshcat, matplotlib) is
imported on first use, so ``import armkit`` stays fast.

Conventions: SI units and radians; twists and Jacobian rows ``[v; ω]``; RPY is
``Rz(yaw) Ry(pitch) Rx(roll)``; ``T_a_b`` maps points in frame b into frame a.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from . import errors, spatial
from .errors import (
    ArmkitError,
    FrameNotFound,
    InvalidInput,
    ModelError,
    NativeBuildError,
    NotSupported,
    RobotNotFound,
    SingularityError,
    SolverError,
    StorageError,
    TrajectoryError,
)
from .spatial import SE2, SE3, SO3

if TYPE_CHECKING:  # what the lazy names below are, for editors and type checkers
    from .collision import Scene
    from .ik import IKResult
    from .models.dh import DHLink, DHRobot
    from .models.model import KinematicModel
    from .robot import Robot
    from .trajectory import Trajectory
    from .viz import Viewer

__version__ = "0.1.0"

# name -> module that defines it; imported on first attribute access (PEP 562).
_LAZY: dict[str, str] = {
    "Robot": ".robot",
    "DHLink": ".models.dh",
    "DHRobot": ".models.dh",
    "KinematicModel": ".models.model",
    "IKResult": ".ik",
    "Trajectory": ".trajectory",
    "Viewer": ".viz",
    "Scene": ".collision",
}

__all__ = [
    "SE2",
    "SE3",
    "SO3",
    "ArmkitError",
    "DHLink",
    "DHRobot",
    "FrameNotFound",
    "IKResult",
    "InvalidInput",
    "KinematicModel",
    "ModelError",
    "NativeBuildError",
    "NotSupported",
    "Robot",
    "RobotNotFound",
    "Scene",
    "SingularityError",
    "SolverError",
    "StorageError",
    "Trajectory",
    "TrajectoryError",
    "Viewer",
    "__version__",
    "errors",
    "spatial",
]


def __getattr__(name: str) -> Any:
    if name in (
        "trajectory",
        "mobile",
        "estimation",
        "viz",
        "ik",
        "kinematics",
        "models",
        "collision",
        "planning",
        "navigation",
        "workspace",
        "course",
    ):
        value = importlib.import_module(f".{name}", __name__)
        globals()[name] = value
        return value
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'armkit' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
