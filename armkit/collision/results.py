"""The collision module's result types (a leaf: every checker returns them)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Distance:
    """The result of :meth:`CollisionModel.distance`.

    Attributes:
        distance: The smallest distance [m] (inf when nothing is checked).
        pair: The (link or object, link or object) names of that pair.
        points: (2, 3) witness points in world axes, one on each of the pair [m].
    """

    distance: float
    pair: tuple[str, str]
    points: np.ndarray
