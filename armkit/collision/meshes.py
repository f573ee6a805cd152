"""Reading coal's triangle meshes as arrays (a leaf: the sphere fitting and the hulls use it)."""

from __future__ import annotations

from typing import Any

import numpy as np


def mesh_arrays(g: Any) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (V, 3), triangles (T, 3) vertex indices) of a coal triangle mesh."""
    V = np.asarray(g.vertices(), dtype=float)
    T = np.array([[g.tri_indices(i)[k] for k in range(3)] for i in range(g.num_tris)])
    return V, T.reshape(-1, 3)
