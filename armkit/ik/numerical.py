r"""Numerical IK: damped Gauss-Newton (Levenberg-Marquardt) steps as small box-constrained QPs.

The error of a configuration ``q`` against the target ``T_t`` is the twist
:math:`e(q) = \log_6(T_t^{-1} T(q)) = [v; \omega]` in target axes; it is zero exactly when the
frame is on the target, and its Jacobian is :math:`A = J_{\log_6}(T_t^{-1}T)\, J^{local}(q)`
(Pinocchio's ``Jlog6`` and the frame Jacobian in ``LOCAL``). With a task mask, the error is
the decoupled :math:`[R_t^\top (p - p_t);\ \log(R_t^\top R)]` and only the kept rows are used
(position only, orientation only, a free spin about the target z axis, or any subset). The
translational rows are weighed by ``w_p = 1.3 / r`` [1/m], ``r`` the RMS radius of the frame's
workspace (about 2 /m for a Panda or a UR5): position errors dominate the cost, which widens
the region an attempt converges from. The tolerances always apply to the unweighted errors.

Each iteration solves

.. math::
    \min_{\delta}\; \tfrac12 \|A\delta + e\|^2 + \tfrac12 \lambda\, \delta^\top W_q \delta
    + \tfrac12 \mu\, \|P_N(\delta - (q_{ref} - q))\|^2
    \quad\text{s.t.}\quad \max(q_{lo} - q, -s) \le \delta \le \min(q_{hi} - q, s)

with damping :math:`\lambda = \bar w + c\,\|e\|^2` (after Sugihara, "Solvability-unconcerned
inverse kinematics by the Levenberg-Marquardt method", IEEE T-RO 27(5), 2011), raised tenfold
whenever a step would increase the error (Levenberg-Marquardt), joint weights :math:`W_q`, the
posture preference restricted to the null space of ``A`` (the projector :math:`P_N`, so it
never pulls the frame off the target) and an optional step bound ``s``. The joint limits are
hard bounds. When the unconstrained minimiser already satisfies the bounds it *is* the QP's
solution, so the QP solver is only called when a bound is active.

An attempt stops as *stalled* when its cost has not halved over a window of iterations (two
at first, wider as restarts fail). Restarts: after the first attempt (from ``q0``), each new
attempt starts from one of a bank of random configurations (seeded, drawn once per model and
frame) whose pose is nearest the target, nearest first; when the bank is used up, from fresh
random configurations. With a closed-form solver (``analytic``), its solutions come first.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._typing import RNGLike
from .._validation import as_rng, as_scalar, as_vector
from ..errors import InvalidInput
from ..kinematics import fk
from ..models.model import KinematicModel, as_model
from ..spatial import SE3
from .analytic import RowsSolver, closed_form_rows, closed_form_solver, rows_form
from .copies import nearest_copies, nearest_row
from .qp import SOLVERS, bounded_step, check_solver, clip, solve_box_qp
from .result import AnalyticSolution, IKResult
from .seeds import BANK_RESTARTS, SEED_BANK_SIZE, RandomStarts
from .solver import FULL, Problem, is_far, window_after

__all__ = [
    "SEED_BANK_SIZE",
    "SOLVERS",
    "Settings",
    "bounded_step",
    "nearest_copies",
    "parse_mask",
    "pose_error",
    "solve_box_qp",
    "solve_ik",
]

_MASKS = {
    "full": (True, True, True, True, True, True),
    "position": (True, True, True, False, False, False),
    "orientation": (False, False, False, True, True, True),
    "5dof": (True, True, True, True, True, False),
}


def parse_mask(mask: object, approach_axis: int = 2) -> np.ndarray:
    """A task mask as a (6,) bool array over ``[x, y, z, rx, ry, rz]`` in target axes.

    Accepts ``None``/"full", "position", "orientation", "5dof" (free spin about the target's z
    axis), "pointing" (position and the direction of the tool's approach axis, free spin about
    it: ``approach_axis`` 0/1/2 for x/y/z; "5dof" when it is z), or six booleans. Keeping the
    two rotation-vector rows across an axis fixes that axis' direction exactly: ``log(Rₜᵀ R)``
    is ``θ u`` for a rotation by θ about u, so its other two rows vanish only when u is the
    axis.

    Raises:
        InvalidInput: Anything else, or a mask that keeps no row.
    """
    if mask is None:
        return FULL
    if isinstance(mask, str) and mask == "pointing":
        keep = np.ones(6, dtype=bool)
        keep[3 + approach_axis] = False
        return keep
    if isinstance(mask, str):
        m = _MASKS.get(mask)
        if m is None:
            raise InvalidInput(
                f"mask must be one of {[*_MASKS, 'pointing']} or six booleans, got {mask!r}"
            )
        return np.array(m, dtype=bool)
    try:
        arr = np.asarray(mask)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if arr.shape != (6,) or not (
        arr.dtype == bool or (arr.dtype.kind in "iuf" and np.all(np.isin(arr, (0, 1))))
    ):
        raise InvalidInput(
            f"mask must be one of {[*_MASKS, 'pointing']} or six booleans over "
            "[x, y, z, rx, ry, rz], "
            f"got {mask!r}"
        )
    arr = arr.astype(bool)
    if not arr.any():
        raise InvalidInput("mask selects no task rows; keep at least one of [x, y, z, rx, ry, rz]")
    return arr


class Settings(NamedTuple):
    """The validated options of one IK request (see :func:`solve_ik` for their meaning)."""

    mask: np.ndarray
    tol_p: float
    tol_r: float
    max_iterations: int
    max_restarts: int
    timeout: float | None
    damping: float
    max_step: float | None
    joint_weights: np.ndarray | None
    posture: np.ndarray | None
    posture_weight: float
    solver: str


def _positive(value: object, name: str, allow_none: bool = False) -> float | None:
    if value is None and allow_none:
        return None
    v = as_scalar(value, name)
    if v <= 0:
        raise InvalidInput(f"{name} must be > 0{' or None' if allow_none else ''}, got {v}")
    return v


def _count(value: object, name: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
        raise InvalidInput(f"{name} must be an integer >= {least}, got {value!r}")
    return int(value)


_SCALAR_TYPES = (float, int, str, type(None))


def check_settings(
    km: KinematicModel,
    *,
    mask: object,
    position_tolerance: object,
    rotation_tolerance: object,
    max_iterations: object,
    max_restarts: object,
    timeout: object,
    damping: object,
    max_step: object,
    joint_weights: object,
    posture: object,
    posture_weight: object,
    solver: object,
    rng: RNGLike,
) -> Settings:
    """Validate the options of :func:`solve_ik`.

    Requests whose options are all plain numbers, strings or None (most of them, and every
    default) are validated once and the result is remembered, keyed by those values.

    Raises:
        InvalidInput: Any option out of its range (the message names it and says what is
            allowed).
    """
    key: tuple[object, ...] = (
        mask,
        position_tolerance,
        rotation_tolerance,
        max_iterations,
        max_restarts,
        timeout,
        damping,
        max_step,
        posture_weight,
        solver,
        km.approach_axis,
    )
    types = tuple(map(type, key))
    plain = (
        joint_weights is None
        and posture is None
        and all(t in _SCALAR_TYPES for t in types)
        and (rng is None or type(rng) is int or isinstance(rng, np.random.Generator))
    )
    if plain:
        key += types  # 50 and 50.0 are equal keys but not equally valid
        cached = _SETTINGS.get(key)
        if cached is not None:
            return cached
    wq = None
    if joint_weights is not None:
        wq = as_vector(joint_weights, km.nv, "joint_weights")
        if np.any(wq <= 0):
            raise InvalidInput("joint_weights must all be > 0")
    mu = as_scalar(posture_weight, "posture_weight")
    if mu < 0:
        raise InvalidInput(f"posture_weight must be >= 0, got {mu}")
    if rng is not None and not (
        isinstance(rng, np.random.Generator)
        or (isinstance(rng, (int, np.integer)) and not isinstance(rng, bool))
    ):
        as_rng(rng)  # raises; the generator itself is made only when a restart needs it
    tol_p = as_scalar(position_tolerance, "position_tolerance")
    tol_r = as_scalar(rotation_tolerance, "rotation_tolerance")
    if tol_p <= 0 or tol_r <= 0:
        raise InvalidInput(f"tolerances must be > 0, got position {tol_p}, rotation {tol_r}")
    settings = Settings(
        mask=parse_mask(mask, km.approach_axis),
        tol_p=tol_p,
        tol_r=tol_r,
        max_iterations=_count(max_iterations, "max_iterations", 1),
        max_restarts=_count(max_restarts, "max_restarts", 0),
        timeout=_positive(timeout, "timeout [s]", allow_none=True),
        damping=_positive(damping, "damping"),  # type: ignore[arg-type]
        max_step=_positive(max_step, "max_step", allow_none=True),
        joint_weights=wq,
        posture=None if posture is None else np.array(km.check_q(posture, "posture")),
        posture_weight=mu,
        solver=check_solver(solver),
    )
    if plain and len(_SETTINGS) < 256:
        _SETTINGS[key] = settings
    return settings


_SETTINGS: dict[tuple, Settings] = {}


def start_configuration(km: KinematicModel, q0: object, allow_outside: bool) -> np.ndarray:
    """The first attempt's start: ``q0`` (a copy), the neutral configuration for None.

    Raises:
        InvalidInput: ``q0`` is malformed, or outside the limits without ``allow_outside``
            (then it is projected onto them).
    """
    if q0 is None:
        return km.neutral()
    q = np.array(km.check_q(q0, "q0"), dtype=float)
    if km.within_limits(q):
        return q
    if not allow_outside:
        bad = [
            f"{n}={v:.4g} not in [{lo:.4g}, {hi:.4g}]"
            for n, v, lo, hi in zip(km.joint_names, q, km.lower, km.upper, strict=True)
            if not lo <= v <= hi
        ]
        raise InvalidInput(
            "q0 is outside the joint limits: "
            + "; ".join(bad)
            + " (pass allow_q0_outside_limits=True to start from its projection)"
        )
    return np.clip(q, km.lower, km.upper)


def solve_ik(
    km: KinematicModel,
    target: SE3,
    q0: ArrayLike | None = None,
    *positional: Any,
    frame: str | None = None,
    mask: str | Sequence[bool] | None = None,
    position_tolerance: float = 1e-6,
    rotation_tolerance: float = 1e-6,
    max_iterations: int = 100,
    max_restarts: int = 100,
    timeout: float | None = 0.05,
    damping: float = 1e-9,
    max_step: float | None = None,
    joint_weights: ArrayLike | None = None,
    posture: ArrayLike | None = None,
    posture_weight: float = 1.0,
    solver: str = "daqp",
    rng: int | np.random.Generator | None = None,
    allow_q0_outside_limits: bool = False,
    seeds: Sequence[object] | Callable[[], Sequence[object]] = (),
    analytic: Callable[[SE3], Sequence[AnalyticSolution]] | bool = True,
    method: str = "auto",
    feasible: Callable[[np.ndarray], bool] | None = None,
) -> IKResult:
    """Inverse kinematics of one target pose, with hard joint limits.

    Args:
        km: The model.
        target: ``T_world_target`` (SE3).
        q0: (nq,) start configuration; None starts from the model's neutral configuration.
        *positional: The keyword-only parameters below, by position: the old spelling,
            deprecated (a ``DeprecationWarning``; removed in 0.3).
        frame: Frame to place on the target; None for the tool frame.
        mask: Task rows to satisfy: "full" (default), "position", "orientation", "5dof" (free
            spin about the target z axis), "pointing" (position and the direction of the tool's
            approach axis, ``km.approach_axis``: the way to reach a position and a pointing
            direction with five joints, e.g. the SO-ARM) or six booleans over
            ``[x, y, z, rx, ry, rz]`` in target axes.
        position_tolerance: Success threshold on the position error [m].
        rotation_tolerance: Success threshold on the rotation error [rad].
        max_iterations: Iteration cap of each attempt.
        max_restarts: Attempts after the first one (see the module docstring for the seeds).
        timeout: Time budget for the whole request [s]; None for no budget. The first
            request on a model's frame builds its restart bank (a few milliseconds) within it.
        damping: Minimum Levenberg-Marquardt damping ``w̄`` (the damping is
            ``w̄ + c|e|²``, c = 0.01, times the Levenberg-Marquardt factor).
        max_step: Bound on each joint's change per iteration [rad or m]; None for no bound.
        joint_weights: (nv,) positive weights of each joint's motion (heavier moves less).
        posture: (nq,) preferred configuration, followed in the null space of the task only.
        posture_weight: Weight of the posture preference (relative to the damping).
        solver: QP solver for steps that hit a bound: "daqp" (default), "osqp", "proxqp",
            "quadprog" (the latter two when installed).
        rng: Seed or ``numpy.random.Generator`` for the restarts (default: seed 0, so results
            are reproducible); the global RNG is never used.
        allow_q0_outside_limits: Accept a ``q0`` outside the limits (it is projected onto them
            first) instead of raising.
        seeds: Extra start configurations (those inside the limits are used), tried in order
            as the first restarts; or a callable returning them, called only if a restart is
            needed. ``Robot.ik`` passes the closed-form solutions this way when the robot has
            them when asked for ``method="numerical"``.
        analytic: Closed-form solutions: True (default) for the model's own closed-form solver
            (:func:`armkit.ik.analytic.closed_form_solver`: planar and Puma560-type DH robots,
            UR-type arms from any URDF), False for none, or a callable from a pose to its
            :class:`AnalyticSolution` list. Used only for full-pose requests on the tool frame.
        method: With closed-form solutions: ``"auto"`` (default) returns, for a request with no
            posture, joint weights or step bound, the closed-form solution nearest ``q0``
            inside the limits (see :func:`nearest_copies`), checked by FK, with zero
            iterations; if it misses the tolerances the iteration starts there and the other
            solutions are the first restarts. ``"numerical"`` iterates from ``q0`` and uses the
            closed-form solutions only as the first restart seeds (so do other requests).
        feasible: A test a solution must also pass, e.g. ``lambda q: not
            robot.in_collision(q, scene)`` (``Robot.ik(..., scene=...)`` passes that one).
            Closed-form solutions that fail it are skipped (the nearest feasible one is
            returned); an attempt that converges to an infeasible configuration counts as a
            failed attempt and the restarts go on. If only infeasible solutions are found the
            reason is "in collision".

    The first request for a frame of a model that iterates builds its restart bank
    (``SEED_BANK_SIZE`` configurations, one vectorised FK); the time budget starts after it.

    Returns:
        An :class:`IKResult`; an unreachable target gives ``success=False`` with a reason.

    Raises:
        InvalidInput: Bad target, q0, mask, tolerances, weights or solver name; q0 outside
            the limits (unless allowed).
        FrameNotFound: Unknown frame.
        SolverError: The QP solver failed on a step (the problem is attached).
    """
    if positional:
        (frame,) = by_keyword(positional, "solve_ik", frame=(frame, None))
    t_start = time.perf_counter()
    if km.__class__ is not KinematicModel:
        km = as_model(km)
    _check_request(target, method, feasible)
    st = check_settings(
        km,
        mask=mask,
        position_tolerance=position_tolerance,
        rotation_tolerance=rotation_tolerance,
        max_iterations=max_iterations,
        max_restarts=max_restarts,
        timeout=timeout,
        damping=damping,
        max_step=max_step,
        joint_weights=joint_weights,
        posture=posture,
        posture_weight=posture_weight,
        solver=solver,
        rng=rng,
    )
    prob = Problem(km, target, frame, st)
    prob.feasible = feasible
    q = prob.wrap(start_configuration(km, q0, allow_q0_outside_limits))
    rows = _closed_form_of(km, prob, analytic)
    if rows is None:  # 1. no closed form: iterate
        return _iterate(km, prob, st, q, seeds, rng, t_start)
    q_ref, starts = q.copy(), None
    if method == "auto" and prob.simple and st.max_step is None:  # 2. the closed form answers
        answer, starts = _closed_form_answer_or_starts(km, prob, st, rows, q_ref, t_start)
        if answer is not None:
            return answer
    if starts:  # 3. none is on target (round-off, or a feasibility test): iterate from one
        q = starts.pop(0)
    return _iterate(
        km, prob, st, q, _closed_form_first(km, prob, rows, q_ref, starts, seeds), rng, t_start
    )


def _check_request(target: object, method: object, feasible: object) -> None:
    if not isinstance(target, SE3):
        raise InvalidInput(f"target must be an SE3 (T_world_target), got {type(target).__name__}")
    if not isinstance(method, str) or method not in ("auto", "numerical"):
        raise InvalidInput(f"method must be 'auto' or 'numerical', got {method!r}")
    if feasible is not None and not callable(feasible):
        raise InvalidInput(f"feasible must be a function of q or None, got {feasible!r}")


# ------------------------------------------------------------------------- closed form first
def _closed_form_of(km: KinematicModel, prob: Problem, analytic: object) -> RowsSolver | None:
    """The closed-form solver to use, in its fast form, or None.

    Only full-pose requests on the tool frame have one.
    """
    if analytic is False or not prob.full or prob.fid != km.tool_frame_id:
        return None
    if analytic is True or analytic is closed_form_solver(km):
        return closed_form_rows(km)
    if not callable(analytic):
        raise InvalidInput(
            f"analytic must be True, False or a function from an SE3 to its closed-form "
            f"solutions, got {type(analytic).__name__}"
        )
    return rows_form(analytic)


def _closed_form_starts(
    km: KinematicModel, prob: Problem, rows: RowsSolver, q_ref: np.ndarray
) -> list[np.ndarray]:
    """The closed-form solutions inside the limits, nearest ``q_ref`` first."""
    _, R = rows(prob.target._T)
    if not R:
        return []
    Q = np.array(R)
    if not np.isfinite(Q).all():  # cannot happen for an SE3 target; never pass NaN on
        Q = Q[np.isfinite(Q).all(axis=1)]
    C = nearest_copies(km, Q, q_ref)
    return [prob.wrap(x) for x in C] if km.any_continuous else list(C)


def _closed_form_answer_or_starts(
    km: KinematicModel,
    prob: Problem,
    st: Settings,
    rows: RowsSolver,
    q_ref: np.ndarray,
    t_start: float,
) -> tuple[IKResult | None, list[np.ndarray] | None]:
    """(the answer, None) when a closed-form solution is on target, else (None, the starts).

    Without a feasibility test: the solution nearest ``q_ref`` (:func:`nearest_row`, no
    array work), the starts computed only if it misses (None if there is no solution inside
    the limits: then they are left to the restarts). With one: the feasible solutions, nearest
    first, the first on target answering.
    """
    if prob.feasible is None:
        _, R = rows(prob.target._T)
        best = nearest_row(km, R, q_ref)
        if best is None:
            return None, None
        answer = _closed_form_answer(prob, prob.wrap(best), st, t_start)
        if answer is not None:
            return answer, None
        return None, _closed_form_starts(km, prob, rows, q_ref)
    starts = [x for x in _closed_form_starts(km, prob, rows, q_ref) if prob.feasible(x)]
    for x in starts:  # nearest feasible first
        answer = _closed_form_answer(prob, x, st, t_start)
        if answer is not None:
            return answer, starts
    return None, starts


def _closed_form_answer(
    prob: Problem, q: np.ndarray, st: Settings, t_start: float
) -> IKResult | None:
    """The result for the nearest closed-form solution, if FK confirms it is on target."""
    pe, re = prob.errors(q)
    if pe > st.tol_p or re > st.tol_r:
        return None
    return IKResult(
        q=q,
        success=True,
        position_error=pe,
        rotation_error=re,
        iterations=0,
        restarts=0,
        reason="converged",
        duration=time.perf_counter() - t_start,
    )


def _closed_form_first(
    km: KinematicModel,
    prob: Problem,
    rows: RowsSolver,
    q_ref: np.ndarray,
    starts: list[np.ndarray] | None,
    user_seeds: Sequence[object] | Callable[[], Sequence[object]],
) -> Callable[[], list[object]]:
    """Restart seeds: the closed-form solutions (computed only if needed), then the caller's."""

    def seeds() -> list[object]:
        first = _closed_form_starts(km, prob, rows, q_ref) if starts is None else starts
        return [*first, *(user_seeds() if callable(user_seeds) else user_seeds)]

    return seeds


