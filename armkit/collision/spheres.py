r"""A sphere model of the robot and the scene, for checking many configurations at once.

**Fitting** (conservative by construction). Each collision geometry's surface is sampled on a
grid of spacing ``h``: mesh triangles by a barycentric grid, boxes, cylinders and spheres by
their faces. The samples are cut into slices along the geometry's longest principal axis, each
about half as long as the geometry is thick; each slice gets the sphere centred on its samples'
bounding box whose radius reaches the farthest sample, plus ``h`` (every surface point is
within ``h`` of a sample) plus the configurable ``padding``. So every point of the surface
lies inside the union of the spheres; coal checks surfaces, so a configuration the spheres
call free is free on the meshes too.

**Checking.** Sphere centres move with their joints; for N configurations the joint placements
come from one vectorised FK (:func:`armkit.kinematics.batch.joint_placements`) and every
checked pair of spheres, and every sphere against every obstacle (exact sphere-box,
sphere-sphere and sphere-cylinder distances), is one NumPy expression over (N, pairs). The
sphere model answers "free" finally and "collision" only as a candidate, to be confirmed on
the meshes (VAMP's idea: check the states of an edge together). Today it serves distances
(``robot.distance``, which never exceed the true ones); motion and batch checks go straight to
coal's broad phase, since on the Panda one broad-phase mesh check (8-11 µs) costs less than
this NumPy evaluation per state (14-19 µs, see benchmarks/RESULTS.md).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: Surface sampling spacing [m] used for fitting.
SAMPLE_SPACING = 0.01


def surface_points(geometry: Any, spacing: float = SAMPLE_SPACING) -> np.ndarray:
    """(M, 3) points on a coal geometry's surface, no farther than ``spacing`` from any point."""
    name = type(geometry).__name__
    if name == "Sphere":
        r = float(geometry.radius)
        n = max(8, math.ceil(4 * math.pi * r * r / spacing**2))
        return r * _fibonacci_sphere(n)
    if name == "Box":
        return _box_points(np.asarray(geometry.halfSide, dtype=float), spacing)
    if name == "Cylinder":
        return _cylinder_points(float(geometry.radius), float(geometry.halfLength), spacing)
    if hasattr(geometry, "vertices") and hasattr(geometry, "num_tris"):
        V = np.asarray(geometry.vertices(), dtype=float)
        T = np.array(
            [[geometry.tri_indices(i)[k] for k in range(3)] for i in range(geometry.num_tris)]
        )
        return _triangle_points(V, T, spacing)
    geometry.computeLocalAABB()  # anything else: its box (still conservative)
    lo, hi = np.asarray(geometry.aabb_local.min_), np.asarray(geometry.aabb_local.max_)
    return _box_points(0.5 * (hi - lo), spacing) + 0.5 * (hi + lo)


def _fibonacci_sphere(n: int) -> np.ndarray:
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = math.pi * (1 + 5**0.5) * k
    r = np.sqrt(1 - z * z)
    return np.c_[r * np.cos(phi), r * np.sin(phi), z]


def _grid(a: float, b: float, spacing: float) -> np.ndarray:
    return np.linspace(a, b, max(2, math.ceil((b - a) / spacing) + 1))


def _box_points(half: np.ndarray, spacing: float) -> np.ndarray:
    pts = []
    for axis in range(3):
        u, v = [i for i in range(3) if i != axis]
        gu, gv = _grid(-half[u], half[u], spacing), _grid(-half[v], half[v], spacing)
        U, W = np.meshgrid(gu, gv)
        for sign in (-1.0, 1.0):
            P = np.zeros((U.size, 3))
            P[:, axis], P[:, u], P[:, v] = sign * half[axis], U.ravel(), W.ravel()
            pts.append(P)
    return np.vstack(pts)


def _cylinder_points(r: float, h: float, spacing: float) -> np.ndarray:
    n = max(8, math.ceil(2 * math.pi * r / spacing))
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    z = _grid(-h, h, spacing)
    A, Z = np.meshgrid(a, z)
    side = np.c_[r * np.cos(A.ravel()), r * np.sin(A.ravel()), Z.ravel()]
    caps = []
    for rr in _grid(0.0, r, spacing):
        m = max(1, math.ceil(2 * math.pi * rr / spacing))
        b = np.linspace(0, 2 * math.pi, m, endpoint=False)
        for zz in (-h, h):
            caps.append(np.c_[rr * np.cos(b), rr * np.sin(b), np.full(m, zz)])
    return np.vstack([side, *caps])


