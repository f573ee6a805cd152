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
import warnings
from collections.abc import Callable, Sequence
from functools import cached_property
from typing import Any

import daqp
import eigenpy
import numpy as np
import pinocchio as pin

from .._validation import as_rng, as_scalar, as_vector
from ..errors import InvalidInput, SolverError
from ..kinematics.batch import chain_placements
from ..models.model import KinematicModel
from ..spatial import SE3
from ..spatial._math import TWO_PI
from .analytic import closed_form_solver
from .copies import nearest_copies
from .result import AnalyticSolution, IKResult

_MASKS = {
    "full": (True, True, True, True, True, True),
    "position": (True, True, True, False, False, False),
    "orientation": (False, False, False, True, True, True),
    "5dof": (True, True, True, True, True, False),
}
#: QP solvers armkit accepts by name (those installed are usable).
SOLVERS = ("daqp", "osqp", "proxqp", "quadprog")
_BIG = 1e10  # stands for an infinite bound inside the QP
_ALL3 = np.arange(3)
_FULL = np.ones(6, dtype=bool)
_FULL.flags.writeable = False
_DAMP_C = 0.01  # damping = w̄ + _DAMP_C |e|² (Sugihara uses 1; smaller converges faster here)
# An attempt stalls when the cost has not fallen by _STALL_RATIO over a window of iterations.
# The window starts short (a restart is cheaper than waiting) and widens as restarts fail: a
# target that many short attempts miss (e.g. one with joints near their limits, where steps
# are clipped) gets more patient ones.
_STALL_WINDOWS = ((1, 0), (8, 2), (24, 4))  # (restarts below, window); then _STALL_WINDOW
# The first attempt (window 0 above) starts from the caller's q0: if that is near the target
# (weighted cost below _NEAR_START_COST) it gets a long window, to keep the solution on q0's
# branch; if not, a window of one, since a restart from the bank is then the better bet.
_NEAR_START_COST = 2.0  # |weighted error| below 1.4: e.g. 1.4 rad, or 0.7 m on a Panda
_NEAR_START_WINDOW = 4
_STALL_WINDOW = 8
_NEAR_WINDOW = 4  # below _CLOSE, an attempt stalls only without progress over this many
_STALL_RATIO = 0.5
_CLOSE = 1e-8  # cost below which slow but steady progress is not a stall
_EXTRA_DOWN = 0.6  # Levenberg-Marquardt: damping factor after an accepted step ...
_EXTRA_MIN = 1e-3  # ... down to this
_MARGIN = 0.5  # attempts iterate to this fraction of the tolerances
_LOCAL = pin.LOCAL
#: Configurations in the restart bank of each model (and frame).
SEED_BANK_SIZE = 8000
#: Restarts drawn from the bank (nearest first) before fresh random configurations.
_BANK_RESTARTS = 32
_BANK_CANDIDATES = 128  # bank configurations nearest the target position, ranked in full
# The cost weighs position errors by _POSITION_WEIGHT / (RMS radius of the workspace), about
# 2 /m for arms the size of a Panda or a UR5. Position errors weighed above rotation errors
# widen the region an attempt converges from: 8 % fewer iterations per solve on the Panda and
# the UR5, 25 % fewer on the Puma560, than with equal weights.
_POSITION_WEIGHT = 1.3
_ROT_WEIGHT = 0.1  # weight of orientation against position when picking restart seeds


def _window(restarts: int) -> int:
    """Stall window of an attempt after this many restarts (0: decided by _first_window)."""
    for below, w in _STALL_WINDOWS:
        if restarts < below:
            return w
    return _STALL_WINDOW


def _first_window(cost: float) -> int:
    """Stall window of the first attempt (from the caller's q0), given its starting cost."""
    return _NEAR_START_WINDOW if cost < _NEAR_START_COST else 1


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
        return _FULL
    if mask == "pointing":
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
    arr = np.asarray(mask)
    if arr.shape != (6,) or not (arr.dtype == bool or np.all(np.isin(arr, (0, 1)))):
        raise InvalidInput(
            f"mask must be one of {[*_MASKS, 'pointing']} or six booleans over "
            "[x, y, z, rx, ry, rz], "
            f"got {mask!r}"
        )
    arr = arr.astype(bool)
    if not arr.any():
        raise InvalidInput("mask selects no task rows; keep at least one of [x, y, z, rx, ry, rz]")
    return arr


