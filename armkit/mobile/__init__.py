"""Mobile robots: vehicle models, controllers, landmark maps and sensors (SE2 poses)."""

from .controllers import (
    Controller,
    FollowLine,
    MoveToPoint,
    MoveToPose,
    PurePursuit,
    SimulationResult,
    simulate,
)
from .sensors import CompassSensor, LandmarkMap, RangeBearingSensor
from .vehicles import Bicycle, DifferentialDrive, Fv, Fx, Unicycle, Vehicle, f

__all__ = [
    "Bicycle",
    "CompassSensor",
    "Controller",
    "DifferentialDrive",
    "FollowLine",
    "Fv",
    "Fx",
    "LandmarkMap",
    "MoveToPoint",
    "MoveToPose",
    "PurePursuit",
    "RangeBearingSensor",
    "SimulationResult",
    "Unicycle",
    "Vehicle",
    "f",
    "simulate",
]