def _triangle_points(V: np.ndarray, T: np.ndarray, spacing: float) -> np.ndarray:
    pts = [V]
    A, B, C = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    longest = np.max(
        np.stack(
            [
                np.linalg.norm(B - A, axis=1),
                np.linalg.norm(C - B, axis=1),
                np.linalg.norm(A - C, axis=1),
            ]
        ),
        axis=0,
    )
    for k in np.unique(np.ceil(longest / spacing).astype(int)):
        if k < 1:
            continue
        sel = np.ceil(longest / spacing).astype(int) == k
        i, j = np.meshgrid(np.arange(k + 1), np.arange(k + 1))
        keep = i + j <= k
        u, v = (i[keep] / k)[None, :, None], (j[keep] / k)[None, :, None]
        a, b, c = A[sel][:, None], B[sel][:, None], C[sel][:, None]
        pts.append((a + u * (b - a) + v * (c - a)).reshape(-1, 3))
    return np.vstack(pts)


def fit_spheres(
    points: np.ndarray, spacing: float, padding: float
) -> tuple[np.ndarray, np.ndarray]:
    """(centres (S, 3), radii (S,)) covering ``points`` (see the module docstring)."""
    c0 = points.mean(axis=0)
    X = points - c0
    _, _, Vt = np.linalg.svd(X, full_matrices=False)
    axis = Vt[0]
    t = X @ axis
    length = float(t.max() - t.min())
    thickness = 2.0 * float(np.max(np.linalg.norm(X - np.outer(t, axis), axis=1)))
    k = max(1, min(64, math.ceil(2.0 * length / max(thickness, 1e-3))))
    edges = np.linspace(t.min(), t.max(), k + 1)
    which = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, k - 1)
    centres, radii = [], []
    for s in range(k):
        P = points[which == s]
        if not len(P):
            continue
        c = 0.5 * (P.min(axis=0) + P.max(axis=0))
        centres.append(c)
        radii.append(float(np.max(np.linalg.norm(P - c, axis=1))) + spacing + padding)
    return np.array(centres), np.array(radii)