def _check_solver(solver: object) -> str:
    if solver not in SOLVERS:
        raise InvalidInput(f"solver must be one of {list(SOLVERS)}, got {solver!r}")
    if solver != "daqp":
        import qpsolvers

        if solver not in qpsolvers.available_solvers:
            raise InvalidInput(
                f"QP solver {solver!r} is not installed; installed: "
                f"{sorted(qpsolvers.available_solvers)}"
            )
    return str(solver)


def solve_box_qp(
    H: np.ndarray, g: np.ndarray, lb: np.ndarray, ub: np.ndarray, solver: str = "daqp"
) -> np.ndarray:
    """``argmin ½ xᵀHx + gᵀx`` subject to ``lb <= x <= ub`` (H positive definite).

    daqp is called through its own Python API (qpsolvers' wrapper adds ~9 µs per call, more
    than the solve itself); the other solvers go through qpsolvers. The answer is projected
    onto the box, since solver tolerances (osqp's in particular) can leave it slightly outside.

    Raises:
        SolverError: The solver failed; ``details`` holds the problem and its answer.
    """
    lbq = np.maximum(lb, -_BIG)
    ubq = np.minimum(ub, _BIG)
    if solver == "daqp":
        Hs = H
        x, _, flag, info = daqp.solve(H, g, _EMPTY[len(g)], ubq, lbq, _SENSE[len(g)])
        ok = flag == 1
        details: dict[str, Any] = {"exitflag": flag, "info": info}
    else:
        import qpsolvers

        Hs = 0.5 * (H + H.T)
        kwargs: dict[str, Any] = {}
        P: Any = Hs
        if solver == "osqp":
            import scipy.sparse as sp

            P = sp.csc_matrix(Hs)
            kwargs = {"eps_abs": 1e-10, "eps_rel": 1e-10, "max_iter": 20000}
        try:
            with warnings.catch_warnings():  # solver-version chatter, not the user's concern
                warnings.simplefilter("ignore")
                x = qpsolvers.solve_qp(P, g, lb=lbq, ub=ubq, solver=solver, **kwargs)
        except Exception as e:
            raise SolverError(
                f"QP solver {solver!r} raised on the IK step: {e}",
                solver=solver,
                details={"P": Hs, "q": g, "lb": lbq, "ub": ubq, "exception": e},
            ) from e
        ok = x is not None
        details = {}
    if not ok or x is None or not np.all(np.isfinite(x)):
        details.update({"P": Hs, "q": g, "lb": lbq, "ub": ubq, "x": x})
        raise SolverError(
            f"QP solver {solver!r} found no IK step for a box-constrained, strictly convex "
            "problem (this should not happen; the problem is attached)",
            solver=solver,
            details=details,
        )
    return np.clip(x, lbq, ubq)


def bounded_step(
    H: np.ndarray,
    g: np.ndarray,
    q: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    solver: str = "daqp",
) -> np.ndarray:
    """``q + argmin(½ δᵀHδ + gᵀδ)`` subject to ``lo <= q + δ <= hi``.

    The Newton step when it stays inside the limits (then it *is* the QP's solution), the
    box-constrained QP otherwise.
    """
    llt = _llt(len(q))
    llt.compute(H)
    dq = llt.solve(g)
    if not math.isfinite(float(dq.sum())):  # cannot happen for a damped H: a general solve
        dq = np.linalg.solve(H, g)
    x = q - dq
    xc = x.clip(lo, hi)
    if (xc == x).all():
        return xc
    if solver == "daqp":
        n = len(q)
        lob, hib = np.maximum(lo, -_BIG), np.minimum(hi, _BIG)
        sol, _, flag, _ = daqp.solve(H, g, _EMPTY[n], hib - q, lob - q, _SENSE[n])
        if flag == 1:
            return (q + sol).clip(lo, hi)
        H = H.copy()  # ill-conditioned at tiny damping: retry better conditioned
        H.flat[:: n + 1] += 1e-6 * (1.0 + float(H.trace()) / n)
    return (q + solve_box_qp(H, g, lo - q, hi - q, solver)).clip(lo, hi)


class _Empty(dict):
    def __missing__(self, n: int) -> np.ndarray:
        v = np.zeros((0, n))
        self[n] = v
        return v


class _Sense(dict):
    def __missing__(self, n: int) -> np.ndarray:
        v = np.zeros(n, dtype=np.int32)
        self[n] = v
        return v


class _LLTs(dict):
    def __missing__(self, n: int) -> Any:
        v = eigenpy.LLT(n)
        self[n] = v
        return v


