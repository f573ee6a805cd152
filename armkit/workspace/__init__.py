"""Workspace analyses at scale, and the batch back ends they run on (serial, processes, Dask).

See :mod:`armkit.workspace.reachability` and :mod:`armkit.workspace.backends`.
"""

from .backends import BACKENDS, run_chunks
from .placement import BaseCandidate, base_placement, plot_placement
from .reachability import ReachabilityMap, orientation_set, reachability_map, sphere_directions

__all__ = [
    "BACKENDS",
    "BaseCandidate",
    "ReachabilityMap",
    "base_placement",
    "orientation_set",
    "plot_placement",
    "reachability_map",
    "run_chunks",
    "sphere_directions",
]
