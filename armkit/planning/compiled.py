r"""RRT-Connect and the shortcuts compiled, on the sphere checker: no Python in their loops.

OMPL's Python bindings call back into Python for every state and every edge, and those calls
cost more than the checks themselves (benchmarks/RESULTS.md). ``native/rrtconnect.h`` runs
the same algorithm as OMPL's ``RRTConnect`` (Kuffner and LaValle, 2000) in C++, and the
sphere kernel's ``Checker.rrtconnect`` binds it to the checks :mod:`armkit.collision.motion`
makes: every new state climbs the same margin ladder, every edge is certified by the same
bisection, and only the states the spheres and GJK leave undecided call back into Python, for
coal on the meshes. Each tree node keeps the margin it was certified by, so an edge from it
starts from that certificate.

The joint box is the one given to OMPL, the extension step its own
(:data:`armkit.planning.planner.STEP_FRACTION`); its random numbers are its own (xoshiro256**,
seeded from the plan's generator), so the plans differ from OMPL's but are equal for equal
seeds, on every platform.

The shortcuts are :mod:`armkit.planning.shortcut`'s two passes (``native/shortcut.h``),
their random draws from the same xoshiro256** (another seed from the plan's generator).

Only where the sphere kernel is compiled (held parts are in it: :mod:`armkit.collision.held`);
elsewhere both return None and the planner runs OMPL and the Python passes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..collision.checks import Checks
from ..collision.motion import _tests


def rrtconnect(
    checks: Checks,
    qs: np.ndarray,
    goals: list[np.ndarray],
    box: tuple[np.ndarray, np.ndarray],
    step: float,
    seed: int,
    seconds: float,
    resolution: float,
    *,
    domain: tuple[float, float, float] = (0.0, 0.0, 0.0),
    balance: bool = False,
) -> tuple[np.ndarray, int, bool] | None:
    """(path (K, nq), checks, solved) of a compiled RRT-Connect search, or None (no kernel).

    ``qs`` and ``goals`` are free and inside ``box`` (lo, hi), the joint box sampled; ``step``
    [rad] is the extension step; the search stops after ``seconds``. ``domain`` (radius [rad],
    least radius [rad], alpha) turns on the dynamic domain (radius 0: off), ``balance`` the
    balanced trees (both in native/rrtconnect.h).
    """
    found = _kernel(checks, resolution)
    if found is None:
        return None
    checker, weights, ladder = found
    lo, hi = (np.ascontiguousarray(b, dtype=float) for b in box)
    G = np.ascontiguousarray(np.array(goals, dtype=float))
    solved, path, count, _nodes = checker.rrtconnect(
        np.ascontiguousarray(qs, dtype=float),
        G,
        lo,
        hi,
        weights,
        step,
        seed,
        seconds,
        *ladder,
        domain=tuple(float(x) for x in domain),
        balance=bool(balance),
    )
    return np.array(path), int(count), bool(solved)


def shortcut(
    checks: Checks, path: np.ndarray, seed: int, attempts: int, seconds: float, resolution: float
) -> tuple[np.ndarray, int] | None:
    """(path, checks) of the compiled shortcut passes, or None (no kernel).

    Greedy string pulling, then ``attempts`` random shortcuts drawn from ``seed``; no new edge
    is tried after ``seconds`` (each counts as blocked, the path keeps the edges it has).
    """
    found = _kernel(checks, resolution)
    if found is None:
        return None
    checker, weights, ladder = found
    out, count = checker.shortcut(
        np.ascontiguousarray(path, dtype=float), weights, seed, attempts, seconds, *ladder
    )
    return np.array(out), int(count)


def _kernel(checks: Checks, resolution: float) -> tuple[Any, np.ndarray, tuple] | None:
    """(the sphere Checker, the motion bound's weights, its ladder's arguments), or None."""
    t = _tests(checks, resolution)
    if t.ladder is None:
        return None
    checker, ladder = t.ladder
    return checker, np.ascontiguousarray(t.weights, dtype=float), ladder
