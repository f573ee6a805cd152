r"""Kalman filter and EKF as pure predict/update steps, plus thin stateful classes with a log.

Notation of the course notes (Corke, *RVC* §6.1): state :math:`x`, covariance :math:`P`,
process noise :math:`V`, measurement noise :math:`W`, innovation :math:`\nu`, innovation
covariance :math:`S`, gain :math:`K`.

Linear model: :math:`x^+ = F x + G u + v`, :math:`z = H x + w`. Predict:
:math:`\hat x = F x + G u`, :math:`\hat P = F P F^\top + V`. Update:
:math:`\nu = z - H\hat x`, :math:`S = H \hat P H^\top + W`, :math:`K = \hat P H^\top S^{-1}`,
:math:`x = \hat x + K\nu` and the Joseph form
:math:`P = (I - KH)\hat P(I - KH)^\top + K W K^\top`, kept symmetric.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_matrix, as_vector
from ..errors import InvalidInput, SingularityError

Residual = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _sym(P: np.ndarray) -> np.ndarray:
    return 0.5 * (P + P.T)


#: Largest covariance entry accepted [unit²]: products of two of them stay finite.
MAX_COVARIANCE = 1e150


def check_covariance(P: ArrayLike, n: int, name: str = "P") -> np.ndarray:
    """A symmetric positive semi-definite (n, n) covariance, or :class:`InvalidInput`.

    Raises:
        InvalidInput: Bad ``P``, ``n`` or ``name`` (the message says which, and what is allowed).
    """
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1:
        raise InvalidInput(f"n must be a positive integer, got {n!r}")
    if not isinstance(name, str):
        raise InvalidInput(f"name must be a string, got {type(name).__name__}")
    M = as_matrix(P, (n, n), name)
    if float(np.abs(M).max()) > MAX_COVARIANCE:
        raise InvalidInput(
            f"{name} has entries above {MAX_COVARIANCE:g}; a covariance that large is not a belief"
        )
    if not np.allclose(M, M.T, atol=1e-12, rtol=1e-9):
        raise InvalidInput(f"{name} must be symmetric")
    if np.min(np.linalg.eigvalsh(_sym(M))) < -1e-12 * max(1.0, float(np.abs(M).max())):
        raise InvalidInput(f"{name} must be positive semi-definite")
    return _sym(M)


def _finite(*arrays: np.ndarray) -> None:
    for a in arrays:
        if not np.all(np.isfinite(a)):
            raise InvalidInput(
                "the step overflows (inputs too large for finite results); scale the problem"
            )


def kf_predict(
    x: ArrayLike,
    P: ArrayLike,
    F: ArrayLike,
    V: ArrayLike,
    G: ArrayLike | None = None,
    u: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Linear prediction ``(F x + G u, F P Fᵀ + V)``: x (n,), P, F, V (n, n), G (n, m), u (m,).

    Raises:
        InvalidInput: Wrong shapes, non-finite values, P or V not a covariance.
    """
    xv = as_vector(x, None, "x")
    n = len(xv)
    Pm, Vm = check_covariance(P, n, "P"), check_covariance(V, n, "V")
    Fm = as_matrix(F, (n, n), "F")
    Gm = uv = None
    if G is not None or u is not None:
        uv = as_vector(u, None, "u")
        Gm = as_matrix(G, (n, len(uv)), "G")
    with np.errstate(all="ignore"):
        xp, Pp = _kf_predict(xv, Pm, Fm, Vm, Gm, uv)
    _finite(xp, Pp)
    return xp, Pp


def _kf_predict(x, P, F, V, G=None, u=None):  # the kernel, on validated arrays
    xp = F @ x if G is None or u is None else F @ x + G @ u
    return xp, _sym(F @ P @ F.T + V)


