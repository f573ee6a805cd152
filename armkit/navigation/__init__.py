"""Mobile-robot navigation on occupancy grids (Corke, *RVC*, ch. 5).

Every planner is built on an :class:`OccupancyGrid` and answers ``query(start, goal)`` with a
:class:`NavPath` (cells in x-y order, points in metres, cost, cells expanded).
"""

from .astar import AStarPlanner
from .bug2 import Bug2
from .distance_transform import DistanceTransformPlanner
from .dstar_lite import DStarLitePlanner
from .follow import Drive, drive
from .grid import OccupancyGrid
from .maps import house, rvc_house
from .path import NavPath
from .prm import PRMPlanner
from .rrt import RRTPlanner

__all__ = [
    "AStarPlanner",
    "Bug2",
    "DStarLitePlanner",
    "DistanceTransformPlanner",
    "Drive",
    "NavPath",
    "OccupancyGrid",
    "PRMPlanner",
    "RRTPlanner",
    "drive",
    "house",
    "rvc_house",
]