_EMPTY = _Empty()
_SENSE = _Sense()
# Cholesky solvers by size (Eigen's LLT through eigenpy, which comes with Pinocchio: 0.75 µs
# for compute + solve at n = 7, below LAPACK's dposv through scipy, whose import alone costs
# 0.2 s). One per size; like Pinocchio's Data, not for concurrent use from several threads.
_LLT = _LLTs()
_llt = _LLT.__getitem__


class _SeedBank:
    """Random configurations of a model with their frame poses, for restarts.

    Candidates are the ``_BANK_CANDIDATES`` configurations nearest the target position, ranked
    by the full distance of :meth:`nearest`. The bank's poses come from one vectorised FK of
    all its configurations in float32 (:func:`armkit.kinematics.batch.chain_placements`,
    about 3 ms for a Panda): seeds need no more than 1e-6 relative accuracy.
    """

    def __init__(self, km: KinematicModel, fid: int):
        lo = np.where(km.continuous, -math.pi, km.lower)
        hi = np.where(km.continuous, math.pi, km.upper)
        self.Q = Q = np.random.default_rng(12345).uniform(lo, hi, (SEED_BANK_SIZE, km.nq))
        R, P = chain_placements(km, Q, fid, np.float32)
        self.P = P  # (N, 3) float32 positions
        self.P2 = np.einsum("ij,ij->i", P, P)  # |P|², for |P - p|² = |P|² - 2 P·p + |p|²
        self.R = R.reshape(len(Q), 9)
        P64 = P.astype(float)
        spread = math.sqrt(float(((P64 - P64.mean(axis=0)) ** 2).sum(axis=1).mean()))
        #: Weight of position errors [1/m] against rotation errors [rad] in the IK cost.
        self.position_weight = w = _POSITION_WEIGHT / spread if spread > 1e-6 else 1.0
        # The weighted problem is the plain one on the model with every length scaled by w:
        # log6 scales its translation part by w, and so do the Jacobian's linear rows, so the
        # common-case loop runs on this copy and pays nothing per iteration for the weight.
        # Prismatic coordinates are lengths too: scaled by w on the way in, back on the way out.
        model = km.model
        ms = pin.Model(model)
        for i in range(1, ms.njoints):
            Mi = ms.jointPlacements[i]
            ms.jointPlacements[i] = pin.SE3(Mi.rotation, w * Mi.translation)
        for i in range(len(ms.frames)):
            f = ms.frames[i]
            f.placement = pin.SE3(f.placement.rotation, w * f.placement.translation)
            ms.frames[i] = f
        self.scaled_model, self.scaled_data = ms, ms.createData()
        self.any_prismatic = bool(km.prismatic.any())
        self.q_scale = np.where(km.prismatic, w, 1.0)
        # damping λ|δq|² in scaled coordinates is λ δq_sᵀ diag(1/q_scale²) δq_s
        self.damp_diag = 1.0 / self.q_scale**2 if self.any_prismatic else None
        self.lo_s, self.hi_s = km.lower * self.q_scale, km.upper * self.q_scale
        self.lob_s = np.maximum(self.lo_s, -_BIG)
        self.hib_s = np.minimum(self.hi_s, _BIG)

    def nearest(self, T: np.ndarray, k: int) -> np.ndarray:
        """Indices of (up to) k bank configurations nearest to pose T, nearest first.

        Distance: ``|p - p_t|² + _ROT_WEIGHT · ½ |R - R_t|²_F``, where ``½ |R - R_t|²_F =
        2 (1 - cos θ)`` for the rotation angle θ between them, so a half turn weighs like
        0.63 m. Position dominates because a seed near the target *position* converges far
        more often than one near its orientation: with this weight, 20 % fewer iterations per
        restart on the Panda and UR5 than with equal weights (1 m like a half turn). The
        candidates are the ``_BANK_CANDIDATES`` nearest by position (one float32
        matrix-vector product and a partition: 19 µs for 8000, as fast as a k-d tree query).
        """
        p = T[:3, 3].astype(np.float32)
        d = self.P2 - self.P @ (2.0 * p)  # |P - p|² - |p|²
        m = min(_BANK_CANDIDATES, len(d))
        idx = np.argpartition(d, m - 1)[:m] if m < len(d) else np.arange(len(d))
        full = d[idx] + _ROT_WEIGHT * (3.0 - self.R[idx] @ T[:3, :3].ravel())
        order = np.argsort(full, kind="stable")[:k]
        return idx[order]


