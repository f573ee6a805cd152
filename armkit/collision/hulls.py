r"""Convex hulls of nearly convex collision meshes: the shapes the compiled kernel's GJK runs on.

GJK (:mod:`armkit.collision.narrow`) bounds the distance of two convex shapes from their
support points; a triangle mesh is not convex, but many arms ship meshes that are (the
Panda's are: every vertex is on the hull and the hull's volume exceeds the mesh's by under
0.04 %). For a closed mesh whose volume is at least ``CONVEX_RATIO`` of its hull's, this
module gives the hull (qhull, through coal's ``buildConvexHull``). The hull contains the
mesh, so a pair GJK finds a margin apart on the hulls is that far apart on the meshes; any
other verdict is left to coal on the meshes, which remain the truth. Concave meshes,
primitives and open meshes get no hull (GJK leaves them to coal).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .meshes import mesh_arrays

#: A closed mesh at least this fraction of its hull's volume gets its hull for GJK.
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


def robot_hulls(cm: Any) -> list[Any | None]:
    """The hull (or None) of each robot geometry of a collision model, computed once.

    Kept in ``cm.cache["hulls.by_geometry"]`` (geometry index -> hull).
    """
    cache = cm.cache.setdefault("hulls.by_geometry", {})
    objects = cm.geometry.geometryObjects
    for k, o in enumerate(objects):
        if k not in cache:
            cache[k] = hull_of(o.geometry)
    return [cache[k] for k in range(len(objects))]
