"""The result record of IK along a path (:func:`armkit.ik.ik_path`).

Apart from :mod:`armkit.ik.result` so that a robot's first ``robot.ik`` does not build it (a
dataclass costs most of a millisecond to create), like the path solver it belongs to.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .result import IKResult


@dataclass(frozen=True)
class IKPathResult:
    """IK along a sequence of poses, each solve warm-started from the previous solution.

    Attributes:
        q: (N, nq) joint coordinates, one row per pose.
        success: (N,) bool, per pose.
        results: The per-pose :class:`IKResult`.
        jumps: Indices k where ``max|q[k] - q[k-1]|`` exceeds ``jump_threshold`` (a branch
            change or a discontinuity a controller cannot follow).
        jump_threshold: The threshold used [rad or m].
        collision_index: With a scene: the first pose whose every solution was in collision,
            or None.
        collision_pairs: The colliding pairs at that pose's returned q.
    """

    q: np.ndarray
    success: np.ndarray
    results: tuple[IKResult, ...] = field(repr=False)
    jumps: tuple[int, ...]
    jump_threshold: float
    collision_index: int | None = None
    collision_pairs: tuple[tuple[str, str], ...] = ()

    @property
    def all_success(self) -> bool:
        """True if every pose was solved."""
        return bool(np.all(self.success))
