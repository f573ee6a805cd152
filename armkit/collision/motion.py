r"""Motion checks: is the straight joint-space segment between two configurations free?

The segment :math:`q(s) = q_a + s (q_b - q_a)`, :math:`s \in [0, 1]`, is checked at states close
enough that no point of the robot (or of a part it holds) moves more than ``resolution``
metres between two checked states. A revolute joint j turned by :math:`\Delta q_j` moves a
point at distance :math:`d` from its axis by at most :math:`d\,|\Delta q_j|`, and a prismatic
joint by :math:`|\Delta q_j|`; summed over the joints (triangle inequality) a point moves at
most :math:`\sum_j r_j |\Delta q_j|`, where :math:`r_j` bounds the distance from joint j's
origin to any geometry beyond it: the lengths of the joint placements from j to the geometry's
body plus the geometry's own bounding radius about its joint. The number of steps follows
from that bound; every state of the edge is then checked (in van der Corput order, so that a
collision in the middle is found first) on the collision geometry through coal's broad phase,
stopping at the first collision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_scalar
from ..errors import InvalidInput

#: The most states one motion check may take (a finer resolution raises instead).
MAX_STATES = 100_000


@dataclass(frozen=True)
class MotionCheck:
    """The result of a motion check.

    Attributes:
        free: No checked state is in collision.
        s: The path fraction in [0, 1] of the first colliding state found (in checking
            order), or None when free.
        q: That state, or None.
        states: How many states were checked.
        pairs: The colliding pairs at ``q`` (link or object names), or ().
    """

    free: bool
    s: float | None
    q: np.ndarray | None
    states: int
    pairs: tuple[tuple[str, str], ...] = ()


def joint_reach(model: Any, geom: Any) -> np.ndarray:
    """(nv,) bound r_j [m] on the distance from joint j's origin to any geometry beyond it."""
    rho = np.zeros(model.njoints)  # bounding radius of each body's geometry about its joint
    for o in geom.geometryObjects:
        g = o.geometry
        g.computeLocalAABB()
        corners = np.abs(np.array([g.aabb_local.min_, g.aabb_local.max_])).max(axis=0)
        radius = float(np.linalg.norm(corners * np.asarray(o.meshScale)))
        reach = float(np.linalg.norm(o.placement.translation)) + radius
        rho[o.parentJoint] = max(rho[o.parentJoint], reach)
    r = np.zeros(model.njoints)
    for j in range(model.njoints - 1, 0, -1):  # children have larger indices
        r[j] = max(r[j], rho[j])
        p = model.parents[j]
        if p > 0:
            r[p] = max(r[p], r[j] + float(np.linalg.norm(model.jointPlacements[j].translation)))
    return np.array([r[j] for j in range(1, model.njoints)])


def van_der_corput(n: int) -> np.ndarray:
    """The indices 0..n in a bisecting order: the ends, the middle, the quarters, ..."""
    order = [0, n] if n > 0 else [0]
    seen = set(order)
    step = n
    while step > 1:
        half = step // 2
        for k in range(half, n, step):
            if k not in seen:
                order.append(k)
                seen.add(k)
        step = half
    order += [k for k in range(n + 1) if k not in seen]
    return np.array(order)


def check_motion(
    cm: Any, qa: object, qb: object, scene: Any = None, resolution: float = 0.01
) -> MotionCheck:
    """Check the straight segment from ``qa`` to ``qb`` (see the module docstring).

    Raises:
        InvalidInput: Bad configurations, scene or resolution (must be in [1e-4, 1] m), or
            a segment needing more than ``MAX_STATES`` states.
    """
    km = cm.km
    a, b = km.check_q(qa, "q_start"), km.check_q(qb, "q_goal")
    res = as_scalar(resolution, "resolution")
    if not 1e-4 <= res <= 1.0:
        raise InvalidInput(f"resolution must be in [1e-4, 1] m, got {res}")
    names = cm._checker(scene)[2]
    reach = cm._reach(scene)
    d = b - a
    moved = float(np.sum(np.where(km.prismatic, 1.0, reach) * np.abs(d)))
    n = max(1, math.ceil(moved / res))
    if n > MAX_STATES:
        raise InvalidInput(
            f"the segment needs {n} states at {res:g} m resolution (at most {MAX_STATES}); use "
            "a coarser resolution or a shorter segment"
        )
    if not names:
        return MotionCheck(True, None, None, n + 1)
    # No sphere pre-pass here: on the Panda one broad-phase mesh check (about 8 µs) is cheaper
    # than the sphere model's per-state cost (14-19 µs), and plans ran 3x faster without it.
    hit = cm._first_hit(scene)
    for count, k in enumerate(van_der_corput(n), start=1):
        s = k / n
        q = a + s * d
        if hit(q):
            return MotionCheck(False, s, q, count, tuple(cm.collisions(q, scene)))
    return MotionCheck(True, None, None, n + 1)
