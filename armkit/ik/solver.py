"""The iteration of numerical IK: the error, its Jacobian, a damped bounded step, attempts.

See :mod:`armkit.ik.numerical` for the method; :class:`Problem` holds one request's
validated settings and runs attempts from given starts.
"""

from __future__ import annotations

import math
import time
from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin

from ..models.model import KinematicModel
from ..spatial import SE3
from ..spatial._math import TWO_PI
from . import qp as _qp
from .qp import _EMPTY, _SENSE, bounded_step, cholesky, clip
from .seeds import SeedBank, seed_bank

_ALL3 = np.arange(3)
FULL = np.ones(6, dtype=bool)
FULL.flags.writeable = False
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
_cjj, _upd, _gfj = pin.computeJointJacobians, pin.updateFramePlacement, pin.getFrameJacobian
_log6, _jlog6 = pin.log6, pin.Jlog6


def window_after(restarts: int) -> int:
    """Stall window of an attempt after this many restarts (0: decided by _first_window)."""
    for below, w in _STALL_WINDOWS:
        if restarts < below:
            return w
    return _STALL_WINDOW


def is_far(cost: float) -> bool:
    """True if a start this costly is not worth iterating from before a nearer seed."""
    return cost >= _NEAR_START_COST


def _first_window(cost: float) -> int:
    """Stall window of the first attempt (from the caller's q0), given its starting cost."""
    return _NEAR_START_WINDOW if cost < _NEAR_START_COST else 1