# ------------------------------------------------------------------------- iteration
class _Starts:
    """Where each restart begins: the extra seeds, then the bank nearest first, then random."""

    def __init__(
        self,
        km: KinematicModel,
        prob: Problem,
        seeds: Sequence[object] | Callable[[], Sequence[object]],
        rng: RNGLike,
    ):
        self.km, self.prob, self.source, self.rng = km, prob, seeds, rng
        self.extra: list[np.ndarray] | None = None
        self.order: np.ndarray | list[int] | None = None
        self.gen: RandomStarts | None = None
        self.skipped = 0  # restart seeds taken as the first start instead (see _attempts)

    def instead_of_far(self, q: np.ndarray) -> np.ndarray:
        """``q``, or the first restart seed when q is far from the target and the seed nearer.

        From a start this far (weighted cost above 2: 0.7 m, or 1.4 rad, off on a Panda) the
        first attempt would give up after one iteration and restart anyway; the nearest bank
        configuration converges far more often (on the Panda from random starts, 16 % of first
        attempts against about 75 %).
        """
        c0 = self.prob.start_cost(q)
        if not is_far(c0):
            return q
        seed = self(0)
        if self.prob.start_cost(seed) < c0:
            self.skipped = 1
            return seed
        return q

    def __call__(self, restart: int) -> np.ndarray:
        """The start of restart number ``restart`` (0-based)."""
        km, prob = self.km, self.prob
        if self.extra is None:  # evaluated only when a restart is needed
            raw = self.source() if callable(self.source) else self.source
            checked = [km.check_q(x, "seeds[k]") for x in raw]
            self.extra = [x for x in checked if km.within_limits(x)]
        restart += self.skipped
        k = restart - len(self.extra)
        if k < 0:
            return prob.wrap(np.array(self.extra[restart]))
        if self.order is None:
            self.order = prob.bank.nearest(prob.target._T, BANK_RESTARTS)
        if k < len(self.order):
            return prob.wrap(np.array(prob.bank.Q[self.order[k]]))
        if self.gen is None:
            self.gen = RandomStarts(km, self.rng)
        return prob.wrap(self.gen())


