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

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import as_matrix, as_vector
from ..errors import InvalidInput

Residual = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _sym(P: np.ndarray) -> np.ndarray:
    return 0.5 * (P + P.T)


def check_covariance(P: object, n: int, name: str) -> np.ndarray:
    """A symmetric positive semi-definite (n, n) covariance, or :class:`InvalidInput`.

    Raises:
        InvalidInput: An argument has the wrong shape, type or value (the message says which and
            what is allowed).
    """
    M = as_matrix(P, (n, n), name)
    if not np.allclose(M, M.T, atol=1e-12, rtol=1e-9):
        raise InvalidInput(f"{name} must be symmetric")
    if np.min(np.linalg.eigvalsh(_sym(M))) < -1e-12 * max(1.0, float(np.abs(M).max())):
        raise InvalidInput(f"{name} must be positive semi-definite")
    return _sym(M)


def kf_predict(
    x: np.ndarray,
    P: np.ndarray,
    F: np.ndarray,
    V: np.ndarray,
    G: np.ndarray | None = None,
    u: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Linear prediction ``(F x + G u, F P Fᵀ + V)``."""
    xp = F @ x if G is None or u is None else F @ x + G @ u
    return xp, _sym(F @ P @ F.T + V)


def ekf_predict(
    x: np.ndarray, P: np.ndarray, fx: np.ndarray, Fx: np.ndarray, Fv: np.ndarray, V: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """EKF prediction: the new mean ``fx = f(x, u)`` and ``Fx P Fxᵀ + Fv V Fvᵀ``."""
    return np.asarray(fx, float), _sym(Fx @ P @ Fx.T + Fv @ V @ Fv.T)


def ekf_update(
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
        self, F: object, G: object, H: object, V: object, W: object, x0: object, P0: object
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

    def predict(self, u: object = None) -> tuple[np.ndarray, np.ndarray]:
        """``x⁺ = F x + G u``, ``P⁺ = F P Fᵀ + V``; returns the new (x, P).

        Raises:
            InvalidInput: An argument has the wrong shape, type or value (the message says which and
                what is allowed).
        """
        uu = None
        if u is not None:
            if self.G is None:
                raise InvalidInput("this filter has no input matrix G; call predict() without u")
            uu = as_vector(u, self.G.shape[1], "u")
        x0, P0 = self.x, self.P
        self.x, self.P = kf_predict(self.x, self.P, self.F, self.V, self.G, uu)
        self.history.append(Step(x0, P0, self.x, self.P))
        return self.x, self.P

    def update(self, z: object) -> tuple[np.ndarray, np.ndarray]:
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

    def __init__(self, x0: object, P0: object, residual: Residual = np.subtract):
        self.x = as_vector(x0, None, "x0")
        self.P = check_covariance(P0, len(self.x), "P0")
        self.residual = residual
        self.history: list[Step] = []

    def predict(self, fx: object, Fx: object, Fv: object, V: object) -> None:
        """Prediction with the new mean ``f(x, u)`` and its Jacobians."""
        x0, P0 = self.x, self.P
        self.x, self.P = ekf_predict(
            self.x,
            self.P,
            as_vector(fx, len(self.x), "f(x)"),
            np.asarray(Fx, float),
            np.asarray(Fv, float),
            np.asarray(V, float),
        )
        self.history.append(Step(x0, P0, self.x, self.P))

    def update(
        self,
        z: object,
        z_hat: object,
        H: object,
        W: object,
        Hw: object = None,
        residual: Residual | None = None,
    ) -> None:
        """Correction with a measurement and its model evaluated at the current mean."""
        x0, P0 = self.x, self.P
        self.x, self.P, nu, S, K = ekf_update(
            self.x,
            self.P,
            np.asarray(z, float),
            np.asarray(z_hat, float),
            np.asarray(H, float),
            np.asarray(W, float),
            None if Hw is None else np.asarray(Hw, float),
            residual or self.residual,
        )
        self.history.append(Step(x0, P0, self.x, self.P, nu, S, K))


def uncertainty(P: object) -> float:
    """The scalar uncertainty ``sqrt(det P)`` of the notes (proportional to the ellipse area).

    Raises:
        InvalidInput: An argument has the wrong shape, type or value (the message says which and
            what is allowed).
    """
    M = np.asarray(P, dtype=float)
    if M.ndim != 2 or M.shape[0] != M.shape[1]:
        raise InvalidInput(f"P must be square, got shape {M.shape}")
    return float(np.sqrt(max(np.linalg.det(M), 0.0)))
