"""OMPL's process-wide state, held by one search at a time.

OMPL seeds every planner's generator from one process-wide seed sequence
(``ompl.util.RNG.setSeed``) and keeps one log level. :func:`session` holds both for one
search, under one lock shared by :mod:`armkit.planning` and :mod:`armkit.navigation`, so that
a seed gives the same plan whatever other threads plan meanwhile.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator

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