def ekf_predict(
    x: ArrayLike, P: ArrayLike, fx: object, Fx: ArrayLike, Fv: ArrayLike, V: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """EKF prediction: the new mean ``fx = f(x, u)`` and ``Fx P Fxᵀ + Fv V Fvᵀ``.

    Shapes: x, fx (n,), P, Fx (n, n), Fv (n, m), V (m, m).

    Raises:
        InvalidInput: Wrong shapes, non-finite values, P or V not a covariance.
    """
    xv = as_vector(x, None, "x")
    n = len(xv)
    Pm = check_covariance(P, n, "P")
    Vm = as_matrix(V, (None, None), "V")
    Vm = check_covariance(Vm, len(Vm), "V")
    Fxm = as_matrix(Fx, (n, n), "Fx")
    Fvm = as_matrix(Fv, (n, len(Vm)), "Fv")
    with np.errstate(all="ignore"):
        xp, Pp = _ekf_predict(xv, Pm, as_vector(fx, n, "fx"), Fxm, Fvm, Vm)
    _finite(Pp)
    return xp, Pp


def _ekf_predict(x, P, fx, Fx, Fv, V):  # the kernel, on validated arrays
    return np.asarray(fx, float), _sym(Fx @ P @ Fx.T + Fv @ V @ Fv.T)


def ekf_update(
    x: ArrayLike,
    P: ArrayLike,
    z: ArrayLike,
    z_hat: ArrayLike,
    H: ArrayLike,
    W: ArrayLike,
    Hw: ArrayLike | None = None,
    residual: Residual = np.subtract,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """EKF (or KF) update with the Joseph form; see :func:`_ekf_update` for the arguments.

    Shapes: x (n,), P (n, n), z, z_hat (p,), H (p, n), W (r, r), Hw (p, r) (r = p if None).

    Raises:
        InvalidInput: Wrong shapes, non-finite values, P or W not a covariance, a residual
            that does not return p finite numbers.
        SingularityError: The innovation covariance S is singular (no noise and no
            uncertainty along a measured direction).
    """
    xv = as_vector(x, None, "x")
    n = len(xv)
    Pm = check_covariance(P, n, "P")
    zv = as_vector(z, None, "z")
    p = len(zv)
    zh = as_vector(z_hat, p, "z_hat")
    Hm = as_matrix(H, (p, n), "H")
    Wm = as_matrix(W, (None, None), "W")
    Wm = check_covariance(Wm, len(Wm), "W")
    Hwm = None if Hw is None else as_matrix(Hw, (p, len(Wm)), "Hw")
    if Hwm is None and len(Wm) != p:
        raise InvalidInput(f"W must be ({p}, {p}) without Hw, got {Wm.shape}")
    if not callable(residual):
        raise InvalidInput(f"residual must be a function (z, z_hat) -> (p,), got {residual!r}")
    nu = as_vector(residual(zv, zh), p, "residual(z, z_hat)")
    with np.errstate(all="ignore"):
        try:
            out = _ekf_update(xv, Pm, zv, zh, Hm, Wm, Hwm, lambda a, b: nu)
        except np.linalg.LinAlgError as e:
            raise SingularityError(f"the innovation covariance S is singular: {e}") from e
    _finite(*out)
    return out


def _ekf_update(
    x: np.ndarray,
    P: np.ndarray,
    z: np.ndarray,
    z_hat: np.ndarray,
    H: np.ndarray,
    W: np.ndarray,
    Hw: np.ndarray | None = None,
    residual: Residual = np.subtract,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """EKF (or KF) update with the Joseph form.

    Args:
        x: Prior mean.
        P: Prior covariance.
        z: Measurement.
        z_hat: Predicted measurement ``h(x)``.
        H: ∂h/∂x at x.
        W: Measurement noise covariance.
        Hw: ∂h/∂w (identity if None).
        residual: ``residual(z, z_hat)``, e.g. wrapping a bearing difference.

    Returns:
        ``(x⁺, P⁺, ν, S, K)``.
    """
    nu = np.asarray(residual(np.asarray(z, float), np.asarray(z_hat, float)), float)
    R = W if Hw is None else Hw @ W @ Hw.T
    PHt = P @ H.T
    S = _sym(H @ PHt + R)
    K = np.linalg.solve(S, PHt.T).T
    I_KH = np.eye(len(x)) - K @ H
    Pn = _sym(I_KH @ P @ I_KH.T + K @ R @ K.T)
    return x + K @ nu, Pn, nu, S, K


@dataclass
class Step:
    """One logged filter step (the prior, the posterior and what the update used)."""

    x_prior: np.ndarray
    P_prior: np.ndarray
    x: np.ndarray
    P: np.ndarray
    innovation: np.ndarray | None = None
    S: np.ndarray | None = None
    K: np.ndarray | None = None
    extra: dict[str, Any] = field(default_factory=dict)


class KalmanFilter:
    """Linear Kalman filter in the notes' form.

    Args:
        F: (n, n) state transition.
        G: (n, m) input matrix (None: no input).
        H: (p, n) measurement matrix.
        V: (n, n) process noise covariance.
        W: (p, p) measurement noise covariance.
        x0: (n,) initial mean.
        P0: (n, n) initial covariance.

    Attributes:
        x, P: The current estimate.
        history: A :class:`Step` per predict/update.
    """

    def __init__(
        self,
        F: ArrayLike,
        G: ArrayLike,
        H: ArrayLike,
        V: ArrayLike,
        W: ArrayLike,
        x0: ArrayLike,
        P0: ArrayLike,
    ):
        self.x = as_vector(x0, None, "x0")
        n = len(self.x)
        self.F = as_matrix(F, (n, n), "F")
        self.G = None if G is None else as_matrix(G, (n, None), "G")
        self.H = as_matrix(H, (None, n), "H")
        p = self.H.shape[0]
        self.V = check_covariance(V, n, "V")
        self.W = check_covariance(W, p, "W")
        self.P = check_covariance(P0, n, "P0")
        self.history: list[Step] = []

    def predict(self, u: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``x⁺ = F x + G u``, ``P⁺ = F P Fᵀ + V``; returns the new (x, P).

        Raises:
            InvalidInput: Bad ``u`` (the message says which, and what is allowed).
        """
        uu = None
        if u is not None:
            if self.G is None:
                raise InvalidInput("this filter has no input matrix G; call predict() without u")
            uu = as_vector(u, self.G.shape[1], "u")
        x0, P0 = self.x, self.P
        self.x, self.P = _kf_predict(self.x, self.P, self.F, self.V, self.G, uu)
        self.history.append(Step(x0, P0, self.x, self.P))
        return self.x, self.P

    def update(self, z: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Correct with measurement ``z``; returns the new (x, P)."""
        zz = as_vector(z, self.H.shape[0], "z")
        x0, P0 = self.x, self.P
        self.x, self.P, nu, S, K = ekf_update(self.x, self.P, zz, self.H @ self.x, self.H, self.W)
        self.history.append(Step(x0, P0, self.x, self.P, nu, S, K))
        return self.x, self.P


class EKF:
    """A stateful EKF over user-supplied models, logging every step.

    Args:
        x0, P0: Initial estimate.
        residual: Default ``residual(z, z_hat)`` for updates (e.g. bearing wrapping).
    """

    def __init__(self, x0: ArrayLike, P0: ArrayLike, residual: Residual = np.subtract):
        self.x = as_vector(x0, None, "x0")
        self.P = check_covariance(P0, len(self.x), "P0")
        self.residual = residual
        self.history: list[Step] = []

    def predict(self, fx: object, Fx: ArrayLike, Fv: ArrayLike, V: ArrayLike) -> None:
        """Prediction with the new mean ``f(x, u)`` and its Jacobians."""
        x0, P0 = self.x, self.P
        self.x, self.P = ekf_predict(self.x, self.P, fx, Fx, Fv, V)
        self.history.append(Step(x0, P0, self.x, self.P))

    def update(
        self,
        z: ArrayLike,
        z_hat: ArrayLike,
        H: ArrayLike,
        W: ArrayLike,
        Hw: ArrayLike | None = None,
        residual: Residual | None = None,
    ) -> None:
        """Correction with a measurement and its model evaluated at the current mean."""
        x0, P0 = self.x, self.P
        self.x, self.P, nu, S, K = ekf_update(
            self.x, self.P, z, z_hat, H, W, Hw, residual or self.residual
        )
        self.history.append(Step(x0, P0, self.x, self.P, nu, S, K))


def uncertainty(P: ArrayLike) -> float:
    """The scalar uncertainty ``sqrt(det P)`` of the notes (proportional to the ellipse area).

    Raises:
        InvalidInput: Bad ``P`` (the message says which, and what is allowed).
    """
    M = as_matrix(P, (None, None), "P")
    M = check_covariance(M, max(len(M), 1), "P")
    with np.errstate(all="ignore"):
        d = float(np.linalg.det(M))
    if not math.isfinite(d):
        raise InvalidInput("det P overflows; the covariance is too large")
    return math.sqrt(max(d, 0.0))
