"""The reachability map's chunk function, and the execution back ends it runs on.

The back ends themselves (this process, a process pool, Dask: :func:`run_chunks`) live in
:mod:`armkit._parallel`, below every layer that runs batches; they are re-exported here, where
the workspace guide documents them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._parallel import BACKENDS, CHUNK_MAX, CHUNK_MIN, QUIET_WORKERS, chunk_size, run_chunks
from ..ik.copies import copy_within_limits
from ..ik.numerical import solve_ik
from ..kinematics.measures import manipulability
from ..models.model import worker_model
from ..spatial import SE3

__all__ = [
    "BACKENDS",
    "CHUNK_MAX",
    "CHUNK_MIN",
    "QUIET_WORKERS",
    "chunk_size",
    "reach_chunk",
    "run_chunks",
]


def reach_chunk(init: dict[str, Any], requests: Sequence[int]) -> list:
    """Reachability of one chunk of map requests: (reached, best manipulability or NaN).

    Request k is voxel i = k // N, rotation j = k % N (N rotations): the tool at
    ``rotations[j]`` at the centre of voxel i of the n^3 grid (as
    :func:`~armkit.workspace.reachability.voxel_centers`), solved with seed ``rng + k``. A
    chunk is these integers, not the poses, so it costs 8 bytes a request to ship.

    Where the robot has a closed form its answer is exact and immediate: reached if some
    solution lies inside the limits (the best manipulability among them). Otherwise the
    numerical IK decides (``options``: ``max_restarts`` bounds what an unreachable pose
    costs).
    """
    km = worker_model(init["model"])
    solver = init["analytic"]  # the robot's closed-form solver (a rebuilt model has no DH)
    rotations, options, base = init["rotations"], init["options"], int(init["rng"])
    n, res, ext = int(init["n"]), float(init["resolution"]), float(init["extent"])
    out = []
    for k in requests:
        i, j = divmod(int(k), len(rotations))
        centre = (np.array(np.unravel_index(i, (n, n, n)), dtype=float) + 0.5) * res - ext
        pose = SE3._trusted_rt(rotations[j], centre)
        if solver is not None:  # one copy per solution: the copies share their kinematics
            qs = [c for s in solver(pose) if (c := copy_within_limits(km, s.q)) is not None]
        else:
            res_ik = solve_ik(km, pose, None, **{**options, "rng": base + int(k)})
            qs = [res_ik.q] if res_ik.success else []
        best = max((float(manipulability(km, q)) for q in qs), default=math.nan)
        out.append((bool(qs), best))
    return out
