r"""Path shortcutting: fewer, straighter joint-space segments through the planner's waypoints.

Two passes, each edge accepted only when the motion check certifies it free:

1. **Greedy** (string pulling): from the first waypoint, jump to the farthest later waypoint
   the straight segment reaches, and repeat from there. At most :math:`K(K-1)/2` edge checks
   for K waypoints; a blocked long edge usually fails within its first few states (the checks
   run from the middle outwards).
2. **Random shortcuts** (Geraerts and Overmars, 2007, "Creating high-quality paths for motion
   planning"; OMPL's ``shortcutPath``): pick two points at random along the path, by arc
   length, and replace the stretch between them by the straight segment if that is free and
   shorter. A fixed number of attempts from the plan's seed, so equal seeds give equal paths.

OMPL's full ``simplifySolution`` adds B-spline smoothing on top, which cuts a path into many
short edges and costs more than the planning itself (benchmarks/RESULTS.md); the Ruckig timing
blends through the waypoints instead.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Edge = Callable[[np.ndarray, np.ndarray], bool]


def greedy(path: np.ndarray, free: Edge) -> np.ndarray:
    """The waypoints kept by string pulling (the first and last always)."""
    keep = [0]
    i, last = 0, len(path) - 1
    while i < last:
        j = last
        while j > i + 1 and not free(path[i], path[j]):
            j -= 1
        keep.append(j)
        i = j
    return path[keep]


def random_shortcuts(
    path: np.ndarray, free: Edge, rng: np.random.Generator, attempts: int = 10
) -> np.ndarray:
    """``attempts`` random shortcuts between points on the path (see the module docstring)."""
    for _ in range(attempts):
        if len(path) < 3:
            break
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        t0, t1 = np.sort(rng.uniform(0.0, arc[-1], 2))
        i, j = np.searchsorted(arc, [t0, t1], side="right") - 1
        if j <= i:  # both points on one segment: nothing to gain
            continue
        a, b = _at(path, arc, i, t0), _at(path, arc, j, t1)
        if np.linalg.norm(b - a) >= t1 - t0 - 1e-9 or not free(a, b):
            continue
        path = np.vstack([path[: i + 1], a, b, path[j + 1 :]])
        path = _dedupe(path)
    return path


def _at(path: np.ndarray, arc: np.ndarray, i: int, t: float) -> np.ndarray:
    """The point at arc length t on segment i."""
    span = arc[i + 1] - arc[i]
    u = 0.0 if span <= 0.0 else (t - arc[i]) / span
    return path[i] + u * (path[i + 1] - path[i])


def _dedupe(path: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Drop waypoints equal to the one before them."""
    keep = np.r_[True, np.linalg.norm(np.diff(path, axis=0), axis=1) > tol]
    return path[keep]