class SphereModel:
    """The robot's collision geometry as spheres on its joints (see the module docstring).

    Args:
        cm: The :class:`~armkit.collision.CollisionModel` (its geometry and pairs).
        padding: Added to every radius [m] (0: as tight as the fit allows).
    """

    def __init__(self, cm: Any, padding: float = 0.0):
        self.cm = cm
        self.padding = float(padding)
        centres, radii, joint, owner = [], [], [], []
        for g, o in enumerate(cm.geometry.geometryObjects):
            P = surface_points(o.geometry) * np.asarray(o.meshScale)
            M = o.placement
            P = P @ np.asarray(M.rotation).T + np.asarray(M.translation)  # in the joint frame
            c, r = fit_spheres(P, SAMPLE_SPACING, self.padding)
            centres.append(c)
            radii.append(r)
            joint += [o.parentJoint] * len(r)
            owner += [g] * len(r)
        self.centres = np.vstack(centres)  # (S, 3) in their joint frames
        self.radii = np.concatenate(radii)
        self.joint = np.array(joint)
        self.owner = np.array(owner)  # the geometry each sphere covers
        by_geom: dict[int, np.ndarray] = {
            g: np.flatnonzero(self.owner == g) for g in range(len(cm.geometry.geometryObjects))
        }
        ia, ib, gp = [], [], []
        for k, (i, j) in enumerate(cm._pairs):
            a, b = np.meshgrid(by_geom[i], by_geom[j])
            ia.append(a.ravel())
            ib.append(b.ravel())
            gp.append(np.full(a.size, k))
        self.gp = np.concatenate(gp) if gp else np.zeros(0, int)  # fine pair -> geometry pair
        self.ia = np.concatenate(ia) if ia else np.zeros(0, int)
        self.ib = np.concatenate(ib) if ib else np.zeros(0, int)
        self.rsum2 = (self.radii[self.ia] + self.radii[self.ib]) ** 2
        # a coarse level: one sphere around each geometry's spheres, placed by its first
        # sphere's joint (they share it); a pair of geometries whose coarse spheres are apart
        # cannot have touching spheres
        n_geom = len(cm.geometry.geometryObjects)
        self.coarse_centre = np.zeros((n_geom, 3))
        self.coarse_radius = np.zeros(n_geom)
        self.coarse_joint = np.zeros(n_geom, dtype=int)
        for g, idx in by_geom.items():
            c = 0.5 * (self.centres[idx].min(axis=0) + self.centres[idx].max(axis=0))
            self.coarse_centre[g] = c
            self.coarse_radius[g] = np.max(
                np.linalg.norm(self.centres[idx] - c, axis=1) + self.radii[idx]
            )
            self.coarse_joint[g] = self.joint[idx[0]]
        pairs = np.array(cm._pairs, dtype=int).reshape(-1, 2)
        self.ga, self.gb = pairs[:, 0], pairs[:, 1]
        self.g_rsum2 = (self.coarse_radius[self.ga] + self.coarse_radius[self.gb]) ** 2

    def world_centres(self, Q: np.ndarray, placements: Any = None) -> np.ndarray:
        """(N, S, 3) sphere centres for each row of a validated ``Q`` (N, nq).

        ``placements``: the joints' ``(R, p)`` of :func:`joint_placements` when already known.
        """
        from ..kinematics.batch import joint_placements

        R, p = joint_placements(self.cm.km, Q) if placements is None else placements
        Rj, pj = R[:, self.joint], p[:, self.joint]
        return np.einsum("nsij,sj->nsi", Rj, self.centres) + pj

    def self_collision(
        self, C: np.ndarray, Q: np.ndarray | None = None, placements: Any = None
    ) -> np.ndarray:
        """(N,) candidate self-collisions from world centres ``C`` (N, S, 3).

        With ``Q`` the coarse level runs first: only configurations where some pair of
        geometry-bounding spheres overlaps get the sphere-by-sphere test.
        """
        out = np.zeros(len(C), dtype=bool)
        if not len(self.ia):
            return out
        if Q is None or not len(self.ga):
            d = C[:, self.ia] - C[:, self.ib]
            return ((d * d).sum(axis=2) < self.rsum2).any(axis=1)
        G = self._coarse_centres(Q, placements)
        dg = G[:, self.ga] - G[:, self.gb]
        near = (dg * dg).sum(axis=2) < self.g_rsum2  # (N, geometry pairs)
        rows, k = np.nonzero(near[:, self.gp])  # only the sphere pairs of near geometries
        if not len(rows):
            return out
        d = C[rows, self.ia[k]] - C[rows, self.ib[k]]
        hit = (d * d).sum(axis=1) < self.rsum2[k]
        out[rows[hit]] = True
        return out

    def _coarse_centres(self, Q: np.ndarray, placements: Any = None) -> np.ndarray:
        from ..kinematics.batch import joint_placements

        R, p = joint_placements(self.cm.km, Q) if placements is None else placements
        Rj, pj = R[:, self.coarse_joint], p[:, self.coarse_joint]
        return np.einsum("ngij,gj->ngi", Rj, self.coarse_centre) + pj

    def distance(self, q: np.ndarray, scene: Any, cm: Any) -> Any:
        """The smallest sphere distance at one configuration (see CollisionModel.distance)."""
        from .model import Distance

        C = self.world_centres(q[None])[0]
        names = cm._link
        best = (math.inf, ("", ""), np.full((2, 3), np.nan))
        if len(self.ia):
            v = C[self.ib] - C[self.ia]
            n = np.linalg.norm(v, axis=1)
            d = n - self.radii[self.ia] - self.radii[self.ib]
            k = int(np.argmin(d))
            u = v[k] / max(n[k], 1e-12)
            i, j = self.ia[k], self.ib[k]
            pts = np.array([C[i] + self.radii[i] * u, C[j] - self.radii[j] * u])
            best = (float(d[k]), (names[self.owner[i]], names[self.owner[j]]), pts)
        if scene is not None:
            free = [x for x in scene if x.attached_to is None]
            for o, (shape, size, T) in zip(free, obstacles(scene), strict=True):
                local = (C - T[:3, 3]) @ T[:3, :3]
                near = _nearest_on(shape, size, local)  # (S, 3) in the obstacle frame
                gap = np.linalg.norm(local - near, axis=1)
                d = np.where(_inside(shape, size, local), -gap, gap) - self.radii
                k = int(np.argmin(d))
                if d[k] < best[0]:
                    p_obj = T[:3, :3] @ near[k] + T[:3, 3]
                    u = (p_obj - C[k]) / max(float(np.linalg.norm(p_obj - C[k])), 1e-12)
                    pts = np.array([C[k] + self.radii[k] * u, p_obj])
                    best = (float(d[k]), (names[self.owner[k]], o.name), pts)
        return Distance(*best)

    def scene_collision(
        self, C: np.ndarray, obstacles: list[tuple[str, Any, np.ndarray]]
    ) -> np.ndarray:
        """(N,) candidate collisions of the spheres with free obstacles ``(shape, size, T)``."""
        hit = np.zeros(len(C), dtype=bool)
        for shape, size, T in obstacles:
            local = (C - T[:3, 3]) @ T[:3, :3]  # (N, S, 3) in the obstacle's frame
            if shape == "sphere":
                d = np.linalg.norm(local, axis=2) - size[0]
            elif shape == "box":
                q = np.abs(local) - 0.5 * np.asarray(size)
                d = np.linalg.norm(np.maximum(q, 0.0), axis=2) + np.minimum(q.max(axis=2), 0.0)
            else:  # cylinder (radius, length) along z, or a mesh's bounding spheres
                radial = np.linalg.norm(local[..., :2], axis=2) - size[0]
                axial = np.abs(local[..., 2]) - 0.5 * size[1]
                out = np.stack([np.maximum(radial, 0.0), np.maximum(axial, 0.0)], axis=2)
                d = np.linalg.norm(out, axis=2) + np.minimum(np.maximum(radial, axial), 0.0)
            hit |= (d < self.radii).any(axis=1)
        return hit


