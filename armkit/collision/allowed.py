r"""The pairs a robot without an SRDF need not check: always colliding, or provably apart.

MoveIt's setup assistant disables, besides adjacent links, the pairs that collide in (almost)
every sampled configuration and those that collide in none. "None in a thousand samples" is
not "never": a pair that meets only in a corner of the joint box would go unchecked. Without
an SRDF armkit disables only what it knows:

* **Always**: pairs in collision on the meshes (or within ``TOUCHING``, 0.1 mm: exact contact
  is decided by round-off) in every one of ``SAMPLES`` seeded random configurations inside the
  limits (housings that overlap or touch by construction, such as the hubs of a spherical
  wrist).
* **Proven apart**: pairs whose spheres (the sphere model's, which contain the geometry:
  :mod:`armkit.collision.spheres`) stay apart over the whole joint box. The distance
  :math:`d(q)` between a sphere of each changes by at most :math:`\sum_k \rho_k |\Delta q_k|`
  over the joints k between the two bodies, where :math:`\rho_k` bounds the distance from
  joint k to the centres it moves (the joint placements' lengths down to that body, plus the
  farthest centre's offset in it; 1 for a prismatic joint, plus the stroke of the prismatic
  joints below it). So on a box of half widths :math:`h` about :math:`q_c`,
  :math:`d \ge d(q_c) - \sum_k \rho_k h_k`; where that exceeds the two radii for every pair of
  spheres, the geometries cannot meet there. Branch and bound splits the box along its
  largest :math:`\rho_k h_k` until every cell is proven (the pair is disabled), two spheres
  touch at a cell's centre (it stays checked), or ``MAX_CELLS`` cells were tried (it stays
  checked).

The result depends only on the robot's kinematics and geometry: it is kept in the user's cache
(:mod:`armkit._cache`) under a digest of the URDF text, the locked joints, the joint limits and
the geometry itself (meshes included), so a changed URDF or mesh computes it again.
"""

from __future__ import annotations

import hashlib
from typing import Any

import numpy as np

from .. import _cache
from ..kinematics.batch import joint_placements

#: Configurations sampled for the always-colliding pairs (seeded).
SAMPLES = 1000
#: Closer than this [m] counts as in collision for the always-colliding pairs: housings built
#: to touch (a DH robot's base and shoulder hub share a face) are then in collision in every
#: sample, not in most (exact contact is decided by round-off).
TOUCHING = 1e-4
#: The most cells the proof of one pair may take before the pair stays checked.
MAX_CELLS = 20_000
#: Changes when the method does: older cache entries are then ignored.
VERSION = 3


def digest(cm: Any) -> str:
    """A digest of what the result depends on (see the module docstring)."""
    from .meshes import mesh_arrays

    km = cm.km
    h = hashlib.sha256(f"allowed-pairs v{VERSION} samples {SAMPLES}".encode())
    h.update(km.urdf.encode())
    h.update(repr(sorted((km._init_args.get("locked_joints") or {}).items())).encode())
    h.update(np.ascontiguousarray(np.r_[km.lower, km.upper], dtype=float).tobytes())
    for o in cm.geometry.geometryObjects:
        h.update(f"{o.name} {o.parentJoint}".encode())
        h.update(np.asarray(o.placement.homogeneous, dtype=float).tobytes())
        g = o.geometry
        if hasattr(g, "num_tris"):
            V, T = mesh_arrays(g)
            h.update(np.ascontiguousarray(V, dtype=float).tobytes())
            h.update(np.ascontiguousarray(T, dtype=np.int64).tobytes())
        else:
            h.update(type(g).__name__.encode())
            g.computeLocalAABB()
            h.update(np.r_[g.aabb_local.min_, g.aabb_local.max_].astype(float).tobytes())
    return h.hexdigest()


def unneeded(cm: Any) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """(always, proven apart): the candidate pairs of ``cm`` that need no check.

    The candidates are the pairs of geometries on bodies not joined by one joint, whatever an
    SRDF or an earlier call disabled. Read from the cache when it holds them, else computed
    and kept there.
    """
    key = digest(cm)
    pairs = cm.candidate_pairs
    kept = _cache.load("allowed-pairs", key)
    if isinstance(kept, dict):
        try:
            always = [(int(i), int(j)) for i, j in kept["always"]]
            apart = [(int(i), int(j)) for i, j in kept["apart"]]
            if set(always + apart) <= set(pairs):
                return always, apart
        except (TypeError, KeyError, ValueError):  # not what this module writes
            pass
    always = always_colliding(cm, pairs)
    apart = [p for p in pairs if p not in always and proven_apart(cm, *p)]
    _cache.store("allowed-pairs", key, {"always": always, "apart": apart})
    return always, apart