class Problem:
    """One IK request: its target, validated settings (a ``Settings``) and the kernels."""

    def __init__(self, km: KinematicModel, target: SE3, frame: str | None, settings: Any):
        self.km = km
        self.model = km.model
        self.data = km.data
        self.fid = km.frame_id(frame)
        T = target._T
        self.Mt_inv = pin.SE3(T).inverse()
        self.mask = mask = settings.mask
        self.full = mask is FULL or bool(mask.all())
        if self.full:
            self.rows = self.pos_rows = self.rot_rows = _ALL3
        else:
            self.Rt_T = T[:3, :3].T
            self.pt = T[:3, 3]
            self.rows = np.flatnonzero(mask)
            self.pos_rows = np.flatnonzero(mask[:3])
            self.rot_rows = np.flatnonzero(mask[3:])
        self.n = km.nv
        wq = settings.joint_weights
        self.Wq = None if wq is None else np.diag(wq)
        self.posture = settings.posture
        self.mu = settings.posture_weight
        self.wbar = settings.damping
        self.lo = km.lower
        self.hi = km.upper
        self.cont = km.continuous
        self.any_cont = km.any_continuous
        self.max_step = settings.max_step
        self.solver = settings.solver
        self.simple = self.full and self.posture is None and wq is None
        self.target = target
        self.feasible: Any = None  # solve_ik's extra test of a solution (e.g. collision-free)

    # The restart bank (and the position weight and scaled model that come with it) is built
    # on the first request that iterates: a closed-form answer never needs it.
    @cached_property
    def bank(self) -> SeedBank:
        """The model frame's restart bank (built on first use, cached on the model)."""
        return seed_bank(self.km, self.fid)

    @cached_property
    def pw(self) -> float:
        """Weight of position errors [1/m] against rotation errors in the cost."""
        return self.bank.position_weight

    @cached_property
    def Mt_inv_scaled(self) -> Any:
        """The inverse target pose on the length-scaled model (a ``pinocchio.SE3``)."""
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

    def start_cost(self, q: np.ndarray) -> float:
        """The weighted cost ``|e|²`` at q, as the common-case attempt measures it (one FK)."""
        bank = self.bank
        model, data = bank.scaled_model, bank.scaled_data
        pin.forwardKinematics(model, data, q * bank.q_scale if bank.any_prismatic else q)
        e = pin.log6(self.Mt_inv_scaled * pin.updateFramePlacement(model, data, self.fid)).vector
        return float(e.dot(e))

    def wrap(self, q: np.ndarray) -> np.ndarray:
        """Continuous joints of q wrapped into [-π, π), in place; returns q."""
        if self.any_cont:
            q[self.cont] = (q[self.cont] + math.pi) % TWO_PI - math.pi
        return q

    # -- one attempt ---------------------------------------------------------------------
    @cached_property
    def linear(self) -> _Scaled | _General:
        """How this request's error is measured and stepped (:class:`_Scaled` if it can be)."""
        fast = self.simple and self.max_step is None
        return _Scaled(self) if fast else _General(self)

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

        Levenberg-Marquardt on the weighted error: a damped step bounded by the joint limits,
        kept if the cost does not rise, else retried with ten times the damping. The attempt
        ends on target, at the iteration or time budget, or when it stalls (the cost has not
        halved over ``window`` iterations). The outcome is one of "converged", "stalled",
        "max_iterations" or "timeout".
        """
        lin = self.linear
        q = lin.enter(q, tol_p, tol_r)
        cost, pe, re = lin.at(q)
        lin.accept()
        window = window or _first_window(cost)
        tol_p *= lin.length_unit  # lengths in the linearisation's unit
        # iterate to half the tolerances: the last Gauss-Newton step usually lands far below
        # them anyway, and the margin keeps |log6| itself below the tolerance
        tp, tr = _MARGIN * tol_p, _MARGIN * tol_r
        posture = self.posture is not None
        extra, it, history, perf = 1.0, 0, [cost], time.perf_counter
        while True:
            on_target = pe <= tp and re <= tr
            if on_target and not posture:
                outcome = "converged"
                break
            if it >= max_iterations:
                outcome = "max_iterations"
                break
            if deadline is not None and perf() > deadline:
                outcome = "timeout"
                break
            x = lin.step(q, (self.wbar + _DAMP_C * cost) * extra + 1e-12)
            it += 1
            if on_target and float(np.abs(x - q).max()) < 1e-7:
                outcome = "converged"  # posture: settled in the null space
                break
            if self.any_cont:
                x = self.wrap(x)
            cost2, pe2, re2 = lin.at(x)
            if cost2 <= cost or (posture and pe2 <= tp and re2 <= tr):
                lin.accept()
                q, cost, pe, re = x, cost2, pe2, re2
                extra = max(extra * _EXTRA_DOWN, _EXTRA_MIN)
            else:
                extra *= 10.0  # reject the step, damp harder
                if extra > 1e6:
                    outcome = "stalled"
                    break
            history.append(cost)
            if len(history) > window and cost > _STALL_RATIO * history[-window - 1]:
                # too little progress over the window: a local minimum -- unless already close
                # and still improving (linear convergence at a workspace-boundary target)
                if not on_target and (
                    cost > _CLOSE
                    or (len(history) > _NEAR_WINDOW and cost > 0.999 * history[-_NEAR_WINDOW - 1])
                ):  # (or as close as it gets, e.g. near a singularity: then within tolerance)
                    outcome = "stalled"
                    break
        if outcome != "converged" and pe <= tol_p and re <= tol_r:
            if not (posture and outcome == "stalled"):  # a posture's optimum was not reached
                outcome = "converged"
        return lin.leave(q), cost, it, outcome


class _General:
    """Error and step of any request: :meth:`Problem.evaluate` and :meth:`Problem.step`."""

    length_unit = 1.0

    def __init__(self, prob: Problem):
        self.prob = prob
        self.trial: tuple[np.ndarray, np.ndarray] | None = None

    def enter(self, q: np.ndarray, tol_p: float, tol_r: float) -> np.ndarray:
        return q

    def leave(self, q: np.ndarray) -> np.ndarray:
        return q

    def at(self, q: np.ndarray) -> tuple[float, float, float]:
        """(cost, position error, rotation error) at q; q becomes the trial point."""
        e, A, pe, re = self.prob.evaluate(q)
        self.trial = (e, A)
        return float(e.dot(e)), pe, re

    def accept(self) -> None:
        """The trial point becomes the point the next step is taken from."""
        self.e, self.A = self.trial  # type: ignore[misc]

    def step(self, q: np.ndarray, lam: float) -> np.ndarray:
        return self.prob.step(q, self.e, self.A, lam)


class _Scaled:
    """Error and step of the common request: a full pose; no posture, joint weights or step bound.

    The same iteration as :class:`_General`, with about half the Python overhead. It works on
    the restart bank's length-scaled model (lengths times the position weight, see
    :class:`~armkit.ik.seeds.SeedBank`), where ``|log6|²`` is the weighted cost itself; the
    normal equations are formed only at accepted points (a rejected step reuses them with more
    damping), and a step goes to the QP only when it crosses a limit. The errors (scaled
    lengths) are measured only near the target, where they and ``|log6|``'s parts differ at
    second order; farther away they are reported as infinite.
    """

    def __init__(self, prob: Problem):
        bank, n = prob.bank, prob.n
        self.model, self.data, self.fid = bank.scaled_model, bank.scaled_data, prob.fid
        self.length_unit = prob.pw
        self.Mt_inv = prob.Mt_inv_scaled
        self.q_scale = bank.q_scale if bank.any_prismatic else None
        self.lo, self.hi, self.lob, self.hib = bank.lo_s, bank.hi_s, bank.lob_s, bank.hib_s
        self.damp_diag = bank.damp_diag
        self.one_dof = n == 1
        self.solver = prob.solver
        self.use_daqp = prob.solver == "daqp"
        self.empty, self.sense = _EMPTY[n], _SENSE[n]
        self.chol = cholesky(n)
        self.H = np.empty((n, n))
        self.Hd = self.H.reshape(-1)[:: n + 1]  # a view of H's diagonal
        self.g: np.ndarray | None = None
        self.added = 0.0
        self.near = math.inf

    def enter(self, q: np.ndarray, tol_p: float, tol_r: float) -> np.ndarray:
        """The start in scaled coordinates; errors are measured below 4x the tolerances."""
        pw = self.length_unit
        self.near = 4.0 * (pw * pw * tol_p * tol_p + tol_r * tol_r)
        return q if self.q_scale is None else q * self.q_scale

    def leave(self, q: np.ndarray) -> np.ndarray:
        return q if self.q_scale is None else q / self.q_scale

    def at(self, q: np.ndarray) -> tuple[float, float, float]:
        """(cost, scaled position error, rotation error) at q; q becomes the trial point."""
        _cjj(self.model, self.data, q)
        Me = self.Mt_inv * _upd(self.model, self.data, self.fid)
        e = _log6(Me).vector
        cost = float(e.dot(e))
        self.trial = (e, Me)
        if cost < self.near:  # |v| and |t| differ at second order, so the true errors here
            t, w = Me.translation, e[3:]
            return cost, math.sqrt(t.dot(t)), math.sqrt(w.dot(w))
        return cost, math.inf, math.inf

    def accept(self) -> None:
        """The trial point becomes the point the next step is taken from.

        Its Jacobians are the ones last computed, so the next step forms the normal equations.
        """
        self.e, self.Me = self.trial
        self.g = None

    def step(self, q: np.ndarray, lam: float) -> np.ndarray:
        """The damped step from q, bounded by the limits (the QP only if one is crossed)."""
        H, g = self.H, self.g
        if g is None:  # normal equations at the current (just accepted) q
            J = _gfj(self.model, self.data, self.fid, _LOCAL)
            if self.one_dof:
                J = J.reshape(6, 1)
            A = _jlog6(self.Me) @ J
            At = A.T
            np.matmul(At, A, out=H)
            self.g = g = At @ self.e
            self.added = 0.0
        if self.damp_diag is None:
            self.Hd += lam - self.added
        else:
            self.Hd += (lam - self.added) * self.damp_diag
        self.added = lam
        x = q - self.chol(H, g)  # a failed factorisation gives a step the caller rejects
        xc = clip(x, self.lo, self.hi)
        if xc.tobytes() == x.tobytes():
            return x
        sol = None  # a limit is active: the QP decides
        if self.use_daqp:
            sol, _, flag, _ = _qp._daqp_solve(
                H, g, self.empty, self.hib - q, self.lob - q, self.sense
            )
            if flag != 1:
                sol = None
        if sol is None:
            return bounded_step(H.copy(), g, q, self.lo, self.hi, self.solver)
        return clip(q + sol, self.lo, self.hi)