def obstacles(scene: Any) -> list[tuple[str, tuple[float, ...], np.ndarray]]:
    """The free objects of a scene as (shape, size, T_world_object) for :class:`SphereModel`.

    A mesh is checked as its bounding box (conservative).
    """
    out = []
    for o in scene:
        if o.attached_to is not None:
            continue
        T = o.pose.as_matrix()
        if o.shape == "mesh":
            import coal

            g = coal.MeshLoader().load(o.path, np.full(3, o.size[0]))
            g.computeLocalAABB()
            lo, hi = np.asarray(g.aabb_local.min_), np.asarray(g.aabb_local.max_)
            box = np.eye(4)
            box[:3, 3] = 0.5 * (lo + hi)
            out.append(("box", tuple((hi - lo).tolist()), T @ box))
        else:
            out.append((o.shape, o.size, T))
    return out


def _nearest_on(shape: str, size: tuple, P: np.ndarray) -> np.ndarray:
    """The nearest surface points of an obstacle (in its frame) to points P (S, 3)."""
    if shape == "sphere":
        n = np.linalg.norm(P, axis=1, keepdims=True)
        return P / np.maximum(n, 1e-12) * size[0]
    if shape == "box":
        h = 0.5 * np.asarray(size)
        Q = np.clip(P, -h, h)
        inside = np.all(np.abs(P) < h, axis=1)
        if inside.any():  # push inside points to the nearest face
            depth = h - np.abs(P[inside])
            ax = np.argmin(depth, axis=1)
            Qi = P[inside].copy()
            Qi[np.arange(len(ax)), ax] = np.sign(Qi[np.arange(len(ax)), ax]) * h[ax]
            Q[inside] = Qi
        return Q
    r, half = size[0], 0.5 * size[1]
    rho = np.linalg.norm(P[:, :2], axis=1)
    scale = np.where(rho > 1e-12, np.minimum(rho, r) / np.maximum(rho, 1e-12), 0.0)
    Q = np.c_[P[:, 0] * scale, P[:, 1] * scale, np.clip(P[:, 2], -half, half)]
    inside = (rho < r) & (np.abs(P[:, 2]) < half)
    if inside.any():
        to_side = r - rho[inside]
        to_cap = half - np.abs(P[inside, 2])
        side = to_side < to_cap
        Qi = P[inside].copy()
        rr = np.maximum(rho[inside], 1e-12)
        Qi[side, 0] *= r / rr[side]
        Qi[side, 1] *= r / rr[side]
        Qi[~side, 2] = np.sign(Qi[~side, 2]) * half
        Q[inside] = Qi
    return Q


def _inside(shape: str, size: tuple, P: np.ndarray) -> np.ndarray:
    if shape == "sphere":
        return np.linalg.norm(P, axis=1) < size[0]
    if shape == "box":
        return np.all(np.abs(P) < 0.5 * np.asarray(size), axis=1)
    return (np.linalg.norm(P[:, :2], axis=1) < size[0]) & (np.abs(P[:, 2]) < 0.5 * size[1])
