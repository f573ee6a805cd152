"""Matplotlib plots for estimation: paths, covariance ellipses, landmarks, errors with ±3σ."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_matrix, as_scalar, as_vector
from ..errors import InvalidInput


def ellipse_points(
    mean: ArrayLike, P: ArrayLike, confidence: float = 0.95, n: int = 72
) -> np.ndarray:
    """(n, 2) points of the ``confidence`` ellipse of a 2-D Gaussian.

    Raises:
        InvalidInput: Bad ``mean``, ``P``, ``confidence`` or ``n`` (the message says which, and what
            is allowed).
    """
    from scipy.stats import chi2

    m = as_vector(mean, 2, "mean")
    C = as_matrix(P, (2, 2), "P")
    c = as_scalar(confidence, "confidence")
    if not 0 < c < 1:
        raise InvalidInput(f"confidence must be in (0, 1), got {c}")
    w, V = np.linalg.eigh(0.5 * (C + C.T))
    if np.any(w < -1e-12):
        raise InvalidInput("P must be positive semi-definite")
    k = math.sqrt(chi2.ppf(c, 2))
    a = np.linspace(0, 2 * math.pi, n)
    return (V @ (np.sqrt(np.maximum(w, 0))[:, None] * np.vstack([np.cos(a), np.sin(a)])) * k).T + m


def plot_ellipse(
    ax: Any, mean: ArrayLike, P: ArrayLike, confidence: float = 0.95, **kw: Any
) -> Any:
    """Draw the ``confidence`` covariance ellipse on ``ax``."""
    pts = ellipse_points(mean, P, confidence)
    return ax.plot(pts[:, 0], pts[:, 1], **kw)[0]


def plot_paths(
    true: object = None,
    estimate: ArrayLike | None = None,
    ax: Any = None,
    P: list[Any] | None = None,
    every: int = 20,
    confidence: float = 0.95,
) -> Any:
    """True and estimated (N, 3) paths, with covariance ellipses every ``every`` steps."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    if true is not None:
        T = np.asarray(true, float)
        ax.plot(T[:, 0], T[:, 1], "k-", lw=1.2, label="true")
    if estimate is not None:
        E = np.asarray(estimate, float)
        ax.plot(E[:, 0], E[:, 1], "b--", lw=1.2, label="estimate")
        if P is not None:
            for k in range(0, len(E), max(1, every)):
                plot_ellipse(
                    ax, E[k, :2], np.asarray(P[k])[:2, :2], confidence, color="tab:orange", lw=0.8
                )
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    return ax


def plot_landmarks(
    ax: Any,
    true: object = None,
    estimates: object = None,
    covariances: list[Any] | None = None,
    confidence: float = 0.95,
) -> Any:
    """True landmarks (green x), estimates (red dots) with their ellipses."""
    if true is not None:
        L = np.asarray(true, float)
        ax.plot(L[:, 0], L[:, 1], "gx", ms=8, label="landmarks")
    if estimates is not None:
        E = np.asarray(estimates, float)
        ax.plot(E[:, 0], E[:, 1], "r.", label="estimated")
        for k, C in enumerate(covariances or []):
            plot_ellipse(ax, E[k], C, confidence, color="r", lw=0.6)
    return ax


def plot_error(
    t: ArrayLike,
    true: object,
    estimate: ArrayLike,
    P: list[Any],
    axes: Any = None,
    labels: tuple[str, ...] = ("x [m]", "y [m]", "θ [rad]"),
) -> Any:
    """Estimation error against time with ±3σ bounds; the heading error is wrapped."""
    import matplotlib.pyplot as plt

    tt = np.asarray(t, float)
    e = np.asarray(true, float) - np.asarray(estimate, float)
    if e.shape[1] >= 3:
        e[:, 2] = (e[:, 2] + math.pi) % (2 * math.pi) - math.pi
    sig = np.sqrt(np.array([np.diag(np.asarray(p))[: e.shape[1]] for p in P]))
    if axes is None:
        _, axes = plt.subplots(e.shape[1], 1, sharex=True, figsize=(7, 2.2 * e.shape[1]))
    for j, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(tt, e[:, j], "b-", lw=1)
        ax.fill_between(
            tt, -3 * sig[:, j], 3 * sig[:, j], color="tab:orange", alpha=0.3, label="±3σ"
        )
        ax.set_ylabel(labels[j] if j < len(labels) else f"e{j}")
        ax.grid(True, alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    return axes