class _Tally(NamedTuple):
    best_q: np.ndarray
    iterations: int
    restarts: int
    attempts: int
    stalled: int
    outcome: str


def _iterate(
    km: KinematicModel,
    prob: Problem,
    st: Settings,
    q: np.ndarray,
    seeds: Sequence[object] | Callable[[], Sequence[object]],
    rng: RNGLike,
    t_start: float,
) -> IKResult:
    """Attempts from q, then from restarts, until one converges or the budget ends."""
    deadline = None if st.timeout is None else t_start + st.timeout  # the whole request's
    _ = prob.bank  # one-time set-up of this model's frame (restart bank, scaled model)
    return _result(
        km, prob, st, _attempts(prob, st, q, _Starts(km, prob, seeds, rng), deadline), t_start
    )


def _attempts(
    prob: Problem, st: Settings, q: np.ndarray, starts: _Starts, deadline: float | None
) -> _Tally:
    if st.max_restarts > 0 and prob.full:  # (a masked cost is not start_cost's full pose)
        q = starts.instead_of_far(q)
    best_q, best_cost = q.copy(), math.inf
    iterations = restarts = attempts = stalled = 0
    feasible = prob.feasible
    infeasible_q = None
    while True:
        attempts += 1
        q, cost, its, outcome = prob.attempt(
            q, st.tol_p, st.tol_r, st.max_iterations, deadline, window_after(restarts)
        )
        iterations += its
        if outcome == "converged" and feasible is not None and not feasible(q):
            infeasible_q = infeasible_q if infeasible_q is not None else q.copy()
            outcome = "in collision"  # on target but not allowed: keep looking
        elif cost < best_cost or outcome == "converged":
            best_q, best_cost = q.copy(), cost
        if outcome in ("converged", "timeout"):
            break
        stalled += outcome == "stalled"
        if restarts >= st.max_restarts:
            outcome = "max_restarts" if st.max_restarts > 0 else outcome
            break
        if deadline is not None and time.perf_counter() > deadline:
            outcome = "timeout"
            break
        q = starts(restarts)
        restarts += 1
    if outcome != "converged" and infeasible_q is not None:
        best_q, outcome = infeasible_q, "in collision"  # the target was reached, not allowed
    return _Tally(best_q, iterations, restarts, attempts, stalled, outcome)


