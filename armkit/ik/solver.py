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
        model, data = bank.scaled_model, bank.scaled_data  # lengths scaled by pw (see SeedBank)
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
        chol = cholesky(n)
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
            x = q - chol(H, g)  # a failed factorisation gives a step rejected below
            xc = clip(x, lo, hi)
            if xc.tobytes() != x.tobytes():  # a limit is active: the QP decides
                sol = None
                if use_daqp:
                    sol, _, flag, _ = _qp._daqp_solve(H, g, empty, hib - q, lob - q, sense)
                    if flag != 1:
                        sol = None
                if sol is None:
                    x = bounded_step(H.copy(), g, q, lo, hi, solver)
                else:
                    x = clip(q + sol, lo, hi)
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
