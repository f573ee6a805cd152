"""Manipulability measures and velocity ellipsoids (Corke, *RVC* §8.2).

All measures use the world-frame geometric Jacobian; the rows kept are set by ``axes``:
``"all"`` (6 rows, mixes units), ``"trans"`` (rows 0-2, [m/s]), ``"rot"`` (rows 3-5, [rad/s]),
or a list of row indices (``[0, 1]``: x and y, for a planar arm).
"""

from __future__ import annotations

from typing import Any, Literal, NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._validation import as_array, check_choice
from ..errors import InvalidInput, NotSupported
from ..models.model import KinematicModel, as_model
from .jacobians import jacobian

Method = Literal["yoshikawa", "invcondition", "minsingular", "asada"]
Axes = Literal["all", "trans", "rot"]
_ROWS = {"all": slice(0, 6), "trans": slice(0, 3), "rot": slice(3, 6)}
METHODS = ("yoshikawa", "invcondition", "minsingular", "asada")


class Ellipsoid(NamedTuple):
    """A velocity ellipsoid ``{J q̇ : |q̇| <= 1}`` (the rows of J chosen by ``axes``).

    Attributes:
        radii: (3,) semi-axis lengths, largest first [m/s or rad/s per unit joint speed].
        axes: (3, 3) unit principal directions as columns, in world axes.
        center: (3,) the frame origin in the world [m] (where to draw it).
    """

    radii: np.ndarray
    axes: np.ndarray
    center: np.ndarray


def _rows(axes: object) -> slice | list[int]:
    if isinstance(axes, str):
        return _ROWS[check_choice(axes, list(_ROWS), "axes")]
    try:
        arr = as_array(axes, "axes")
        idx = [int(i) for i in arr.ravel()] if arr.ndim == 1 and (arr == arr.round()).all() else []
    except (InvalidInput, OverflowError, ValueError):
        idx = []
    if not idx or len(set(idx)) != len(idx) or not all(0 <= i < 6 for i in idx):
        raise InvalidInput(
            f"axes must be 'all', 'trans', 'rot' or distinct Jacobian row indices in 0..5 "
            f"(e.g. [0, 1] for a planar arm's x, y), got {axes!r}"
        )
    return idx


def manipulability(
    km: KinematicModel,
    q: ArrayLike,
    method: Method = "yoshikawa",
    axes: Axes | list[int] = "all",
    *positional: Any,
    frame: str | None = None,
) -> float:
    """A scalar measure of how well the arm can move its frame at ``q``.

    * ``yoshikawa``: ``sqrt(det(J Jᵀ))`` (Yoshikawa 1985), the ellipsoid volume up to a constant.
    * ``invcondition``: ``σ_min / σ_max`` of J, in [0, 1].
    * ``minsingular``: ``σ_min`` of J.
    * ``asada``: ``λ_min / λ_max`` of the Cartesian inertia ``J⁺ᵀ M J⁺`` (Asada 1983, as in
      Corke's toolbox), with M the joint-space inertia from Pinocchio.

    Raises:
        InvalidInput: Unknown method or axes, bad ``q``.
        NotSupported: ``asada`` on a model without inertial parameters.
    """
    if positional:
        (frame,) = by_keyword(positional, "manipulability", frame=(frame, None))
    km = as_model(km)
    check_choice(method, METHODS, "method")
    sl = _rows(axes)
    qv = km.check_q(q)
    J = jacobian(km, qv, frame=frame, reference="world")[sl]
    if method in ("yoshikawa", "invcondition", "minsingular"):
        s = np.linalg.svd(J, compute_uv=False)
        m = J.shape[0]
        smin = s[m - 1] if len(s) >= m else 0.0  # fewer joints than rows: rank-deficient
        if method == "yoshikawa":
            # sqrt(det(J Jᵀ)) = the product of J's singular values; the product is accurate
            # near singularities, where det(J Jᵀ) drowns in round-off.
            return float(np.prod(s)) if len(s) >= m else 0.0
        if method == "minsingular":
            return float(smin)
        return float(smin / s[0]) if s[0] > 0 else 0.0
    if not km.has_inertia():
        raise NotSupported(
            f"Asada manipulability needs link inertias, and {km.name!r} has none; use "
            "method='yoshikawa', 'invcondition' or 'minsingular', or a model with <inertial> data"
        )
    M = pin.crba(km.model, km.data, qv)
    M = np.triu(M) + np.triu(M, 1).T
    Ji = np.linalg.pinv(J)
    Mx = Ji.T @ M @ Ji
    ev = np.linalg.eigvalsh(0.5 * (Mx + Mx.T))
    return float(ev[0] / ev[-1]) if ev[-1] > 0 else 0.0


def velocity_ellipsoid(
    km: KinematicModel,
    q: ArrayLike,
    axes: Literal["trans", "rot"] = "trans",
    *positional: Any,
    frame: str | None = None,
) -> Ellipsoid:
    """Principal radii and directions of the velocity ellipsoid at ``q``.

    From the SVD ``J = U Σ Vᵀ`` of the chosen rows: radii σᵢ (largest first), axes the columns
    of U.

    Raises:
        InvalidInput: ``axes`` not "trans" or "rot", bad ``q``.
    """
    if positional:
        (frame,) = by_keyword(positional, "velocity_ellipsoid", frame=(frame, None))
    km = as_model(km)
    check_choice(axes, ["trans", "rot"], "axes")
    qv = km.check_q(q)
    fid = km.frame_id(frame)
    J = jacobian(km, qv, frame=frame, reference="world")[_ROWS[axes]]
    U, s, _ = np.linalg.svd(J)
    radii = np.zeros(3)
    radii[: len(s)] = s
    center = np.array(km.data.oMf[fid].translation)
    return Ellipsoid(radii=radii, axes=U, center=center)
