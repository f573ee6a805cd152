"""Robot descriptions: DH tables, DH -> URDF, the Pinocchio model wrapper, bundled robots.

Importing this package does not import Pinocchio or yourdfpy; they load on first use.
"""

from .dh import DHLink, DHRobot
from .library import BUNDLED
from .model import KinematicModel

__all__ = ["BUNDLED", "DHLink", "DHRobot", "KinematicModel"]
