"""The 2π copies of a revolute-joint solution that lie inside the joint limits.

A revolute joint reaches the same pose at ``q + 2πk`` for every integer ``k``. Closed-form
solvers return angles wrapped into one turn, but joint ranges need not be that turn: the Puma's
textbook limits put q₂ in [-45°, 225°] and q₃ in [-225°, 45°], a UR joint spans ±2π. These two
functions turn wrapped solutions into joint coordinates inside the limits.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike

from .._native import kernel
from .._validation import as_array
from ..errors import InvalidInput
from ..models.model import KinematicModel, as_model
from ..spatial._math import TWO_PI

_C = kernel("closedform")  # nearest_row, compiled when built

#: A solution this close outside a limit (round-off of the closed form) counts as on it.
LIMIT_SLACK = 1e-12


def nearest_copies(km: KinematicModel, Q: ArrayLike, ref: np.ndarray) -> np.ndarray:
    """Solutions ``Q`` (m, nq) as the copies nearest ``ref`` inside the limits, nearest first.

    Each revolute joint of each row is moved by the multiple of 2π that brings it nearest
    ``ref`` while inside the joint's limits (joints with a range over 2π have several copies
    inside). Rows with a joint that has no copy inside the limits are dropped; the rest are
    sorted by their distance to ``ref``. Prismatic joints are left as they are.

    Since ``ref`` is inside the limits, the copy nearest it is within π of it; when that copy
    is outside a limit, the only candidate left is its neighbour toward the inside.
    """
    km = as_model(km)
    S = as_array(Q, "Q")
    if S.ndim not in (1, 2) or S.shape[-1] != km.nq or not np.isfinite(S).all():
        raise InvalidInput(f"Q must be finite rows of {km.nq} joint coordinates, got {S.shape}")
    S = S.reshape(-1, km.nq)
    ref = km.check_q(ref, "ref")
    turn = _turns(km)  # 2π for revolute joints, 0 for prismatic ones
    C = S + turn * np.round((ref - S) * _INV_TWO_PI)  # the copy nearest ref
    lo, hi = km.lower, km.upper
    below, above = C < lo, C > hi
    if below.any() or above.any():
        C = C + turn * below - turn * above
        C = C[((C >= lo) & (C <= hi)).all(axis=1)]
    d = C - ref
    return C[np.argsort(np.einsum("ij,ij->i", d, d), kind="stable")]


_INV_TWO_PI = 1.0 / TWO_PI
_HUGE = 1e300


def nearest_row(
    km: KinematicModel, rows: list[tuple[float, ...]], ref: np.ndarray
) -> np.ndarray | None:
    """The first row of :func:`nearest_copies` (the copy nearest ``ref``), or None.

    The same rule written on floats, for a closed form's handful of rows: about half the cost
    of the array version on eight rows of six joints, which matters on the hot path of
    ``robot.ik``. The compiled kernel (``native/closedform.cpp``) runs it when compiled; this is its
    reference. ``ref`` is a float64 array of the model's size.
    """
    if _C is not None:
        packed = km.cache.get("copies.spec_packed")
        if packed is None:
            packed = np.column_stack([km.lower, km.upper, _turns(km)])
            km.cache["copies.spec_packed"] = packed
        best_c = _C.nearest_row(rows, ref, packed)
        return None if best_c is None else np.array(best_c)
    spec = km.cache.get("copies.spec")
    if spec is None:
        spec = list(zip(km.lower.tolist(), km.upper.tolist(), _turns(km).tolist(), strict=True))
        km.cache["copies.spec"] = spec
    refl = ref.tolist()
    best, best_d = None, math.inf
    for row in rows:
        d = 0.0
        out = []
        for v, x, (lo, hi, turn) in zip(row, refl, spec):  # noqa: B905 (same length)
            if not -_HUGE < v < _HUGE:  # NaN or infinite: no copy of this row
                break
            c = v + turn * round((x - v) * _INV_TWO_PI) if turn else v
            if c < lo:
                c += turn
            elif c > hi:
                c -= turn
            if not lo <= c <= hi:  # also false for NaN
                break
            out.append(c)
            e = c - x
            d += e * e
        else:
            if d < best_d:
                best, best_d = out, d
    return None if best is None else np.array(best)


def _turns(km: KinematicModel) -> np.ndarray:
    turn = km.cache.get("copies.turns")
    if turn is None:
        turn = km.cache["copies.turns"] = np.where(km.prismatic, 0.0, TWO_PI)
    return turn


def joint_copies(value: float, lower: float, upper: float, revolute: bool) -> list[float]:
    """Every ``value + 2πk`` inside ``[lower, upper]``, ascending (revolute joints).

    A continuous joint (infinite limits) keeps its one wrapped value; a prismatic joint keeps
    ``value`` if it is inside. Values within ``LIMIT_SLACK`` outside a limit are put on it.
    """
    if not revolute or not (math.isfinite(lower) and math.isfinite(upper)):
        if lower - LIMIT_SLACK <= value <= upper + LIMIT_SLACK:
            return [min(max(value, lower), upper)]
        return []
    k0 = math.ceil((lower - LIMIT_SLACK - value) / TWO_PI)
    k1 = math.floor((upper + LIMIT_SLACK - value) / TWO_PI)
    return [min(max(value + TWO_PI * k, lower), upper) for k in range(k0, k1 + 1)]


def copies_within_limits(km: KinematicModel, q: np.ndarray) -> list[np.ndarray]:
    """Every configuration equal to ``q`` up to 2π per revolute joint and inside the limits.

    The product over joints of :func:`joint_copies`: a joint with two copies inside its range
    doubles the count. Empty when some joint has no copy inside.
    """
    km = as_model(km)
    q = km.check_q(q)
    rev = ~km.prismatic
    per_joint = [
        joint_copies(float(v), float(lo), float(hi), bool(r))
        for v, lo, hi, r in zip(q, km.lower, km.upper, rev, strict=True)
    ]
    return [np.array(c) for c in itertools.product(*per_joint)]


def copy_within_limits(km: KinematicModel, q: np.ndarray) -> np.ndarray | None:
    """One configuration equal to ``q`` up to 2π per revolute joint inside the limits, or None.

    The first of :func:`copies_within_limits` without building the others (a UR5 with ±2π
    joints has 64 copies of each solution, all with the same kinematics).
    """
    km = as_model(km)
    q = km.check_q(q)
    out = []
    for v, lo, hi, r in zip(q, km.lower, km.upper, ~km.prismatic, strict=True):
        c = joint_copies(float(v), float(lo), float(hi), bool(r))
        if not c:
            return None
        out.append(c[0])
    return np.array(out)
