"""Box-constrained QP steps and Cholesky solves: the linear algebra of one IK iteration.

A damped Gauss-Newton step minimises ``½ δᵀHδ + gᵀδ``; when the unconstrained minimiser
``-H⁻¹g`` stays inside the joint limits it *is* the box-constrained QP's solution, so the QP
solver (daqp by default, osqp and others through qpsolvers) is only called when a bound is
active.
"""

from __future__ import annotations

import math
import threading
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

try:  # the ufunc np.clip wraps: a third of its cost on the 7-vectors of an IK step
    from numpy._core.umath import clip  # type: ignore[attr-defined]
except ImportError:  # NumPy 1.x
    from numpy.core.umath import clip  # type: ignore[no-redef]

from .._native import kernel
from .._validation import as_matrix, as_vector
from ..errors import InvalidInput, SolverError

_C = kernel("cholesky")  # the Cholesky solve, when compiled


def _daqp_solve(*args: Any) -> tuple:
    """``daqp.solve``, daqp imported on the first step that needs the QP.

    Most steps stay inside the limits and never call it; after the first call the import is
    a lookup.
    """
    import daqp

    return daqp.solve(*args)


#: QP solvers armkit accepts by name (those installed are usable).
SOLVERS = ("daqp", "osqp", "proxqp", "quadprog")
BIG = 1e10  # stands for an infinite bound inside the QP


def check_solver(solver: object) -> str:
    """``solver`` if it is a QP solver armkit can call here.

    Raises:
        InvalidInput: Not one of ``SOLVERS``, or not installed.
    """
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

    daqp is called through its own Python API (qpsolvers' wrapper costs more per call than the
    solve itself); the other solvers go through qpsolvers. The answer is projected
    onto the box, since solver tolerances (osqp's in particular) can leave it slightly outside.

    Raises:
        InvalidInput: H not a symmetric positive definite (n, n) matrix, or g, lb, ub not
            finite (n,) vectors (±inf bounds allowed), or lb > ub.
        SolverError: The solver failed; ``details`` holds the problem and its answer.
    """
    g = as_vector(g, None, "g")
    n = len(g)
    H = as_matrix(H, (n, n), "H")
    lb = as_vector(lb, n, "lb", finite=False)
    ub = as_vector(ub, n, "ub", finite=False)
    if np.isnan(lb).any() or np.isnan(ub).any() or (lb > ub).any():
        raise InvalidInput("bounds lb, ub must be numbers with lb <= ub (±inf allowed)")
    if not np.allclose(H, H.T, rtol=1e-9, atol=1e-12) or np.linalg.eigvalsh(H)[0] <= 0.0:
        raise InvalidInput("H must be symmetric positive definite")
    solver = check_solver(solver)
    lbq = np.maximum(lb, -BIG)
    ubq = np.minimum(ub, BIG)
    if solver == "daqp":
        Hs = H
        x, _, flag, info = _daqp_solve(H, g, _EMPTY[len(g)], ubq, lbq, _SENSE[len(g)])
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
    dq = cholesky(len(q))(np.ascontiguousarray(H), g)
    if not math.isfinite(float(dq.sum())):  # cannot happen for a damped H: a general solve
        dq = np.linalg.solve(H, g)
    x = q - dq
    xc = clip(x, lo, hi)
    if (xc == x).all():
        return xc
    if solver == "daqp":
        n = len(q)
        lob, hib = np.maximum(lo, -BIG), np.minimum(hi, BIG)
        sol, _, flag, _ = _daqp_solve(H, g, _EMPTY[n], hib - q, lob - q, _SENSE[n])
        if flag == 1:
            return clip(q + sol, lo, hi)
        H = H.copy()  # ill-conditioned at tiny damping: retry better conditioned
        H.flat[:: n + 1] += 1e-6 * (1.0 + float(H.trace()) / n)
    return clip(q + solve_box_qp(H, g, lo - q, hi - q, solver), lo, hi)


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


class _CholeskySolvers(threading.local):
    """n -> ``solve(H, g) = H⁻¹ g`` for a symmetric positive definite (n, n) float64 H.

    The ``cholesky`` kernel (native/cholesky.cpp) when compiled, else Eigen's LLT through
    eigenpy, which comes with Pinocchio (imported by a robot's first IK request). One factorisation
    per size and per thread. A failed factorisation gives a step that is not finite (NaN),
    which the callers reject.
    """

    def __init__(self) -> None:
        self.by_size: dict[int, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {}

    def __getitem__(self, n: int) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
        solve = self.by_size.get(n)
        if solve is None:
            solve = self.by_size[n] = _kernel_solve(n) if _C is not None else _eigen_solve(n)
        return solve


def _kernel_solve(n: int) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    solve_into, empty = _C.solve_into, np.empty

    def solve(H: np.ndarray, g: np.ndarray) -> np.ndarray:
        x = empty(n)
        solve_into(H, g, x)
        return x

    return solve


def _eigen_solve(n: int) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    import eigenpy  # 7 ms to import: only when an IK request first iterates

    llt, success, nan = eigenpy.LLT(n), eigenpy.ComputationInfo.Success, np.full(n, np.nan)

    def solve(H: np.ndarray, g: np.ndarray) -> np.ndarray:
        llt.compute(H)
        return llt.solve(g) if llt.info() == success else nan.copy()

    return solve


_EMPTY = _Empty()
_SENSE = _Sense()
_CHOLESKY = _CholeskySolvers()
cholesky = _CHOLESKY.__getitem__