def always_colliding(cm: Any, pairs: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """The pairs in collision in every one of ``SAMPLES`` seeded random configurations."""
    import pinocchio as pin

    geom = pin.GeometryModel()
    for o in cm.geometry.geometryObjects:
        geom.addGeometryObject(o)
    for i, j in pairs:
        geom.addCollisionPair(pin.CollisionPair(i, j))
    model = cm.km.model
    data, gdata = model.createData(), geom.createData()
    for request in gdata.collisionRequests:  # touching counts: see TOUCHING
        request.security_margin = TOUCHING
    rng = np.random.default_rng(0)
    hits = np.zeros(len(pairs), dtype=int)
    for _ in range(SAMPLES):
        pin.computeCollisions(model, data, geom, gdata, cm.km.random_q(rng), False)
        hits += np.array([r.isCollision() for r in gdata.collisionResults], dtype=int)
    return [p for p, h in zip(pairs, hits, strict=True) if h == SAMPLES]


def _ancestors(parents: list[int], j: int) -> list[int]:
    """j, its parent, ... down to the universe (0)."""
    out = [j]
    while j > 0:
        j = parents[j]
        out.append(j)
    return out


def _rho(km: Any, chain: list[int], local: np.ndarray, lo, hi) -> dict[int, float]:
    """By q index: how far a unit turn or shift of each joint of ``chain`` can move the centre.

    ``chain`` runs from the body's joint towards the common ancestor (excluded).
    """
    model = km.model
    rho: dict[int, float] = {}
    reach = float(np.linalg.norm(local))  # from the body's joint to the centre
    for j in chain:
        iq = model.joints[j].idx_q
        prismatic = bool(km.prismatic[iq])
        rho[iq] = 1.0 if prismatic else reach
        if prismatic:  # its stroke moves everything below it
            reach += max(abs(lo[iq]), abs(hi[iq]))
        reach += float(np.linalg.norm(model.jointPlacements[j].translation))
    return rho


def proven_apart(cm: Any, ga: int, gb: int) -> bool:
    """True if geometries ga and gb's spheres are apart over the whole joint box."""
    sm, km = cm.spheres, cm.km
    model = km.model
    parents = [int(p) for p in model.parents]
    ja, jb = int(sm.coarse_joint[ga]), int(sm.coarse_joint[gb])
    up_a, up_b = _ancestors(parents, ja), _ancestors(parents, jb)
    common = next(j for j in up_a if j in up_b)
    chain_a, chain_b = up_a[: up_a.index(common)], up_b[: up_b.index(common)]
    lo = np.where(np.isfinite(km.lower), km.lower, -np.pi)
    hi = np.where(np.isfinite(km.upper), km.upper, np.pi)
    ia, ib = np.flatnonzero(sm.owner == ga), np.flatnonzero(sm.owner == gb)
    ca, cb = sm.centres[ia], sm.centres[ib]  # each geometry's spheres, in its joint's frame
    radii = sm.radii[ia][:, None] + sm.radii[ib][None, :]
    rho = np.zeros(km.nq)
    for chain, local in ((chain_a, ca), (chain_b, cb)):
        far = local[np.argmax(np.linalg.norm(local, axis=1))]  # the farthest centre
        for iq, r in _rho(km, chain, far, lo, hi).items():
            rho[iq] = r
    moving = rho > 0.0
    centre = np.where(moving, 0.5 * (lo + hi), 0.0)[None]  # the other joints move both alike
    half = np.where(moving, 0.5 * (hi - lo), 0.0)[None]
    tried = 0
    while len(centre):
        tried += len(centre)
        if tried > MAX_CELLS:
            return False
        R, p = joint_placements(km, centre)
        xa = np.einsum("nij,sj->nsi", R[:, ja], ca) + p[:, ja, None]
        xb = np.einsum("nij,sj->nsi", R[:, jb], cb) + p[:, jb, None]
        d = np.linalg.norm(xa[:, :, None] - xb[:, None], axis=3) - radii  # (n, Sa, Sb) gaps
        gap = d.min(axis=(1, 2))
        if np.any(gap <= 0.0):
            return False  # two spheres touch at a cell's centre: no proof
        open_ = gap <= (half * rho).sum(axis=1)
        centre, half = centre[open_], half[open_]
        if not len(centre):
            return True
        k = np.argmax(half * rho, axis=1)  # split each open cell along its widest joint
        rows = np.arange(len(centre))
        half = half.copy()
        half[rows, k] *= 0.5
        left, right = centre.copy(), centre.copy()
        left[rows, k] -= half[rows, k]
        right[rows, k] += half[rows, k]
        centre, half = np.vstack([left, right]), np.vstack([half, half])
    return True
