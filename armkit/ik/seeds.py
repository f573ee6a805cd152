"""The restart bank of an IK model: seeded random configurations and their frame poses.

It also holds what the common-case iteration needs from the workspace's size: the weight of
position errors against rotation errors, and a copy of the model with its lengths scaled by
that weight (see :class:`SeedBank`).
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pinocchio as pin

from .._native import c_float64, kernel
from ..errors import InvalidInput
from ..kinematics.batch import chain_arrays, chain_placements
from ..models.model import KinematicModel, PerThreadData
from .qp import BIG

#: Configurations in the restart bank of each model (and frame).
SEED_BANK_SIZE = 8000
#: Restarts drawn from the bank (nearest first) before fresh random configurations.
BANK_RESTARTS = 32
_BANK_CANDIDATES = 128  # bank configurations nearest the target position, ranked in full
# The cost weighs position errors by _POSITION_WEIGHT / (RMS radius of the workspace), about
# 2 /m for arms the size of a Panda or a UR5. Position errors weighed above rotation errors
# widen the region an attempt converges from: 8 % fewer iterations per solve on the Panda and
# the UR5, 25 % fewer on the Puma560, than with equal weights.
_POSITION_WEIGHT = 1.3
_ROT_WEIGHT = 0.1  # weight of orientation against position when picking restart seeds
_BANK_SEED = 12345
_C = kernel("bank")  # nearest() on a grid, compiled when built
_PER_CELL = 4  # bank configurations per grid cell, on average, for the compiled query


class SeedBank:
    """Random configurations of a model with their frame poses, for restarts.

    Candidates are the ``_BANK_CANDIDATES`` configurations nearest the target position, ranked
    by the full distance of :meth:`nearest`. The bank's poses come from one vectorised FK of
    all its configurations in float32 (:func:`armkit.kinematics.batch.chain_placements`):
    seeds need no more than 1e-6 relative accuracy.
    """

    def __init__(self, km: KinematicModel, fid: int):
        lo = np.where(km.continuous, -math.pi, km.lower)
        hi = np.where(km.continuous, math.pi, km.upper)
        self.Q = Q = _uniform(_BANK_SEED, lo, hi, SEED_BANK_SIZE)
        R, P = _poses(km, Q, fid)
        self.P = P  # (N, 3) float32 positions
        self.P2 = np.einsum("ij,ij->i", P, P)  # |P|², for |P - p|² = |P|² - 2 P·p + |p|²
        self.R = R.reshape(len(Q), 9)
        Pt = np.ascontiguousarray(P.T, dtype=float)  # (3, N) contiguous: fast reductions
        spread = math.sqrt(float(((Pt - Pt.mean(axis=1, keepdims=True)) ** 2).sum(axis=0).mean()))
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
        self.scaled_model, self._scaled = ms, PerThreadData(ms)
        self.any_prismatic = bool(km.prismatic.any())
        self.q_scale = np.where(km.prismatic, w, 1.0)
        # damping λ|δq|² in scaled coordinates is λ δq_sᵀ diag(1/q_scale²) δq_s
        self.damp_diag = 1.0 / self.q_scale**2 if self.any_prismatic else None
        self.lo_s, self.hi_s = km.lower * self.q_scale, km.upper * self.q_scale
        self.lob_s = np.maximum(self.lo_s, -BIG)
        self.hib_s = np.minimum(self.hi_s, BIG)
        self._grid = _grid(P, self.R) if _C is not None else None

    @property
    def scaled_data(self) -> pin.Data:
        """The calling thread's ``pinocchio.Data`` of the scaled model."""
        return self._scaled.data

    def nearest(self, T: np.ndarray, k: int) -> np.ndarray | list[int]:
        """Indices of (up to) k bank configurations nearest to pose T, nearest first.

        Distance: ``|p - p_t|² + _ROT_WEIGHT · ½ |R - R_t|²_F``, where
        ``½ |R - R_t|²_F = 2 (1 - cos θ)`` for the rotation angle θ between them, so a half
        turn weighs like 0.63 m.
        Position dominates because a seed near the target *position* converges far more often
        than one near its orientation (fewer iterations per restart on the Panda and UR5 than
        with equal weights, 1 m like a half turn). The candidates are the ``_BANK_CANDIDATES``
        nearest by position (one float32 matrix-vector product and a partition). The ``bank``
        kernel (native/bank.c) answers the same on a grid of the positions, visiting a few
        hundred of them, when compiled; this is its reference. The two differ only in the order
        of seeds at equal distances (to float32 rounding).
        """
        if self._grid is not None:
            return _C.nearest(*self._grid, c_float64(T), k, _BANK_CANDIDATES, _ROT_WEIGHT)
        p = T[:3, 3].astype(np.float32)
        d = self.P2 - self.P @ (2.0 * p)  # |P - p|² - |p|²
        m = min(_BANK_CANDIDATES, len(d))
        idx = np.argpartition(d, m - 1)[:m] if m < len(d) else np.arange(len(d))
        Rt = T[:3, :3].ravel().astype(np.float32)
        full = d[idx] + _ROT_WEIGHT * (3.0 - self.R.take(idx, axis=0) @ Rt)
        order = np.argsort(full, kind="stable")[:k]
        return idx[order]


