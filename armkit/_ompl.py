"""OMPL's process-wide state, held by one search at a time, and the setup of a search.

The OMPL boilerplate :mod:`armkit.planning` and :mod:`armkit.navigation` share: the session
below, box bounds and a ``SimpleSetup`` with armkit's validity checks.

OMPL seeds every planner's generator from one process-wide seed sequence
(``ompl.util.RNG.setSeed``) and keeps one log level. :func:`session` holds both for one
search, under one lock shared by :mod:`armkit.planning` and :mod:`armkit.navigation`, so that
a seed gives the same plan whatever other threads plan meanwhile.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

_LOCK = threading.Lock()


@contextlib.contextmanager
def session(seed: int) -> Iterator[None]:
    """OMPL quiet and seeded for one search; no other thread's search runs meanwhile.

    Create the search's OMPL objects inside the block: their generators are seeded from
    ``seed`` as they are made.
    """
    from ompl import util as ou

    with _LOCK:
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LogLevel.LOG_NONE)
        try:
            ou.RNG.setSeed(seed)
            yield
        finally:
            ou.setLogLevel(level)


def box_bounds(lo: Sequence[float] | np.ndarray, hi: Sequence[float] | np.ndarray) -> Any:
    """OMPL's ``RealVectorBounds`` of the box ``[lo, hi]``."""
    from ompl import base as ob

    bounds = ob.RealVectorBounds(len(lo))
    for i, (low, high) in enumerate(zip(lo, hi, strict=True)):
        bounds.setLow(i, float(low))
        bounds.setHigh(i, float(high))
    return bounds


def simple_setup(
    space: Any, valid: Callable[[Any], bool], motion: Callable[[Any, Any], bool]
) -> tuple[Any, Any]:
    """OMPL's ``SimpleSetup`` on ``space`` with a state and a motion validity check.

    ``valid(state)`` says whether a state is free; ``motion(s1, s2)`` whether the motion from
    a tree state ``s1`` (valid) to ``s2`` is, ``s2`` included (RRT-Connect leaves it to this
    check). Only the two-state ``checkMotion`` is provided: the bindings never fill the
    ``lastValid`` of the other one.

    Returns:
        ``(ss, validator)``: keep ``validator`` referenced until the search is over (OMPL
        holds it by a pointer the bindings do not own), then ``ss.clear()``.
    """
    from ompl import base as ob
    from ompl import geometric as og

    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1: Any, s2: Any) -> bool:
            return motion(s1, s2)

    ss.setStateValidityChecker(valid)
    validator = Motion(si)
    si.setMotionValidator(validator)
    return ss, validator
