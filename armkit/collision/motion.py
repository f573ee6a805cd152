r"""Motion checks: is the straight joint-space segment between two configurations free?

The segment :math:`q(s) = q_a + s (q_b - q_a)`, :math:`s \in [0, 1]`, is certified free
*continuously*, not only at sampled states.

**How far points move.** A revolute joint j turned by :math:`\Delta q_j` moves a point at
distance :math:`d` from its axis along a path no longer than :math:`d\,|\Delta q_j|`, a
prismatic joint by :math:`|\Delta q_j|`; summed over the joints (triangle inequality) no point
of the robot, or of a part it holds, travels more than :math:`m = \sum_j r_j |\Delta q_j|`
over the segment, where :math:`r_j` bounds the distance from joint j's origin to any geometry
beyond it (the lengths of the joint placements from j to the geometry's body plus the
geometry's own bounding radius about its joint). Over a sub-interval the bound scales with its
length, and it bounds the *relative* motion of any checked pair as well (two links move
relative to each other only through the joints between them).

**Certificate.** The distance between the two geometries of a pair therefore changes by at
most the motion bound of the interval. If at the interval's ends every checked pair is at
least :math:`\delta_a` and :math:`\delta_b` apart and the interval's bound is below
:math:`\delta_a + \delta_b`, no pair touches anywhere inside it. "At least :math:`\delta`
apart" is one broad-phase collision check with coal's security margin :math:`\delta` (a pair
counts as colliding when closer than the margin), about as cheap as a plain check; with the
compiled sphere kernel, spheres that clear the margin certify it first (they contain the
geometry), the pairs they do not clear go to compiled GJK, and only those it leaves undecided to
coal (:mod:`armkit.collision.narrow`): one pass per state decides the whole ladder below when
it can (``Checker.state``). The kernel also runs the bisection below (``native/spheres.cpp``'s
``Checker.segment``, calling back the mesh checks), state for state as this module's Python
loop does: the same verdicts, states and counts. Where a hull vertex is inside an obstacle
the collision is decided there, without the call back (:mod:`.narrow`).

**Bisection.** The segment's ends are checked exactly; then intervals are bisected breadth
first (the middle, the quarters, ...: a collision in the middle is found first). The midpoint
of an interval of bound :math:`m` not yet certified is checked with the margin of a ladder
:math:`\tfrac12\text{resolution}\cdot 2^k` just above :math:`m/2` (capped at ``MAX_MARGIN``):
if clear, both halves are certified. If not, it is checked with the base margin
:math:`\tfrac12\text{resolution}`, and if that fails too, exactly: in collision ends the check;
free but grazing (closer than the base margin) refines its halves further, down to
``MIN_STEP`` of motion, below which a motion still grazing counts as colliding. In open space
the states are up to ``2 MAX_MARGIN`` of motion apart; near obstacles they close in to
``resolution`` (as with plain sampling at that resolution) and, where the motion grazes
something, finer.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import as_scalar
from ..errors import InvalidInput

if TYPE_CHECKING:
    from .checks import Checks
    from .model import CollisionModel
    from .scene import Scene

#: The most states one motion check may take (a finer resolution raises instead).
MAX_STATES = 100_000
#: The smallest interval motion [m] refinement goes down to (see the module docstring).
MIN_STEP = 1e-4
#: The largest clearance margin [m] a state is checked with (larger margins would make
#: the robot's own neighbouring links count as too close in most configurations).
MAX_MARGIN = 0.04


@dataclass(frozen=True)
class MotionCheck:
    """The result of a motion check.

    Attributes:
        free: No checked state is in collision.
        s: The path fraction in [0, 1] of the first colliding state found (in checking
            order), or None when free.
        q: That state, or None.
        states: How many collision checks were made (a state grazing something costs two:
            with and without its margin).
        pairs: The colliding pairs at ``q`` (link or object names), or ().
    """

    free: bool
    s: float | None
    q: np.ndarray | None
    states: int
    pairs: tuple[tuple[str, str], ...] = ()


def joint_reach(model: Any, objects: Iterable[Any]) -> np.ndarray:
    """(nv,) bound r_j [m] on the distance from joint j's origin to any geometry beyond it.

    ``objects``: the GeometryObjects that move (the robot's, and any parts it holds).
    """
    rho = np.zeros(model.njoints)  # bounding radius of each body's geometry about its joint
    for o in objects:
        g = o.geometry
        g.computeLocalAABB()
        corners = np.abs(np.array([g.aabb_local.min_, g.aabb_local.max_])).max(axis=0)
        radius = float(np.linalg.norm(corners))  # coal's geometry is scaled already
        reach = float(np.linalg.norm(o.placement.translation)) + radius
        rho[o.parentJoint] = max(rho[o.parentJoint], reach)
    r = np.zeros(model.njoints)
    for j in range(model.njoints - 1, 0, -1):  # children have larger indices
        r[j] = max(r[j], rho[j])
        p = model.parents[j]
        if p > 0:
            r[p] = max(r[p], r[j] + float(np.linalg.norm(model.jointPlacements[j].translation)))
    return np.array([r[j] for j in range(1, model.njoints)])


def check_motion(
    cm: CollisionModel, qa: object, qb: object, scene: Scene | None = None, resolution: float = 0.01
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
    return segment(cm.checks(scene), a, b, res)  # checks() validates the scene


def segment(
    checks: Checks,
    a: np.ndarray,
    b: np.ndarray,
    res: float,
    ends: bool = True,
    margins: tuple[float, float] = (0.0, 0.0),
    pairs: bool = True,
) -> MotionCheck:
    """:func:`check_motion` on validated input.

    ``ends=False`` trusts both ends to be free, and ``margins`` to be at least that far from
    any collision [m] (what earlier checks certified). ``pairs=False`` leaves out the
    colliding pairs of a failed check (a full pair loop on the meshes; planners only need
    the verdict).
    """
    t = _tests(checks, res)
    d = b - a
    moved = float(t.weights @ np.abs(d))
    n = math.floor(moved / res) + 1
    if n > MAX_STATES:
        raise InvalidInput(
            f"the segment needs {n} states at {res:g} m resolution (at most {MAX_STATES}); use "
            "a coarser resolution or a shorter segment"
        )
    if t.exact is None:
        return MotionCheck(True, None, None, 2 if ends else 0)
    count = 0
    if ends:
        for s in (0.0, 1.0):
            count += 1
            if t.exact(a + s * d):
                return _collision(checks, a + s * d, s, count, pairs)
    if t.native is not None:  # the same compiled bisection, the spheres first at every state
        status, s, more = t.native(a, b, moved, *margins)
        count += more
        if status == 1:
            return MotionCheck(True, None, None, count)
        grazing = MIN_STEP if status == 2 else 0.0
        return _collision(checks, a + s * d, s, count, pairs, grazing)
    todo = deque([(0.0, 1.0, *margins)])  # (lo, hi, margin certified at lo, at hi)
    while todo:  # breadth first: the middle, the quarters, ... (van der Corput order)
        lo, hi, left, right = todo.popleft()
        m = (hi - lo) * moved  # no pair's distance changes by more than m over [lo, hi]
        if left + right > m:
            continue
        mid = 0.5 * (lo + hi)
        q = a + mid * d
        margin, made = t.clearance(q, 0.5 * m)
        count += made
        if margin < 0.0:
            return _collision(checks, q, mid, count, pairs)
        if margin == 0.0 and m < MIN_STEP:  # still grazing at this scale: a collision
            return _collision(checks, q, mid, count, pairs, MIN_STEP)
        todo.append((lo, mid, left, margin))
        todo.append((mid, hi, margin, right))
    return MotionCheck(True, None, None, count)


def polyline(checks: Checks, Q: np.ndarray, res: float) -> bool:
    """Is the polyline through the validated states ``Q`` (K, nq) free (see ``segment``)?

    Each state is checked once, at the ladder's rung for half the motion bound of its longer
    neighbouring segment (what certifies both); only the segments whose end margins do not
    certify them are bisected.
    """
    t = _tests(checks, res)
    if t.exact is None:
        return True
    if t.ladder is not None:  # the same loop, compiled
        checker, ladder = t.ladder
        free, _ = checker.polyline(np.ascontiguousarray(Q, dtype=float), t.weights, *ladder)
        return bool(free)
    moved = np.abs(np.diff(Q, axis=0)) @ t.weights
    around = np.maximum(np.append(moved, 0.0), np.insert(moved, 0, 0.0))  # per state
    cleared = []
    for q, m in zip(Q, around, strict=True):
        margin, _ = t.clearance(q, 0.5 * float(m))
        if margin < 0.0:
            return False
        cleared.append(margin)
    for k in np.flatnonzero(np.add(cleared[:-1], cleared[1:]) <= moved):
        margins = (cleared[k], cleared[k + 1])
        if not segment(checks, Q[k], Q[k + 1], res, False, margins, False).free:
            return False
    return True


class _Tests:
    """One checker's broad-phase tests at the margins of one resolution, and its weights.

    ``weights`` [m per rad, or 1 for prismatic joints]: the motion bound is ``weights @ |dq|``.
    """

    def __init__(self, checks: Checks, res: float):
        self.checks = checks
        self.base = 0.5 * res
        self.rungs = []  # base, 2 base, 4 base, ... up to the cap
        margin = self.base
        while margin <= max(MAX_MARGIN, self.base):
            self.rungs.append(margin)
            margin *= 2.0
        self.exact = checks.hit_test()
        self.weights = np.where(checks.cm.km.prismatic, 1.0, checks.reach)
        found = checks.pair_tests  # the compiled kernel (spheres, GJK), coal on the rest; or None
        # without the kernel: the broad phase at each margin
        self.by_margin = {} if found else {m: checks.hit_test(m) for m in self.rungs}
        self.state = self.pairs = None
        self.native = None  # segment's compiled bisection, when the sphere kernel is there
        self.ladder = None
        if found is not None and self.exact is not None:
            checker, self.pairs = found
            self.state = checker.state  # the ladder on the spheres and GJK, where they decide
            q = np.empty(checks.cm.km.nq)  # the compiled loop writes each state here for the meshes
            rungs, codes = np.array(self.rungs), self.pairs.codes

            def mesh(margin: float, n: int) -> tuple[float, int]:
                return self.meshes(q, margin, n)

            def native(a: np.ndarray, b: np.ndarray, moved: float, left: float, right: float):
                return checker.segment(a, b, moved, rungs, MIN_STEP, left, right, q, codes, mesh)

            self.native = native
            #: The sphere ``Checker`` and the arguments of its ladder (rungs, min_step, the
            #: state buffer, the pair codes, the mesh check), for compiled loops built on it
            #: (:mod:`armkit.planning.compiled`).
            self.ladder = (checker, (rungs, MIN_STEP, q, codes, mesh))

    def test(self, margin: float) -> Any:
        fn = self.by_margin.get(margin)
        return fn if fn is not None else self.checks.hit_test(margin)

    def margin(self, need: float) -> float:
        """The margin to check a state with when ``need`` [m] would certify its neighbours.

        The smallest rung above ``need`` (the largest when none is); below ``base``, the
        halvings of it that refine a grazing motion.
        """
        if need >= self.base:
            for rung in self.rungs:
                if rung > need:
                    return rung
            return self.rungs[-1]
        margin = self.base
        while margin * 0.5 > need and margin > MIN_STEP:
            margin *= 0.5
        return margin

    def clearance(self, q: np.ndarray, need: float) -> tuple[float, int]:
        """(the margin [m] state q is certified clear by, checks made).

        The rung that would certify ``need`` if q clears it, else ``base``, else 0 (free but
        closer than ``base``), or -1 (in collision).
        """
        margin = self.margin(need)
        if self.state is None or self.pairs is None:
            return self.meshes(q, margin)
        decided, certified, k = self.state(q, margin, self.base, self.pairs.codes)
        if decided:  # the spheres and GJK (a microsecond or two): no mesh check needed
            return certified, k
        return self.meshes(q, margin, k)  # coal on the k pairs they leave

    def meshes(self, q: np.ndarray, margin: float, n: int | None = None) -> tuple[float, int]:
        """:meth:`clearance` on the meshes at ``margin`` (the ladder's rung for the need).

        With ``n``, only the n pairs listed in ``pairs.codes`` (those neither their spheres nor
        GJK find ``margin`` apart; the others are at least that far apart: the same answer).
        """
        pairs = self.pairs
        top_down = 3 if margin > self.base else 2  # the ladder's checks down to 0
        if n is None or pairs is None:

            def hit(m: float) -> bool:
                return self.test(m)(q)

        else:
            pairs.place(q)

            def hit(m: float) -> bool:
                return pairs.hit(n, m)

            # The pairs the spheres and GJK leave are nearly always in collision (99 % of the
            # states coal decides on the published planning problems, benchmarks/RESULTS.md):
            # one test at 0 finds those, where the ladder from the top takes three. The count
            # stays the ladder's, as the compiled checks count (decide in native/spheres.cpp).
            if hit(0.0):
                return -1.0, top_down
        if not hit(margin):
            return margin, 1
        if margin > self.base and not hit(self.base):
            return self.base, 2
        if n is not None and pairs is not None:  # free at 0, tested first
            return 0.0, top_down
        return (0.0 if not hit(0.0) else -1.0), top_down


def _tests(checks: Checks, res: float) -> _Tests:
    """The cached :class:`_Tests` of ``checks`` at ``res``."""
    cache = checks.motion_tests
    t = cache.get(res)
    if t is None:
        if len(cache) > 8:
            cache.clear()
        t = cache[res] = _Tests(checks, res)
    return t


def prepare(checks: Checks, res: float) -> None:
    """Build the broad-phase tests the checks at ``res`` use (exact, base up to the cap)."""
    _tests(checks, res)


def _collision(
    checks: Checks, q: np.ndarray, s: float, count: int, pairs: bool, margin: float = 0.0
) -> MotionCheck:
    """The failed check at state ``q``, with the pairs in collision (or within ``margin``)."""
    found = tuple(checks.pairs_at(q, margin)) if pairs else ()
    return MotionCheck(False, s, q, count, found)
