r"""Convex hulls of nearly convex collision meshes: a faster, conservative checking geometry.

coal tests two convex shapes with GJK/EPA on their vertices, but a triangle mesh through a
bounding-volume hierarchy of its triangles -- and with a security margin (the clearance
tests of :mod:`armkit.collision.motion`) that traversal costs about three times more (27 µs
against 10 µs per Panda configuration among twelve obstacles, benchmarks/planning.py).

Many arms ship convex collision meshes already (the Panda's are: every vertex is on the hull
and the hull's volume exceeds the mesh's by under 0.04 %). For a closed mesh whose volume is
at least ``CONVEX_RATIO`` of its hull's, this module substitutes the hull (qhull, through
coal's ``buildConvexHull``). The hull contains the mesh, so a state free on the hulls is
free on the meshes, and a margin cleared on the hulls is cleared on the meshes; a collision
found on the hulls is confirmed on the meshes, which remain the truth
(:meth:`armkit.collision.CollisionModel._first_hit`). Concave meshes, primitives and open
meshes are kept as they are.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from .spheres import mesh_arrays

#: A closed mesh at least this fraction of its hull's volume is checked as its hull.
CONVEX_RATIO = 0.99


def _closed(T: np.ndarray) -> bool:
    """Closed and consistently wound: every directed edge once, and its reverse once.

    (Only then is the divergence-theorem volume the enclosed volume.)
    """
    e = np.vstack([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    if not len(T) or len(np.unique(e, axis=0)) != len(e):
        return False
    forward = {tuple(x) for x in e.tolist()}
    return all((b, a) in forward for a, b in forward)


def _volume(V: np.ndarray, T: np.ndarray) -> float:
    """The enclosed volume of a closed triangle mesh (divergence theorem)."""
    a, b, c = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    return abs(float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum())) / 6.0


def hull_of(g: Any) -> Any | None:
    """The convex hull (a coal ``Convex``) of a nearly convex closed mesh, else None."""
    if not (hasattr(g, "num_tris") and hasattr(g, "buildConvexHull")) or g.num_tris < 4:
        return None
    V, T = mesh_arrays(g)
    if not _closed(T):
        return None
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull_volume = float(ConvexHull(V).volume)
    except (QhullError, ValueError):  # flat or degenerate
        return None
    if hull_volume <= 0.0 or _volume(V, T) < CONVEX_RATIO * hull_volume:
        return None
    g.buildConvexHull(False, "Qt")
    return g.convex


def fast_geometry(geom: Any, cache: dict[int, Any], shared: int) -> tuple[Any, bool]:
    """(a GeometryModel with nearly convex meshes as hulls and the same pairs, any replaced).

    The first ``shared`` objects are the robot's own (first in every scene's model too):
    their hulls (or None) are kept in ``cache`` by index.
    """
    fast = pin.GeometryModel()
    replaced = False
    for k, o in enumerate(geom.geometryObjects):
        hull = _cached_hull(cache, k, o.geometry) if k < shared else hull_of(o.geometry)
        if hull is not None:
            o = o.copy()
            o.geometry = hull
            replaced = True
        fast.addGeometryObject(o)
    for pair in geom.collisionPairs:
        fast.addCollisionPair(pair)
    return fast, replaced


def robot_hulls(cm: Any) -> list[Any | None]:
    """The hull (or None) of each robot geometry of a collision model, cached on it."""
    objects = cm.geometry.geometryObjects
    return [_cached_hull(cm._hulls, k, o.geometry) for k, o in enumerate(objects)]


def _cached_hull(cache: dict[int, Any], k: int, geometry: Any) -> Any | None:
    """:func:`hull_of` the robot's k-th geometry, computed once per collision model."""
    if k not in cache:
        cache[k] = hull_of(geometry)
    return cache[k]
