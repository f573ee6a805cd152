r"""Base placement: where to put an arm on the floor so that it reaches a set of task poses.

The floor poses of the base, :math:`T_{wb} = \mathrm{Trans}(x, y, 0)\,R_z(\psi)`, are scored
on a grid around the tasks (x and y at half the map's resolution, within the arm's reach of the
tasks' centroid; ``n_yaw`` headings) with the reachability map: the score of a base is the
sum over the task poses of the map's index at the task position seen from the base,
:math:`T_{wb}^{-1} p_{task}` (the inverse-reachability idea of Reuleaux, on positions). The
best ``CHECKED x n_candidates`` by score (the score ignores the tasks' orientations, so it is
only a screen) are then checked by IK of every task pose in the base frame,
:math:`T_{wb}^{-1} T_{task}`, ranked by how many they reach, then by score, and the best
``n_candidates`` returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInput
from ..spatial import SE3

#: IK-checked bases per returned candidate (the score is a position-only screen).
CHECKED = 5


@dataclass(frozen=True)
class BaseCandidate:
    """A candidate base pose.

    Attributes:
        base: T_world_base on the floor (SE3).
        reached: Task poses its IK check reached.
        score: Sum of the reachability indices of the task positions seen from the base.
    """

    base: SE3
    reached: int
    score: float


def base_placement(
    robot: Any,
    task_poses: list[SE3],
    *,
    rmap: Any = None,
    n_candidates: int = 10,
    n_yaw: int = 16,
    resolution: float | None = None,
    rng: int = 0,
) -> list[BaseCandidate]:
    """Base poses on the floor ranked best first (see the module docstring).

    Args:
        robot: The :class:`~armkit.Robot`.
        task_poses: SE3 task poses in world coordinates.
        rmap: A :class:`ReachabilityMap` of the robot (default: one at 0.15 m, 16 directions).
        n_candidates: Candidates checked by IK and returned.
        n_yaw: Base headings tried.
        resolution: Spacing of the x-y grid [m] (default: half the map's).
        rng: Int seed of the IK checks (task k with seed rng + k).

    Raises:
        InvalidInput: No task poses, or bad numbers.
    """
    from .reachability import reachability_map

    tasks = list(task_poses)
    if not tasks or not all(isinstance(T, SE3) for T in tasks):
        raise InvalidInput("task_poses must be a non-empty list of SE3 poses")
    for name, v, hi in (("n_candidates", n_candidates, 10_000), ("n_yaw", n_yaw, 3600)):
        if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or not 1 <= v <= hi:
            raise InvalidInput(f"{name} must be an integer in [1, {hi}], got {v!r}")
    if rmap is None:
        rmap = reachability_map(robot, resolution=0.15, n_orientations=16, progress=False)
    step = float(resolution or 0.5 * rmap.resolution)
    P = np.array([T.translation for T in tasks])
    centre, reach = P.mean(axis=0), rmap.extent
    xs = np.arange(centre[0] - reach, centre[0] + reach + 1e-9, step)
    ys = np.arange(centre[1] - reach, centre[1] + reach + 1e-9, step)
    scored = []
    for psi in np.arange(n_yaw) * (2.0 * math.pi / n_yaw):
        c, s = math.cos(psi), math.sin(psi)
        for x in xs:
            for y in ys:
                d = P - np.array([x, y, 0.0])  # task positions in the base frame: Rz(-psi) d
                local = np.c_[c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]]
                score = float(sum(rmap.index_at(p) for p in local))
                if score > 0:
                    scored.append((score, x, y, psi))
    scored.sort(key=lambda t: -t[0])
    out = []
    for score, x, y, psi in scored[: CHECKED * int(n_candidates)]:
        base = SE3.Trans(x, y, 0.0) @ SE3.Rz(psi)
        inv = base.inverse()
        reached = sum(
            bool(robot.ik(inv @ T, rng=int(rng) + k).success) for k, T in enumerate(tasks)
        )
        out.append(BaseCandidate(base, reached, score))
    out.sort(key=lambda b: (-b.reached, -b.score))
    return out[: int(n_candidates)]
