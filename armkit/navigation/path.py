"""NavPath: what every navigation planner's ``query`` returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class NavPath:
    """A planned path on a grid.

    Attributes:
        success: A path from start to goal was found.
        reason: "planned", or why not ("no path: ...").
        cells: (N, 2) int cells in x-y (column, row) order, start first (empty on failure).
        points: (N, 2) cell centres in world coordinates [m].
        cost: Length [m]: one cell size per straight step, sqrt(2) per diagonal one (inf on
            failure).
        expanded: Cells (or roadmap nodes) the planner expanded.
        poses: SE2 poses along the path, for the car-like planners (else empty).
    """

    success: bool
    reason: str
    cells: np.ndarray
    points: np.ndarray
    cost: float
    expanded: int
    poses: tuple[Any, ...] = field(default=())


def from_cells(grid: Any, cells: list[tuple[int, int]], expanded: int) -> NavPath:
    """The NavPath through ``cells`` on ``grid``, its cost summed over the steps."""
    c = np.array(cells, dtype=int).reshape(-1, 2)
    steps = np.abs(np.diff(c, axis=0))
    cost = float(np.sum(np.where(steps.sum(axis=1) == 2, np.sqrt(2.0), 1.0))) * grid.cell_size
    return NavPath(True, "planned", c, grid.cell_to_world(c), cost, int(expanded))


def failure(reason: str, expanded: int) -> NavPath:
    """A NavPath that found nothing."""
    empty = np.zeros((0, 2))
    return NavPath(False, reason, empty.astype(int), empty, float("inf"), int(expanded))
