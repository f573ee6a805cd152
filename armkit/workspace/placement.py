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

from .._typing import RNGLike
from .._validation import as_count, as_scalar, as_seed
from ..errors import InvalidInput
from ..ik.path import as_targets
from ..robot import Robot
from ..spatial import SE3
from .reachability import ReachabilityMap, reachability_map

#: IK-checked bases per returned candidate (the score is a position-only screen).
CHECKED = 5
#: The most x-y base positions scored per heading.
MAX_BASES = 250_000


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
    rng: RNGLike = 0,
) -> list[BaseCandidate]:
    """Base poses on the floor ranked best first (see the module docstring).

    Args:
        robot: The :class:`~armkit.Robot`.
        task_poses: SE3 task poses in world coordinates.
        rmap: A :class:`ReachabilityMap` of the robot (default: one at 0.15 m, 16 directions).
        n_candidates: Candidates checked by IK and returned.
        n_yaw: Base headings tried.
        resolution: Spacing of the x-y grid [m] (default: half the map's).
        rng: Seed (int), Generator (one seed is drawn from it) or None (0) of the IK
            checks (task k with seed rng + k).

    Raises:
        InvalidInput: Not a Robot, no task poses, not a map (or a map of another robot), a
            grid of more than ``MAX_BASES`` positions, or bad numbers.
    """
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be an armkit Robot, got {type(robot).__name__}")
    tasks = as_targets(task_poses, "task_poses")
    if rmap is not None and not isinstance(rmap, ReachabilityMap):
        raise InvalidInput(f"rmap must be a ReachabilityMap or None, got {type(rmap).__name__}")
    seed = as_seed(rng)
    if resolution is not None:
        resolution = as_scalar(resolution, "resolution")
        if not 1e-3 <= resolution <= 10.0:
            raise InvalidInput(f"resolution must be in [0.001, 10] m, got {resolution:g}")
    n_candidates, n_yaw = as_count(n_candidates, "n_candidates"), as_count(n_yaw, "n_yaw", 3600)
    if rmap is None:
        rmap = reachability_map(robot, resolution=0.15, n_orientations=16, progress=False)
    elif rmap.meta.get("robot", robot.name) != robot.name:
        raise InvalidInput(f"rmap is a map of {rmap.meta['robot']!r}, not of {robot.name!r}")
    step = float(resolution or 0.5 * rmap.resolution)
    P = np.array([T.translation for T in tasks])
    centre, reach = P.mean(axis=0), rmap.extent
    xs = np.arange(centre[0] - reach, centre[0] + reach + 1e-9, step)
    ys = np.arange(centre[1] - reach, centre[1] + reach + 1e-9, step)
    if len(xs) * len(ys) > MAX_BASES:
        raise InvalidInput(
            f"resolution {step:g} m gives {len(xs) * len(ys):,} base positions (at most "
            f"{MAX_BASES:,}); use a coarser resolution"
        )
    X, Y = (a.ravel() for a in np.meshgrid(xs, ys, indexing="ij"))
    scored = []
    for psi in np.arange(n_yaw) * (2.0 * math.pi / n_yaw):
        c, s = math.cos(psi), math.sin(psi)
        dx, dy = P[None, :, 0] - X[:, None], P[None, :, 1] - Y[:, None]  # (bases, tasks)
        local = np.stack([c * dx + s * dy, -s * dx + c * dy, np.broadcast_to(P[:, 2], dx.shape)])
        score = rmap.index_at(local.reshape(3, -1).T).reshape(dx.shape).sum(axis=1)
        scored += [(float(score[b]), X[b], Y[b], psi) for b in np.flatnonzero(score > 0)]
    scored.sort(key=lambda t: -t[0])
    out = []
    for score, x, y, psi in scored[: CHECKED * int(n_candidates)]:
        base = SE3.Trans(x, y, 0.0) @ SE3.Rz(psi)
        inv = base.inverse()
        reached = sum(bool(robot.ik(inv @ T, rng=seed + k).success) for k, T in enumerate(tasks))
        out.append(BaseCandidate(base, reached, score))
    out.sort(key=lambda b: (-b.reached, -b.score))
    return out[: int(n_candidates)]


def plot_placement(candidates: list[BaseCandidate], task_poses: list[SE3], ax: Any = None) -> Any:
    """Top view of base-placement candidates and the task poses; returns the axes.

    Each candidate is an arrow along its base's x axis, labelled with its rank and
    ``reached/total``; the best is drawn larger, in red.

    Raises:
        InvalidInput: No candidates, or not base_placement's candidates and SE3 task poses.
    """
    import matplotlib.pyplot as plt

    candidates, tasks = check_candidates(candidates, task_poses)
    if ax is None:
        _, ax = plt.subplots(figsize=(5.5, 5.5))
    P = np.array([T.translation for T in tasks]).reshape(-1, 3)
    ax.plot(P[:, 0], P[:, 1], "x", color="black", ms=9, mew=2, label="task poses")
    for rank, c in reversed(list(enumerate(candidates))):  # the best drawn last, on top
        x, y = c.base.translation[:2]
        ux, uy = c.base.rotation.as_matrix()[:2, 0]
        best = rank == 0
        ax.arrow(x, y, 0.15 * ux, 0.15 * uy, width=0.02 if best else 0.008,
                 color="tab:red" if best else "tab:blue", length_includes_head=True)  # fmt: skip
        ax.annotate(f"{rank + 1}: {c.reached}/{len(P)}", (x, y), textcoords="offset points",
                    xytext=(4, -12), fontsize=8)  # fmt: skip
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("base candidates (rank: tasks reached)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right")
    return ax


def check_candidates(
    candidates: object, task_poses: object
) -> tuple[list[BaseCandidate], list[SE3]]:
    """:func:`base_placement`'s candidates (non-empty) and the task poses, as lists.

    Raises:
        InvalidInput: Not lists, no candidates, or not BaseCandidates and SE3 poses.
    """
    if isinstance(candidates, (str, bytes)) or isinstance(task_poses, (str, bytes)):
        raise InvalidInput("candidates and task_poses must be lists, not strings")
    try:
        cands, tasks = list(candidates), list(task_poses)  # type: ignore[call-overload]
    except TypeError as e:
        raise InvalidInput(f"candidates and task_poses must be lists: {e}") from e
    if not cands:
        raise InvalidInput("candidates is empty: base_placement found no base")
    if not all(isinstance(c, BaseCandidate) for c in cands):
        raise InvalidInput("candidates must be the BaseCandidate list base_placement returns")
    if not all(isinstance(T, SE3) for T in tasks):
        raise InvalidInput("task_poses must be a list of SE3 poses")
    return cands, tasks