def _result(
    km: KinematicModel, prob: Problem, st: Settings, tally: _Tally, t_start: float
) -> IKResult:
    """The result, with success judged by an independent FK of the returned q."""
    q_final = prob.wrap(clip(tally.best_q, km.lower, km.upper))
    pe, re = prob.errors(q_final)
    success = pe <= st.tol_p and re <= st.tol_r and km.within_limits(q_final)
    outcome = tally.outcome
    if success and prob.feasible is not None and not prob.feasible(q_final):
        success, outcome = False, "in collision"
    if success:
        reason = "converged"
    elif outcome == "in collision":
        reason = outcome
    elif tally.attempts >= 2 and tally.stalled == tally.attempts - (outcome == "timeout"):
        reason = "unreachable-looking"
    elif outcome in ("max_iterations", "max_restarts", "timeout"):
        reason = outcome
    else:
        reason = "max_iterations"
    return IKResult(
        q=q_final,
        success=bool(success),
        position_error=pe,
        rotation_error=re,
        iterations=tally.iterations,
        restarts=tally.restarts,
        reason=reason,
        duration=time.perf_counter() - t_start,
    )


def pose_error(
    km: KinematicModel, q: ArrayLike, target: SE3, *positional: Any, frame: str | None = None
) -> np.ndarray:
    """``log6(T_target⁻¹ T(q))`` (6,), ``[v; ω]``: the error measure of the IK benchmark."""
    if positional:
        (frame,) = by_keyword(positional, "pose_error", frame=(frame, None))
    if not isinstance(target, SE3):
        raise InvalidInput(f"target must be an SE3, got {type(target).__name__}")
    return (target.inverse() @ fk(km, q, frame=frame)).log()