class RandomStarts:
    """IK's restarts past the bank: configurations uniform in the joint box, from ``rng``.

    A Generator is drawn from as given; a seed (an int, or None: 0) draws from SplitMix64
    (:func:`_uniform`), in blocks of ``_BLOCK`` configurations, one stream per seed. Not
    ``numpy.random``: its first import takes about 15 ms, which a restart would otherwise
    wait for inside the request's time budget.
    """

    _BLOCK = 64

    def __init__(self, km: KinematicModel, rng: object):
        self.lo = np.where(km.continuous, -math.pi, km.lower)
        self.hi = np.where(km.continuous, math.pi, km.upper)
        # (a Generator exists only once numpy.random is imported: no import to ask)
        random = sys.modules.get("numpy.random")
        self.gen = rng if random is not None and isinstance(rng, random.Generator) else None
        self.seed = 0 if self.gen is not None or rng is None else int(rng)  # type: ignore[call-overload]
        if self.seed < 0:
            raise InvalidInput(f"rng seed must be an integer >= 0, got {self.seed}")
        self.drawn = 0  # configurations drawn from the stream so far
        self.block = np.empty((0, len(self.lo)))

    def __call__(self) -> np.ndarray:
        """The next configuration."""
        if self.gen is not None:
            return self.gen.uniform(self.lo, self.hi)
        k = self.drawn % self._BLOCK
        if k == 0:  # the stream's next block: SplitMix64 from its counter so far
            skip = np.uint64(self.drawn * len(self.lo)) * np.uint64(0x9E3779B97F4A7C15)
            self.block = _uniform(int(np.uint64(self.seed) + skip), self.lo, self.hi, self._BLOCK)
        self.drawn += 1
        return self.block[k].copy()


def _uniform(seed: int, lo: np.ndarray, hi: np.ndarray, n: int) -> np.ndarray:
    """(n, len(lo)) configurations uniform in [lo, hi), from SplitMix64.

    ``lo + (hi - lo) u``, u the 53 high bits of :func:`_splitmix64`'s outputs / 2⁵³.

    Not ``numpy.random``: NumPy 2 imports it on first use, which a user's first ``robot.ik``
    would otherwise wait for.
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    u = (_splitmix64(seed, n * len(lo)) >> np.uint64(11)).astype(float) * 2.0**-53
    return lo + (hi - lo) * u.reshape(n, len(lo))


def _splitmix64(seed: int, n: int) -> np.ndarray:
    """The first n outputs of SplitMix64 from ``seed`` (Steele, Lea & Flood, OOPSLA 2014).

    Output k (1-based) is a hash of the counter ``seed + k·0x9E3779B97F4A7C15`` (mod 2⁶⁴), so
    the whole sequence is a few vectorised uint64 operations (NumPy wraps them mod 2⁶⁴).
    """
    z = np.uint64(seed) + np.arange(1, n + 1, dtype=np.uint64) * np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def _poses(km: KinematicModel, Q: np.ndarray, fid: int) -> tuple[np.ndarray, np.ndarray]:
    """The frame's rotations (N, 3, 3) and positions (N, 3), float32, for the bank ``Q``.

    With the ``bank`` kernel (``poses``: native/chain.h's FK in float64 on the cosines
    and sines NumPy computes in float32 for the whole bank at once, to 1e-7), else
    :func:`~armkit.kinematics.batch.chain_placements` in float32.
    """
    chain = chain_arrays(km) if _C is not None else None
    if chain is None:
        return chain_placements(km, Q, fid, np.float32)
    frame = km.model.frames[fid]
    F = np.r_[np.ravel(frame.placement.rotation), frame.placement.translation]
    R = np.empty((len(Q), 9), dtype=np.float32)
    P = np.empty((len(Q), 3), dtype=np.float32)
    q32 = Q.astype(np.float32)  # NumPy's float32 sin and cos are vectorised: 10 times faster
    _C.poses(*chain, c_float64(Q), np.cos(q32), np.sin(q32), int(frame.parentJoint), F, R, P)
    return R.reshape(-1, 3, 3), P


def _grid(P: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, ...]:
    """The bank's poses bucketed in a uniform grid, as the ``bank`` kernel's query reads them.

    Sorted by cell (a stable argsort), with each cell's start (see native/bank.c).
    """
    lo, hi = P.min(axis=0).astype(float), P.max(axis=0).astype(float)
    g = max(1, round((len(P) / _PER_CELL) ** (1.0 / 3.0)))
    h = np.maximum(hi - lo, 1e-9) / g
    cell = np.clip(np.floor((P - lo) / h), 0, g - 1).astype(np.int64)
    flat = (cell[:, 0] * g + cell[:, 1]) * g + cell[:, 2]
    order = np.argsort(flat, kind="stable")
    start = np.searchsorted(flat[order], np.arange(g**3 + 1)).astype(np.int32)
    P_sorted = np.ascontiguousarray(P[order], dtype=np.float32)
    R_sorted = np.ascontiguousarray(R[order], dtype=np.float32)
    return P_sorted, R_sorted, order.astype(np.int32), start, np.r_[lo, h, g].astype(float)


def seed_bank(km: KinematicModel, fid: int) -> SeedBank:
    """The restart bank of a frame of a model (built on first use, then cached)."""
    bank = km.cache.get(("seeds.bank", fid))
    if bank is None:
        bank = km.cache[("seeds.bank", fid)] = SeedBank(km, fid)
    return bank
