r"""Sampling-based motion planning in joint space with OMPL, timed by Ruckig.

``plan`` builds OMPL's problem from armkit's pieces, in function scope (the nanobind bindings
keep references to Python objects; nothing of OMPL outlives the call):

* the state space: the joint box (continuous joints on [-π, π]);
* state validity: :meth:`armkit.collision.CollisionModel.in_collision` against the scene;
* motion validity: :func:`armkit.collision.motion.check_motion`, which certifies the whole
  edge free, not only its sampled states (OMPL's own validator samples states at a fraction
  of the space's extent instead). Only the two-state
  ``checkMotion`` is provided: the bindings never fill the ``lastValid`` of the other one.

The straight segment to a goal is tried first (one motion check); only when it is blocked does
the planner (by name: RRT-Connect, RRT, RRT*, PRM, BIT*, ...) search. RRT-Connect runs
compiled where the sphere kernel applies (:mod:`armkit.planning.compiled`: the same algorithm
and checks, no Python in its loop); the others, and RRT-Connect elsewhere, run in OMPL,
seeded through OMPL's seed generator before any of its objects exist. Equal seeds give equal
plans either way. Every edge of its path was certified by the motion check. The waypoints
are then shortcut (:mod:`armkit.planning.shortcut`: greedy string pulling, then seeded random
shortcuts, every new edge certified the same way) and timed by Ruckig through them
(:func:`armkit.trajectory.joint`). The timed trajectory is checked densely as well: a
jerk-limited blend through a waypoint leaves the straight segments, so where it would
collide the motion is re-timed to stop at every waypoint, following the certified segments
exactly; the result says so.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import trajectory as tj
from .._deprecation import by_keyword
from .._ompl import box_bounds, simple_setup
from .._ompl import session as ompl_session
from .._typing import RNGLike
from .._validation import as_array, as_rng, as_scalar
from ..collision.checks import Checks
from ..collision.motion import polyline, prepare, segment
from ..errors import InvalidInput
from ..robot import Robot
from ..spatial import SE3
from ..trajectory.joint_space import quintic_piece
from . import compiled
from .shortcut import greedy, random_shortcuts

#: Random shortcut attempts after the greedy pass (:mod:`armkit.planning.shortcut`): more
#: attempts shorten the paths a little more for proportionally more planning time (the
#: sweep is in benchmarks/RESULTS.md).
SHORTCUT_ATTEMPTS = 4

#: The extension step of the planners that take one (RRT-Connect, RRT, RRT*, KPIECE, ...), as
#: a fraction of the joint box's diagonal: OMPL's own default is 0.2 (3.1 rad on the Panda);
#: half of it needs the fewest collision checks per plan of the fractions swept (the sweep
#: is in benchmarks/RESULTS.md).
RANGE_FRACTION = 0.1

#: The compiled RRT-Connect's extension step (:mod:`armkit.planning.compiled`), as a fraction
#: of the joint box's diagonal (1.3 rad on the Panda), with the dynamic domain and balanced
#: trees below: on the published MotionBenchMaker problems these three together need a third
#: of the checks per plan of the trees in turn at half the step, and solve every usable
#: problem (benchmarks/step_sweep.py; the sweeps of sessions 12 and 14 are in
#: benchmarks/RESULTS.md). Without the two refinements, half this step was best.
STEP_FRACTION = 0.1

#: The compiled RRT-Connect's dynamic domain (native/rrtconnect.h): a node's radius after its
#: first failed extension and the least it shrinks to, as fractions of the joint box's diagonal
#: (3.3 and 1.0 rad on the Panda), and the rate alpha at which it grows and shrinks. (VAMP's
#: defaults on the Panda are 4 and 1 rad, alpha 1e-4; alpha 1e-2 gave long tails.)
DOMAIN = (0.25, 0.077, 1e-4)

#: Whether the compiled RRT-Connect grows its smaller tree while it has at most half the
#: other's nodes (native/rrtconnect.h), instead of growing the trees in turn.
BALANCE = True

#: The most one goal IK solve may take [s] (robot.ik's default budget), within the plan's.
_IK_TIMEOUT = 0.05

#: Planners by name (OMPL's geometric planners).
PLANNERS = {
    "rrtconnect": "RRTConnect",
    "rrt": "RRT",
    "rrtstar": "RRTstar",
    "informedrrtstar": "InformedRRTstar",
    "prm": "PRM",
    "prmstar": "PRMstar",
    "bitstar": "BITstar",
    "fmt": "FMT",
    "kpiece": "KPIECE1",
    "bkpiece": "BKPIECE1",
    "lbkpiece": "LBKPIECE1",
}


@dataclass(frozen=True)
class PlanResult:
    """The outcome of :func:`plan`.

    Attributes:
        success: A collision-free path and trajectory were found.
        reason: "planned", "start in collision", "goal in collision", "no valid goal",
            "timeout", with the colliding pair when there is one.
        path: (K, nq) waypoints from start to goal (empty on failure).
        trajectory: The Ruckig-timed :class:`~armkit.trajectory.Trajectory`, or None.
        planning_time: Wall time of the whole call [s]: validation, the goal's IK, building
            a new scene's collision structures (once per scene), the search (straight
            segment, then OMPL), the shortcuts and the timing.
        checks: Collision checks made (states, including those of edges).
        planner: The planner's name.
        retimed: True if the blended trajectory collided and was re-timed to stop at every
            waypoint.
        phases: Wall time [s] of each part of the call that ran, in order: "setup"
            (validation, the start's check, the scene's collision structures), "goals" (the
            goal's IK and checks), "search" (the straight segment, then OMPL), "shortcut"
            and "timing". Their sum is at most ``planning_time``.
    """

    success: bool
    reason: str
    path: np.ndarray
    trajectory: Any
    planning_time: float
    checks: int
    planner: str
    retimed: bool = False
    phases: dict[str, float] = field(default_factory=dict)


def _goal_states(
    robot: Any, goal: object, scene: Any, rng: np.random.Generator, deadline: float
) -> list:
    """Goal configurations: the given one(s), or collision-free IK solutions of an SE3.

    The IK solves share the time left before ``deadline`` (``time.perf_counter``); none
    starts after it.
    """
    if isinstance(goal, SE3):
        found: list[np.ndarray] = []
        for k in range(8):
            left = deadline - time.perf_counter()
            if left <= 0.0:
                break
            q0 = robot.random_q(rng) if k else None
            res = robot.ik(goal, q0, scene=scene, rng=k, timeout=min(left, _IK_TIMEOUT))
            if res.success and not any(np.allclose(res.q, f, atol=1e-6) for f in found):
                found.append(np.array(res.q))
        return found
    arr = as_array(goal, "goal")
    if arr.ndim not in (1, 2) or arr.size == 0:
        raise InvalidInput(
            "goal must be a configuration, a non-empty list of configurations or an SE3, got "
            f"an array of shape {arr.shape}"
        )
    rows = arr if arr.ndim == 2 else arr[None]
    return [robot.model.check_q(r, "goal") for r in rows]


def plan(
    robot: Any,
    q_start: ArrayLike,
    goal: ArrayLike | SE3,
    *positional: Any,
    scene: Any = None,
    planner: str = "rrtconnect",
    timeout: float = 1.0,
    rng: RNGLike = None,
    simplify: bool = True,
    resolution: float = 0.01,
    max_velocity: ArrayLike | None = None,
    max_acceleration: ArrayLike = 3.0,
    max_jerk: ArrayLike = 30.0,
) -> PlanResult:
    """A collision-free, timed motion from ``q_start`` to ``goal`` (see the module docstring).

    Args:
        robot: The :class:`~armkit.Robot`.
        q_start: (nq,) start configuration.
        goal: (nq,) goal configuration, a list of them (any one will do), or an SE3 (then
            several collision-free IK solutions become goal states).
        *positional: The keyword-only parameters below, by position: the old spelling,
            deprecated (a ``DeprecationWarning``; removed in 0.3).
        scene: Obstacles (:class:`~armkit.Scene`), or None for self-collision only.
        planner: One of ``PLANNERS`` (those that take an extension step, RRT-Connect, RRT,
            RRT* and KPIECE, extend by ``RANGE_FRACTION`` of the joint box's diagonal in OMPL,
            the compiled RRT-Connect by ``STEP_FRACTION``).
        timeout: Time budget of the whole call [s]: the goal's IK solves, the search, the
            shortcuts and the timing. The search and the IK solves stop at it; the shortcuts
            are skipped past it (the path stays certified); the timing of a path found
            is always done (a few milliseconds). Building a new scene's collision
            structures (once per scene and robot, before anything else; the first in a
            process also imports scipy.spatial, about a second) is not interrupted.
        rng: Seed (int) or Generator: equal seeds give equal plans.
        simplify: Shortcut the path (:mod:`armkit.planning.shortcut`).
        resolution: Motion-check resolution [m] (see :mod:`armkit.collision.motion`).
        max_velocity: Joint speed limits for the timing (default: the URDF's; 1 rad/s when the
            URDF lacks a limit for any joint).
        max_acceleration: Joint acceleration limits [rad/s²] for the timing.
        max_jerk: Joint jerk limits [rad/s³] for the timing.

    Returns:
        A :class:`PlanResult`; failures (start or goal in collision, no plan in time) give
        ``success=False`` and a reason, never an exception and never a path through an obstacle.

    Raises:
        InvalidInput: Bad arguments (unknown planner, malformed configurations, ...).
    """
    if positional:
        (scene,) = by_keyword(positional, "plan", scene=(scene, None))
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be an armkit Robot, got {type(robot).__name__}")
    if not isinstance(planner, str) or planner.lower() not in PLANNERS:
        raise InvalidInput(f"planner must be one of {sorted(PLANNERS)}, got {planner!r}")
    t_call = time.perf_counter()
    budget = as_scalar(timeout, "timeout")
    if not 0.0 < budget <= 3600.0:
        raise InvalidInput(f"timeout must be in (0, 3600] s, got {budget}")
    deadline = t_call + budget
    gen = as_rng(rng)
    cm = robot.collision
    checker = cm.checks(scene)  # validates the scene
    qs = robot.model.check_q(q_start, "q_start")
    empty = np.zeros((0, robot.nq))
    hit = [] if checker.free(qs) else cm.collisions(qs, scene=scene)  # the pairs if any

    laps = _Laps(t_call)

    def since() -> float:
        return time.perf_counter() - t_call

    if hit or not robot.within_limits(qs):
        why = f"start in collision: {hit[0]}" if hit else "start outside the joint limits"
        phases = laps("setup")
        return PlanResult(False, why, empty, None, since(), 1, planner, phases=phases)
    prepare(checker, resolution)  # the scene's collision structures, once per scene
    laps("setup")
    goals = _goal_states(robot, goal, scene, gen, deadline)
    free_goals = [
        g for g in goals if robot.within_limits(g) and not cm.in_collision(g, scene=scene)
    ]
    laps("goals")
    if not free_goals:
        if goals:
            pair = cm.collisions(goals[0], scene=scene)
            why = f"goal in collision: {pair[0]}" if pair else "goal outside the joint limits"
        elif time.perf_counter() >= deadline:
            why = f"timeout: no goal configuration found in {budget:g} s"
        else:
            why = "no valid goal: no collision-free IK solution of the target pose"
        return PlanResult(
            False, why, empty, None, since(), 1 + len(goals), planner, phases=laps.times
        )
    path, checks, solved = _search(
        robot, checker, qs, free_goals, planner.lower(), deadline, gen, resolution
    )
    laps("search")
    if not solved:
        why = f"timeout: no plan in {budget:g} s"
        return PlanResult(False, why, empty, None, since(), checks, planner, phases=laps.times)
    if simplify:
        path, more = _shortcut(checker, path, resolution, gen, deadline)
        checks += more
        laps("shortcut")
    traj, retimed = _timed(
        robot, checker, path, resolution, max_velocity, max_acceleration, max_jerk
    )
    phases = laps("timing")
    return PlanResult(True, "planned", path, traj, since(), checks, planner, retimed, phases)


class _Laps:
    """The wall time [s] of each part of a call, by name, in order (:attr:`PlanResult.phases`)."""

    def __init__(self, t0: float):
        self.t = t0
        self.times: dict[str, float] = {}

    def __call__(self, name: str) -> dict[str, float]:
        """End the part ``name`` now; returns the times so far."""
        now = time.perf_counter()
        self.times[name], self.t = now - self.t, now
        return self.times


def _search(robot, checker, qs, goals, name, deadline, gen, resolution):
    """The straight segment to a goal if it is free, else OMPL's search: (path, checks, solved).

    OMPL searches for the time left before ``deadline``; none left, no search.
    """
    checks = 0
    for g in goals:
        check = segment(checker, qs, g, resolution, ends=False, pairs=False)
        checks += check.states
        if check.free:
            return np.array([qs, g]), checks, True
    seed = int(gen.integers(1, 2**31 - 1))
    left = deadline - time.perf_counter()
    if left <= 0.0:
        return np.zeros((0, robot.nq)), checks, False
    found = None
    if name == "rrtconnect":  # compiled, where the sphere kernel applies
        box = _box(robot)
        diagonal = float(np.linalg.norm(box[1] - box[0]))
        radius, least, alpha = DOMAIN
        domain = (radius * diagonal, least * diagonal, alpha)
        found = compiled.rrtconnect(
            checker,
            qs,
            goals,
            box,
            STEP_FRACTION * diagonal,
            seed,
            left,
            resolution,
            domain=domain,
            balance=BALANCE,
        )
    if found is None:
        found = _solve(robot, checker, qs, goals, name, left, seed, resolution)
    path, more, solved = found
    return path, checks + more, solved


def _box(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """The joint box searched: the limits, continuous joints on [-π, π]."""
    lo = np.where(robot.continuous, -np.pi, robot.qlim[0])
    hi = np.where(robot.continuous, np.pi, robot.qlim[1])
    return lo, hi


def _shortcut(checker: Checks, path, resolution, gen, deadline):
    """Greedy, then seeded random shortcuts (:mod:`armkit.planning.shortcut`): (path, checks).

    Past ``deadline`` no new edge is tried (each counts as blocked): the path keeps the
    certified edges it has.
    """
    seconds = max(deadline - time.perf_counter(), 0.0)
    seed = int(gen.integers(1, 2**31 - 1))
    found = compiled.shortcut(checker, path, seed, SHORTCUT_ATTEMPTS, seconds, resolution)
    if found is not None:
        return found
    count = [0]

    def free(a: np.ndarray, b: np.ndarray) -> bool:
        if time.perf_counter() > deadline:
            return False
        check = segment(checker, a, b, resolution, ends=False, pairs=False)
        count[0] += check.states
        return check.free

    path = random_shortcuts(greedy(path, free), free, gen, SHORTCUT_ATTEMPTS)
    return path, count[0]


def _solve(robot, checker, qs, goals, name, budget, seed, resolution):
    """OMPL's solve, everything in this scope; returns (path (K, nq), checks, solved).

    Under :func:`armkit._ompl.session`: one OMPL search at a time in the process.
    """
    with ompl_session(seed):
        return _solve_seeded(robot, checker, qs, goals, name, budget, resolution)


def _solve_seeded(robot, checker, qs, goals, name, budget, resolution):
    """:func:`_solve` in its OMPL session."""
    from ompl import base as ob
    from ompl import geometric as og

    n = robot.nq
    space = ob.RealVectorStateSpace(n)
    space.setBounds(box_bounds(*_box(robot)))
    count = [0]

    def as_q(s: Any) -> np.ndarray:
        return np.array([s[i] for i in range(n)])

    free = checker.free

    def valid(s: Any) -> bool:
        count[0] += 1
        return free(as_q(s))

    def motion(s1: Any, s2: Any) -> bool:
        b = as_q(s2)  # s1 is a tree state (valid)
        count[0] += 1
        if not free(b):
            return False
        check = segment(checker, as_q(s1), b, resolution, ends=False, pairs=False)
        count[0] += check.states
        return check.free

    ss, validator = simple_setup(space, valid, motion)
    si = ss.getSpaceInformation()
    start = space.allocState()
    for i in range(n):
        start[i] = float(qs[i])
    goal_states = ob.GoalStates(si)
    kept = []
    for g in goals:
        st = space.allocState()
        for i in range(n):
            st[i] = float(g[i])
        goal_states.addState(st)
        kept.append(st)
    ss.setStartState(start)
    ss.setGoal(goal_states)
    planner = getattr(og, PLANNERS[name])(si)
    if hasattr(planner, "setRange"):
        planner.setRange(RANGE_FRACTION * space.getMaximumExtent())
    ss.setPlanner(planner)
    ss.solve(budget)
    if not ss.haveExactSolutionPath():
        return np.zeros((0, n)), count[0], False
    sol = ss.getSolutionPath()
    path = np.array([as_q(sol.getState(i)) for i in range(sol.getStateCount())])
    ss.clear()
    del validator, kept
    return path, count[0], True


def _timed(robot, checker, path, resolution, vmax, amax, jmax):
    """Ruckig through the waypoints; re-timed to stop at each if the blend collides."""
    if vmax is None:  # the URDF's limits, or 1 rad/s if it lacks any
        limits = robot.velocity_limit
        vmax = limits if np.all(np.isfinite(limits)) else 1.0
    via = path[1:-1] if len(path) > 2 else None
    traj = tj.joint(
        path[0],
        path[-1],
        waypoints=via,
        max_velocity=vmax,
        max_acceleration=amax,
        max_jerk=jmax,
        robot=robot,
        dt=0.01,
    )
    if polyline(checker, traj.q, resolution):  # every sample and the motion between
        return traj, False
    return _straight(robot, path, vmax, amax, jmax), True


def _straight(robot, path, vmax, amax, jmax):
    """Rest-to-rest quintic segments: the same s(t) for every joint, so exactly the segments.

    Each lasts the shortest T meeting the limits: a quintic over D peaks at 15 D / (8 T) in
    velocity, 10 √3 D / (3 T²) in acceleration and 60 D / T³ in jerk.
    """
    n = robot.nq
    v = np.broadcast_to(np.asarray(vmax, dtype=float), (n,))  # resolved by _timed
    a = np.broadcast_to(np.asarray(amax, dtype=float), (n,))
    j = np.broadcast_to(np.asarray(jmax, dtype=float), (n,))
    pieces, start = [], 0.0
    for q0, q1 in itertools.pairwise(path):
        D = np.abs(q1 - q0)
        T = max(
            float(np.max(15.0 * D / (8.0 * v))),
            float(np.max(np.sqrt(10.0 * np.sqrt(3.0) * D / (3.0 * a)))),
            float(np.max(np.cbrt(60.0 * D / j))),
            1e-3,
        )
        pieces.append(quintic_piece(q0, q1, T, start))
        start += T
    return tj.Trajectory(pieces, 0.01)