def _seed_bank(km: KinematicModel, fid: int) -> _SeedBank:
    """The restart bank of a frame of a model (built on first use, then cached)."""
    cache = km.__dict__.setdefault("_ik_seed_banks", {})
    bank = cache.get(fid)
    if bank is None:
        bank = cache[fid] = _SeedBank(km, fid)
    return bank


class _Solver:
    """One IK request: validated settings and the iteration kernels."""

    def __init__(
        self,
        km: KinematicModel,
        target: SE3,
        frame: str | None,
        mask: np.ndarray,
        joint_weights: np.ndarray | None,
        posture: np.ndarray | None,
        posture_weight: float,
        damping: float,
        max_step: float | None,
        solver: str,
    ):
        self.km = km
        self.model = km.model
        self.data = km.data
        self.fid = km.frame_id(frame)
        T = target._T
        self.Rt_T = T[:3, :3].T
        self.pt = T[:3, 3]
        self.Mt_inv = pin.SE3(T).inverse()
        self.mask = mask
        self.full = mask is _FULL or bool(mask.all())
        if self.full:
            self.rows = self.pos_rows = self.rot_rows = _ALL3
        else:
            self.rows = np.flatnonzero(mask)
            self.pos_rows = np.flatnonzero(mask[:3])
            self.rot_rows = np.flatnonzero(mask[3:])
        self.n = km.nv
        self.Wq = None if joint_weights is None else np.diag(joint_weights)
        self.posture = posture
        self.mu = posture_weight
        self.wbar = damping
        self.lo = km.lower
        self.hi = km.upper
        self.cont = km.continuous
        self.any_cont = km.any_continuous
        self.max_step = max_step
        self.solver = solver
        self.simple = self.full and posture is None and joint_weights is None
        self.target = target

    # The restart bank (and the position weight and scaled model that come with it) is built
    # on the first request that iterates: a closed-form answer never needs it.
    @cached_property
    def bank(self) -> _SeedBank:
        return _seed_bank(self.km, self.fid)

    @cached_property
    def pw(self) -> float:
        return self.bank.position_weight

    @cached_property
    def Mt_inv_scaled(self) -> Any:
        T = self.target._T
        return pin.SE3(T[:3, :3], self.pw * T[:3, 3]).inverse()

    # -- error and its Jacobian ----------------------------------------------------------
    def evaluate(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(e, A, position error, rotation error) at q (masked rows for e and A)."""
        model, data, fid = self.model, self.data, self.fid
        pin.computeJointJacobians(model, data, q)
        M = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LOCAL)
        if J.ndim == 1:
            J = J.reshape(6, 1)
        pw = self.pw
        if self.full:
            Me = self.Mt_inv * M
            e = pin.log6(Me).vector
            Jl = pin.Jlog6(Me)
            t = Me.translation
            w = e[3:]
            pe, re = math.sqrt(t.dot(t)), math.sqrt(w.dot(w))
            e[:3] *= pw
            Jl[:3] *= pw
            return e, Jl @ J, pe, re
        ER = self.Rt_T @ M.rotation
        e = np.empty(6)
        e[:3] = self.Rt_T @ (M.translation - self.pt)
        e[3:] = pin.log3(ER)
        A = np.empty((6, self.n))
        A[:3] = ER @ J[:3]
        A[3:] = pin.Jlog3(ER) @ J[3:]
        ep, er = e[:3][self.pos_rows], e[3:][self.rot_rows]
        pe, re = math.sqrt(ep.dot(ep)), math.sqrt(er.dot(er))
        e[:3] *= pw
        A[:3] *= pw
        return e[self.rows], A[self.rows], pe, re

    def errors(self, q: np.ndarray) -> tuple[float, float]:
        """(position error [m], rotation error [rad]) of q by a fresh FK (masked rows)."""
        pin.forwardKinematics(self.model, self.data, q)
        M = pin.updateFramePlacement(self.model, self.data, self.fid)
        if self.full:
            Me = self.Mt_inv * M
            t = Me.translation
            w = pin.log3(Me.rotation)
            return math.sqrt(t.dot(t)), math.sqrt(w.dot(w))
        ER = self.Rt_T @ M.rotation
        ep = (self.Rt_T @ (M.translation - self.pt))[self.pos_rows]
        er = pin.log3(ER)[self.rot_rows]
        return math.sqrt(ep.dot(ep)), math.sqrt(er.dot(er))

    # -- one step ------------------------------------------------------------------------
    def step(self, q: np.ndarray, e: np.ndarray, A: np.ndarray, lam: float) -> np.ndarray:
        """The configuration after the damped, bounded step from q (the QP solution)."""
        H = A.T @ A
        g = A.T @ e
        n = self.n
        if self.Wq is None:
            H.flat[:: n + 1] += lam
        else:
            H += lam * self.Wq
        if self.posture is not None:
            d = self.posture - q
            if self.any_cont:
                d[self.cont] = (d[self.cont] + math.pi) % TWO_PI - math.pi
            _, s, Vt = np.linalg.svd(A)
            rank = int(np.sum(s > 1e-9 * s[0])) if len(s) and s[0] > 0 else 0
            Z = Vt[rank:].T
            if Z.shape[1]:
                PN = Z @ Z.T
                H += self.mu * PN
                g = g - self.mu * (PN @ d)
        lo, hi = self.lo, self.hi
        if self.max_step is not None:  # the step bound narrows the box around q
            lo = np.maximum(lo, q - self.max_step)
            hi = np.minimum(hi, q + self.max_step)
        return bounded_step(H, g, q, lo, hi, self.solver)

    def wrap(self, q: np.ndarray) -> np.ndarray:
        if self.any_cont:
            q[self.cont] = (q[self.cont] + math.pi) % TWO_PI - math.pi
        return q

    # -- one attempt ---------------------------------------------------------------------
    def attempt_simple(
        self,
        q: np.ndarray,
        tol_p: float,
        tol_r: float,
        max_iterations: int,
        deadline: float | None,
        window: int = 2,
    ) -> tuple[np.ndarray, float, int, str]:
        """:meth:`attempt` for the common case, with the kernels inlined.

        The common case is a full pose with no posture, joint weights or step bound; the
        iteration is the same, with about half the Python overhead: the Jacobian and the normal
        equations are formed only at accepted points (a rejected step reuses them with more
        damping), and a step that crosses a limit goes straight to daqp.
        """
        bank, fid, n, wbar = self.bank, self.fid, self.n, self.wbar
        model, data = bank.scaled_model, bank.scaled_data  # lengths scaled by pw (see _SeedBank)
        lo, hi, lob, hib = bank.lo_s, bank.hi_s, bank.lob_s, bank.hib_s
        pw = self.pw
        Mt_inv = self.Mt_inv_scaled
        scaled_q = bank.any_prismatic
        damp_diag = bank.damp_diag
        if scaled_q:
            q = q * bank.q_scale
        cjj, upd, gfj, log6, jlog6 = (
            pin.computeJointJacobians,
            pin.updateFramePlacement,
            pin.getFrameJacobian,
            pin.log6,
            pin.Jlog6,
        )
        one_dof = n == 1
        solver = self.solver
        use_daqp = solver == "daqp"
        empty, sense = _EMPTY[n], _SENSE[n]
        llt = _llt(n)
        sqrt = math.sqrt
        perf = time.perf_counter
        wrap = self.any_cont
        near = 4.0 * (pw * pw * tol_p * tol_p + tol_r * tol_r)  # below it, test the tolerances
        # iterate to half the tolerances: the last Gauss-Newton step usually lands far below
        # them anyway, and the margin keeps |log6| itself below the tolerance
        tp, tr = _MARGIN * tol_p * pw, _MARGIN * tol_r  # tp: scaled translation
        tol_ps = tol_p * pw
        H = np.empty((n, n))
        Hd = H.reshape(-1)[:: n + 1]  # a view of H's diagonal
        g = added = None

        cjj(model, data, q)
        Me = Mt_inv * upd(model, data, fid)
        e = log6(Me).vector
        cost = float(e.dot(e))
        pe = re = math.inf
        if cost < near:  # |v| and |t| differ at second order, so test the true errors here
            t, w = Me.translation, e[3:]
            pe, re = sqrt(t.dot(t)), sqrt(w.dot(w))
        window = window or _first_window(cost)
        extra = 1.0
        it = 0
        history = [cost]
        outcome = "converged"
        while True:
            if pe <= tp and re <= tr:
                break
            if it >= max_iterations:
                outcome = "converged" if pe <= tol_ps and re <= tol_r else "max_iterations"
                break
            if deadline is not None and perf() > deadline:
                outcome = "converged" if pe <= tol_ps and re <= tol_r else "timeout"
                break
            if g is None:  # normal equations at the current (just accepted) q
                J = gfj(model, data, fid, _LOCAL)
                if one_dof:
                    J = J.reshape(6, 1)
                A = jlog6(Me) @ J
                At = A.T
                np.matmul(At, A, out=H)
                g = At @ e
                added = 0.0
            lam = (wbar + _DAMP_C * cost) * extra + 1e-12
            if damp_diag is None:
                Hd += lam - added
            else:
                Hd += (lam - added) * damp_diag
            added = lam
            llt.compute(H)  # no info() check (it costs as much as the solve): a failed
            x = q - llt.solve(g)  # factorisation gives a step whose cost is rejected below
            xc = x.clip(lo, hi)
            if xc.tobytes() != x.tobytes():  # a limit is active: the QP decides
                sol = None
                if use_daqp:
                    sol, _, flag, _ = daqp.solve(H, g, empty, hib - q, lob - q, sense)
                    if flag != 1:
                        sol = None
                if sol is None:
                    x = bounded_step(H.copy(), g, q, lo, hi, solver)
                else:
                    x = (q + sol).clip(lo, hi)
            if wrap:
                x = self.wrap(x)
            it += 1
            cjj(model, data, x)
            Mx = Mt_inv * upd(model, data, fid)
            ex = log6(Mx).vector
            cx = float(ex.dot(ex))
            if cx <= cost:
                q, e, Me, cost = x, ex, Mx, cx
                if cost < near:
                    t, w = Me.translation, e[3:]
                    pe, re = sqrt(t.dot(t)), sqrt(w.dot(w))
                extra = max(extra * _EXTRA_DOWN, _EXTRA_MIN)
                g = None
            else:
                extra *= 10.0  # reject the step, damp harder (H and g stay those of q)
                if extra > 1e6:
                    outcome = "converged" if pe <= tol_ps and re <= tol_r else "stalled"
                    break
            history.append(cost)
            if len(history) > window and cost > _STALL_RATIO * history[-window - 1]:
                # too little progress over the window: a local minimum -- unless already close
                # and still improving (linear convergence at a workspace-boundary target)
                if cost > _CLOSE or (
                    len(history) > _NEAR_WINDOW and cost > 0.999 * history[-_NEAR_WINDOW - 1]
                ):  # (or as close as it gets, e.g. near a singularity: then within tolerance)
                    outcome = "converged" if pe <= tol_ps and re <= tol_r else "stalled"
                    break
        return (q / bank.q_scale if scaled_q else q), cost, it, outcome

    def attempt(
        self,
        q: np.ndarray,
        tol_p: float,
        tol_r: float,
        max_iterations: int,
        deadline: float | None,
        window: int = 2,
    ) -> tuple[np.ndarray, float, int, str]:
        """Iterate from q; returns (q, cost, iterations, outcome).

        The outcome is one of "converged", "stalled", "max_iterations" or "timeout".
        """
        e, A, pe, re = self.evaluate(q)
        cost = float(e.dot(e))
        window = window or _first_window(cost)
        extra = 1.0
        it = 0
        posture = self.posture is not None
        history = [cost]
        perf = time.perf_counter
        tp, tr = _MARGIN * tol_p, _MARGIN * tol_r  # as in attempt_simple
        while True:
            on_target = pe <= tp and re <= tr
            if on_target and not posture:
                return q, cost, it, "converged"
            if it >= max_iterations:
                done = pe <= tol_p and re <= tol_r
                return q, cost, it, "converged" if done else "max_iterations"
            if deadline is not None and perf() > deadline:
                return q, cost, it, "converged" if pe <= tol_p and re <= tol_r else "timeout"
            lam = (self.wbar + _DAMP_C * cost) * extra + 1e-12
            x = self.step(q, e, A, lam)
            it += 1
            if on_target and float(np.abs(x - q).max()) < 1e-7:
                return q, cost, it, "converged"  # posture: settled in the null space
            if self.any_cont:
                x = self.wrap(x)
            e2, A2, pe2, re2 = self.evaluate(x)
            cost2 = float(e2.dot(e2))
            if cost2 <= cost or (posture and pe2 <= tp and re2 <= tr):
                q, e, A, pe, re, cost = x, e2, A2, pe2, re2, cost2
                extra = max(extra * _EXTRA_DOWN, _EXTRA_MIN)
            else:
                extra *= 10.0  # reject the step, damp harder
                if extra > 1e6:
                    done = not posture and pe <= tol_p and re <= tol_r
                    return q, cost, it, "converged" if done else "stalled"
            history.append(cost)
            w = window
            if len(history) > w and cost > _STALL_RATIO * history[-w - 1] and not on_target:
                if cost > _CLOSE or (
                    len(history) > _NEAR_WINDOW and cost > 0.999 * history[-_NEAR_WINDOW - 1]
                ):  # too little progress: a local minimum (or as close as it gets)
                    done = not posture and pe <= tol_p and re <= tol_r
                    return q, cost, it, "converged" if done else "stalled"


def solve_ik(
    km: KinematicModel,
    target: SE3,
    q0: object = None,
    frame: str | None = None,
    *,
    mask: str | Sequence[bool] | None = None,
    position_tolerance: float = 1e-6,
    rotation_tolerance: float = 1e-6,
    max_iterations: int = 100,
    max_restarts: int = 100,
    timeout: float | None = 0.05,
    damping: float = 1e-9,
    max_step: float | None = None,
    joint_weights: object = None,
    posture: object = None,
    posture_weight: float = 1.0,
    solver: str = "daqp",
    rng: int | np.random.Generator | None = None,
    allow_q0_outside_limits: bool = False,
    seeds: Sequence[object] | Callable[[], Sequence[object]] = (),
    analytic: Callable[[SE3], Sequence[AnalyticSolution]] | bool = True,
    method: str = "auto",
) -> IKResult:
    """Inverse kinematics of one target pose, with hard joint limits.

    Args:
        km: The model.
        target: ``T_world_target`` (SE3).
        q0: (nq,) start configuration; None starts from the model's neutral configuration.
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
        timeout: Time budget for the whole request [s]; None for no budget.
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

    The first request for a frame of a model builds its restart bank (``SEED_BANK_SIZE``
    FK evaluations, about 30 ms), before the clock of the request starts.

    Returns:
        An :class:`IKResult`; an unreachable target gives ``success=False`` with a reason.

    Raises:
        InvalidInput: Bad target, q0, mask, tolerances, weights or solver name; q0 outside
            the limits (unless allowed).
        FrameNotFound: Unknown frame.
        SolverError: The QP solver failed on a step (the problem is attached).
    """
    banks = km.__dict__.get("_ik_seed_banks")
    if banks is None or km.frame_id(frame) not in banks:
        _seed_bank(km, km.frame_id(frame))  # one-time set-up, outside the time budget
    t_start = time.perf_counter()
    if not isinstance(target, SE3):
        raise InvalidInput(f"target must be an SE3 (T_world_target), got {type(target).__name__}")
    m = parse_mask(mask, km.approach_axis)
    tol_p = as_scalar(position_tolerance, "position_tolerance")
    tol_r = as_scalar(rotation_tolerance, "rotation_tolerance")
    if tol_p <= 0 or tol_r <= 0:
        raise InvalidInput(f"tolerances must be > 0, got position {tol_p}, rotation {tol_r}")
    if not isinstance(max_iterations, (int, np.integer)) or max_iterations < 1:
        raise InvalidInput(f"max_iterations must be a positive integer, got {max_iterations!r}")
    if not isinstance(max_restarts, (int, np.integer)) or max_restarts < 0:
        raise InvalidInput(f"max_restarts must be an integer >= 0, got {max_restarts!r}")
    if timeout is not None:
        timeout = as_scalar(timeout, "timeout")
        if timeout <= 0:
            raise InvalidInput(f"timeout must be > 0 seconds or None, got {timeout}")
    damp = as_scalar(damping, "damping")
    if damp <= 0:
        raise InvalidInput(f"damping must be > 0, got {damp}")
    if max_step is not None:
        max_step = as_scalar(max_step, "max_step")
        if max_step <= 0:
            raise InvalidInput(f"max_step must be > 0 or None, got {max_step}")
    wq = None
    if joint_weights is not None:
        wq = as_vector(joint_weights, km.nv, "joint_weights")
        if np.any(wq <= 0):
            raise InvalidInput("joint_weights must all be > 0")
    post = None
    if posture is not None:
        post = np.array(km.check_q(posture, "posture"))
    mu = as_scalar(posture_weight, "posture_weight")
    if mu < 0:
        raise InvalidInput(f"posture_weight must be >= 0, got {mu}")
    solver = _check_solver(solver)
    if rng is not None and not (
        isinstance(rng, np.random.Generator)
        or (isinstance(rng, (int, np.integer)) and not isinstance(rng, bool))
    ):
        as_rng(rng)  # raises; the generator itself is made only when a restart needs it
    gen: np.random.Generator | None = None
    if q0 is None:
        q = km.neutral()
    else:
        q = np.array(km.check_q(q0, "q0"), dtype=float)
        if not km.within_limits(q):
            if not allow_q0_outside_limits:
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
            q = np.clip(q, km.lower, km.upper)
    seed_source: Sequence[object] | Callable[[], Sequence[object]] = seeds
    extra_seeds: list[np.ndarray] | None = None
    s = _Solver(km, target, frame, m, wq, post, mu, damp, max_step, solver)
    q = s.wrap(q)
    if method not in ("auto", "numerical"):
        raise InvalidInput(f"method must be 'auto' or 'numerical', got {method!r}")
    if analytic is True:
        analytic = closed_form_solver(km) or False
    if analytic is not False and s.full and s.fid == km.tool_frame_id:
        q_ref = q.copy()

        def closed_form() -> list[np.ndarray]:
            Q = np.array([x.q for x in analytic(target)]).reshape(-1, km.nq)
            if not np.isfinite(Q).all():  # cannot happen for an SE3 target; never pass NaN on
                Q = Q[np.isfinite(Q).all(axis=1)]
            return [s.wrap(x) for x in nearest_copies(km, Q, q_ref)]

        sols = None
        if method == "auto" and s.simple and max_step is None:
            sols = closed_form()
            if sols:
                pe, re = s.errors(sols[0])
                if pe <= tol_p and re <= tol_r:
                    return IKResult(
                        q=sols[0],
                        success=True,
                        position_error=pe,
                        rotation_error=re,
                        iterations=0,
                        restarts=0,
                        reason="converged",
                        duration=time.perf_counter() - t_start,
                    )
                q = sols.pop(0)  # not quite on target (tolerances below round-off): iterate
        user_seeds = seed_source

        def with_closed_form() -> list[object]:  # closed-form solutions first, then the caller's
            first = closed_form() if sols is None else sols
            return first + list(user_seeds() if callable(user_seeds) else user_seeds)

        seed_source = with_closed_form

    deadline = None if timeout is None else t_start + timeout
    best_q, best_cost = q.copy(), math.inf
    iterations = restarts = attempts = stalled = 0
    outcome = "max_iterations"
    order: np.ndarray | None = None
    while True:
        attempts += 1
        run = s.attempt_simple if s.simple and max_step is None else s.attempt
        window = _window(restarts)
        q, cost, its, outcome = run(q, tol_p, tol_r, max_iterations, deadline, window)
        iterations += its
        if cost < best_cost or outcome == "converged":
            best_q, best_cost = q.copy(), cost
        if outcome == "converged" or outcome == "timeout":
            break
        stalled += outcome == "stalled"
        if restarts >= max_restarts:
            outcome = "max_restarts" if max_restarts > 0 else outcome
            break
        if deadline is not None and time.perf_counter() > deadline:
            outcome = "timeout"
            break
        # next start: the caller's extra seeds, then the nearest bank configurations, then
        # fresh random ones
        if extra_seeds is None:  # evaluated only when a restart is needed
            raw = seed_source() if callable(seed_source) else seed_source
            extra_seeds = [km.check_q(x, "seeds[k]") for x in raw]
            extra_seeds = [x for x in extra_seeds if km.within_limits(x)]
        k = restarts - len(extra_seeds)
        if k < 0:
            q = s.wrap(np.array(extra_seeds[restarts]))
        else:
            if order is None:
                order = _seed_bank(km, s.fid).nearest(target._T, _BANK_RESTARTS)
            if k < len(order):
                q = s.wrap(np.array(_seed_bank(km, s.fid).Q[order[k]]))
            else:
                if gen is None:
                    gen = as_rng(rng)
                q = s.wrap(km.random_q(gen))
        restarts += 1

    q_final = s.wrap(best_q.clip(km.lower, km.upper))
    # success from an independent FK of the returned q, never from the loop's bookkeeping
    pe, re = s.errors(q_final)
    success = pe <= tol_p and re <= tol_r and km.within_limits(q_final)
    if success:
        reason = "converged"
    elif attempts >= 2 and stalled == attempts - (outcome == "timeout"):
        reason = "unreachable-looking"
    else:
        reason = (
            outcome
            if outcome in ("max_iterations", "max_restarts", "timeout")
            else "max_iterations"
        )
    return IKResult(
        q=q_final,
        success=bool(success),
        position_error=pe,
        rotation_error=re,
        iterations=iterations,
        restarts=restarts,
        reason=reason,
        duration=time.perf_counter() - t_start,
    )


def pose_error(km: KinematicModel, q: object, target: SE3, frame: str | None = None) -> np.ndarray:
    """``log6(T_target⁻¹ T(q))`` (6,), ``[v; ω]``: the error measure of the IK benchmark."""
    from ..kinematics import fk

    return (target.inverse() @ fk(km, q, frame)).log()
