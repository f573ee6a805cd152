r"""A sphere model of the robot and the scene, for checking many configurations at once.

**Fitting** (conservative by construction). Each collision geometry's surface is sampled on a
grid of spacing ``h``: mesh triangles by a barycentric grid, boxes, cylinders and spheres by
their faces. The samples are cut into slices along the geometry's longest principal axis, each
about half as long as the geometry is thick; each slice gets the sphere centred on its samples'
bounding box whose radius reaches the farthest sample, plus ``h`` (every surface point is
within ``h`` of a sample) plus the configurable ``padding``. So every point of the surface
lies inside the union of the spheres; coal checks surfaces, so a configuration the spheres
call free is free on the meshes too.

**Checking.** Sphere centres move with their joints. For N configurations the batch kernel
(:meth:`SphereModel.candidates`) places the spheres, tests each geometry's bounding sphere
first (against the other geometries of its checked pairs, and against each obstacle with
exact sphere-box, sphere-sphere and sphere-cylinder signed distances) and the spheres of a
geometry one by one only where its bounding sphere reaches something. The sphere model
answers "free" finally and "collision" only as a candidate, to be confirmed on the meshes.

The kernel runs compiled when armkit was built with a compiler (``native/spheres.cpp``,
float64), else in NumPy (one vectorised FK in float32,
:func:`armkit.kinematics.batch.joint_placements`, radii grown by ``FLOAT32_SLACK`` to cover the
rounding; the centres coordinate-major, (3, N, S), so that every operation runs along a long
axis; several times slower, see benchmarks/RESULTS.md). With the compiled kernel the spheres are
the broad phase of every check: ``in_collision``, ``in_collision_batch``, the planner's state
test and the motion checks' margin tests (a state whose spheres clear the margin needs no mesh
check; the pairs they do not clear go to GJK and coal, :mod:`armkit.collision.narrow`, so every
answer is the meshes'). Without it they serve distances only (``robot.distance``, which never
exceed the true ones).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._native import c_float64, kernel
from ..kinematics.batch import chain_arrays, joint_placements
from ..spatial._math import fibonacci_sphere
from .hulls import robot_hulls
from .meshes import mesh_arrays
from .results import Distance

_C = kernel("spheres")  # candidates(), compiled when built

#: Surface sampling spacing [m] used for fitting, also the slack added to every radius (5 mm
#: let the spheres certify 2-3 % more of the planner's margin tests than 1 cm did).
SAMPLE_SPACING = 0.005
#: Slices (spheres) per geometry, per thickness of its length.
SLICES_PER_THICKNESS = 2.0
#: Configurations per chunk of the batch kernel (its arrays stay in the cache).
CHUNK = 1024
#: Added to every radius in the float32 batch kernel [m]: far above its rounding (about
#: 1e-7 relative on coordinates of a few metres, over a dozen operations).
FLOAT32_SLACK = 1e-5


def surface_points(geometry: Any, spacing: float = SAMPLE_SPACING) -> np.ndarray:
    """(M, 3) points on a coal geometry's surface, no farther than ``spacing`` from any point."""
    name = type(geometry).__name__
    if name == "Sphere":
        r = float(geometry.radius)
        n = max(8, math.ceil(4 * math.pi * r * r / spacing**2))
        return r * fibonacci_sphere(n)
    if name == "Box":
        return _box_points(np.asarray(geometry.halfSide, dtype=float), spacing)
    if name == "Cylinder":
        return _cylinder_points(float(geometry.radius), float(geometry.halfLength), spacing)
    if hasattr(geometry, "vertices") and hasattr(geometry, "num_tris"):
        return _triangle_points(*mesh_arrays(geometry), spacing)
    geometry.computeLocalAABB()  # anything else: its box (still conservative)
    lo, hi = np.asarray(geometry.aabb_local.min_), np.asarray(geometry.aabb_local.max_)
    return _box_points(0.5 * (hi - lo), spacing) + 0.5 * (hi + lo)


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
    k = max(1, min(64, math.ceil(SLICES_PER_THICKNESS * length / max(thickness, 1e-3))))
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
            c, r = fit_geometry(o, self.padding)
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
        for k, (i, j) in enumerate(cm.pair_indices):
            a, b = np.meshgrid(by_geom[i], by_geom[j])
            ia.append(a.ravel())
            ib.append(b.ravel())
            gp.append(np.full(a.size, k))
        self.gp = np.concatenate(gp) if gp else np.zeros(0, int)  # fine pair -> geometry pair
        self.ia = np.concatenate(ia) if ia else np.zeros(0, int)
        self.ib = np.concatenate(ib) if ib else np.zeros(0, int)
        # a coarse level: one sphere around each geometry's spheres, placed by its first
        # sphere's joint (they share it); a pair of geometries whose coarse spheres are apart
        # cannot have touching spheres
        n_geom = len(cm.geometry.geometryObjects)
        self.coarse_centre = np.zeros((n_geom, 3))
        self.coarse_radius = np.zeros(n_geom)
        self.coarse_joint = np.zeros(n_geom, dtype=int)
        for g, idx in by_geom.items():
            self.coarse_centre[g], self.coarse_radius[g] = bounding_sphere(
                self.centres[idx], self.radii[idx]
            )
            self.coarse_joint[g] = self.joint[idx[0]]
        pairs = np.array(cm.pair_indices, dtype=int).reshape(-1, 2)
        self.ga, self.gb = pairs[:, 0], pairs[:, 1]
        # per joint: its spheres' indices and their centres (3, S_j), for one product each
        self._groups = [
            (j, idx, self.centres[idx].T.copy())
            for j in np.unique(self.joint)
            for idx in [np.flatnonzero(self.joint == j)]
        ]
        self._coarse_groups = [
            (j, idx, self.coarse_centre[idx].T.copy())
            for j in np.unique(self.coarse_joint)
            for idx in [np.flatnonzero(self.coarse_joint == j)]
        ]
        # float32 copies for the batch kernel; radii grown by FLOAT32_SLACK, which bounds the
        # rounding of float32 FK and centres (relative 1e-7 on metre-sized coordinates)
        grow = FLOAT32_SLACK
        self._float32 = {
            "groups": [(j, idx, c.astype(np.float32)) for j, idx, c in self._groups],
            "coarse_groups": [(j, i, c.astype(np.float32)) for j, i, c in self._coarse_groups],
            "radii": (self.radii + grow).astype(np.float32),
            "coarse_radius": (self.coarse_radius + grow).astype(np.float32),
            "rsum2": ((self.radii[self.ia] + self.radii[self.ib] + 2 * grow) ** 2).astype(
                np.float32
            ),
            "g_rsum2": (
                (self.coarse_radius[self.ga] + self.coarse_radius[self.gb] + 2 * grow) ** 2
            ).astype(np.float32),
        }
        # each geometry's spheres, padded to one width (the pad repeats a sphere)
        width = max(len(v) for v in by_geom.values())
        self._of_geom = np.array([np.resize(by_geom[g], width) for g in range(n_geom)], dtype=int)

    def world_centres(self, Q: np.ndarray, placements: Any = None) -> np.ndarray:
        """(N, S, 3) sphere centres for each row of a validated ``Q`` (N, nq).

        ``placements``: the joints' ``(R, p)`` of :func:`joint_placements` when already known.
        """
        R, p = joint_placements(self.cm.km, Q) if placements is None else placements
        return _place(R, p, self._groups, len(self.radii))

    def distance(self, q: np.ndarray, checks: Any) -> Any:
        """The smallest sphere distance at one configuration (see CollisionModel.distance).

        ``checks``: the :class:`~armkit.collision.checks.Checks` of the scene.
        """
        C = self.world_centres(q[None])[0]
        names, scene = checks.cm.geometry_links, checks.scene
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
            for o, (shape, size, T) in zip(free, checks.obstacles, strict=True):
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

    def checker(self, key: object, obstacles: list) -> Any:
        """The compiled kernel's ``Checker`` of this model with ``obstacles``, or None; one per key.

        ``key`` is the collision model's cached scene entry the obstacles came from (kept
        alive here, so that its ``id`` is not reused while the checker is cached). None when
        the kernel is not compiled or does not model these joints.
        """
        packed = self.kernel_arrays()
        if packed is None:
            return None
        cache = self.__dict__.setdefault("_c_checkers", {})
        hit = cache.get(id(key))
        if hit is None or hit[0] is not key:
            if len(cache) > 16:
                cache.clear()
            hit = cache[id(key)] = (key, kernel_checker(packed, obstacles))
        return hit[1]

    def candidates(
        self, Q: np.ndarray, obstacles: list, placements: Any = None, key: object = None
    ) -> np.ndarray:
        """(N,) configurations of a validated ``Q`` (N, nq) the spheres cannot clear.

        The batch kernel: one vectorised FK, the centres coordinate-major (3, N, S) so that
        every NumPy operation runs along a long axis, each geometry's bounding sphere tested
        first (against the other geometries of its checked pairs and against each free
        obstacle ``(shape, size, T)``), and only the spheres of geometries whose bounding
        sphere reaches something tested one by one. The compiled kernel
        (``native/spheres.cpp``) runs the same test in float64 when built (this one, in float32
        with grown radii, flags a superset of its candidates).
        """
        checker = self.checker(key if key is not None else obstacles, obstacles)
        if checker is not None and placements is None:
            return checker.candidates(c_float64(Q))

        out = np.zeros(len(Q), dtype=bool)
        for k in range(0, len(Q), CHUNK):  # chunks that stay in the cache
            R, p = joint_placements(self.cm.km, Q[k : k + CHUNK], dtype=np.float32)
            out[k : k + CHUNK] = self._chunk(R, p, obstacles)
        return out

    def kernel_arrays(self) -> tuple[np.ndarray, ...] | None:
        """The model as ``native/spheres.cpp`` reads it, or None.

        None when the kernel is not compiled or does not model these joints.
        """
        return self._c_model() if _C is not None else None

    def _c_model(self) -> tuple[np.ndarray, ...] | None:
        """The model's arrays for ``native/spheres.cpp``'s Checker (see its header), or None."""
        if "_c_pack" not in self.__dict__:
            self._c_pack = _pack_for_c(self)
        return self._c_pack

    def _chunk(self, R: np.ndarray, p: np.ndarray, obstacles: list) -> np.ndarray:
        f = self._float32
        C = _place3(R, p, f["groups"], len(self.radii))
        G = _place3(R, p, f["coarse_groups"], len(self.coarse_radius))
        hit = np.zeros(R.shape[0], dtype=bool)
        if len(self.ga):
            dg = G[:, :, self.ga] - G[:, :, self.gb]
            near = (dg[0] ** 2 + dg[1] ** 2 + dg[2] ** 2) < f["g_rsum2"]  # (N, pairs)
            rows, k = np.nonzero(near[:, self.gp])  # the sphere pairs of near geometries
            if len(rows):
                d = C[:, rows, self.ia[k]] - C[:, rows, self.ib[k]]
                hit[rows[(d[0] ** 2 + d[1] ** 2 + d[2] ** 2) < f["rsum2"][k]]] = True
        n, ng = G.shape[1], G.shape[2]
        for shape, size, T in obstacles:
            d = _signed3(shape, size, T, G.reshape(3, -1)).reshape(n, ng)
            rows, geoms = np.nonzero(d < f["coarse_radius"])
            if not len(rows):
                continue
            spheres = self._of_geom[geoms]  # (k, width)
            P = C[:, rows[:, None], spheres].reshape(3, -1)
            d = _signed3(shape, size, T, P).reshape(spheres.shape)
            hit[rows[(d < f["radii"][spheres]).any(axis=1)]] = True
        return hit


def kernel_checker(packed: tuple[np.ndarray, ...], obstacles: list) -> Any:
    """``native/spheres.cpp``'s Checker of a packed sphere model with the free ``obstacles``."""
    return _C.Checker(*packed, _packed_obstacles(obstacles))


def _pack_for_c(sm: SphereModel) -> tuple[np.ndarray, ...] | None:
    """The sphere model as ``native/spheres.cpp`` reads it, or None for joints it does not model."""
    chain = chain_arrays(sm.cm.km)
    if chain is None:
        return None  # (joints of several coordinates, e.g. unbounded ones as cos/sin)
    shapes, verts, adj_start, adj = _convex_shapes(sm.cm)
    i32 = np.int32
    by_owner = np.argsort(sm.owner, kind="stable")
    n_geom = len(sm.coarse_radius)
    return (
        *chain,
        np.ascontiguousarray(np.c_[sm.centres, sm.radii]),
        sm.joint.astype(i32),
        np.ascontiguousarray(np.c_[sm.coarse_centre, sm.coarse_radius]),
        sm.coarse_joint.astype(i32),
        np.ascontiguousarray(np.c_[sm.ga, sm.gb], dtype=i32).reshape(-1, 2),
        np.searchsorted(sm.gp, np.arange(len(sm.ga) + 1)).astype(i32),  # pairs grouped by gp
        np.ascontiguousarray(np.c_[sm.ia, sm.ib], dtype=i32).reshape(-1, 2),
        np.searchsorted(sm.owner[by_owner], np.arange(n_geom + 1)).astype(i32),
        by_owner.astype(i32),
        shapes,
        verts,
        adj_start,
        adj,
    )


def _convex_shapes(cm: Any) -> tuple[np.ndarray, ...]:
    """(shapes (G, 11), verts (V, 3), adj_start (V + 1,), adj): the robot's geometry for GJK.

    Each geometry as ``native/spheres.cpp``'s GJK sees it, in its joint's frame: the vertices of its
    hull (:mod:`armkit.collision.hulls`; a nearly convex mesh is checked as its hull) with the
    hull's edges (vertex i's neighbours, as indices among the geometry's vertices, are
    ``adj[adj_start[i]:adj_start[i + 1]]``), or a box's corners; a sphere or cylinder by
    centre, axis, radius and half length; anything else (a concave mesh, a capsule, ...) as
    kind 0, left to coal. A row: kind (0 none, 1 vertices, 2 sphere, 3 cylinder), first vertex,
    count, radius, half length, centre (3), axis (3).
    """
    shapes, verts, adj = [], [], []
    start = 0
    for o, hull in zip(cm.geometry.geometryObjects, robot_hulls(cm), strict=True):
        row, local, nbrs = convex_shape(o, hull)
        if local is not None:
            verts.append(local)
            row[1:3] = (start, len(local))
            start += len(local)
            adj += nbrs
        shapes.append(row)
    degree = [len(n) for n in adj]
    adj_start = np.concatenate([[0], np.cumsum(degree)]).astype(np.int32)
    flat = np.array([k for n in adj for k in n], dtype=np.int32)
    V = np.vstack(verts) if verts else np.zeros((0, 3))
    return np.array(shapes).reshape(-1, 11), np.ascontiguousarray(V), adj_start, flat


def convex_shape(o: Any, hull: Any) -> tuple[np.ndarray, np.ndarray | None, list[list[int]]]:
    """One geometry object for GJK (see :func:`_convex_shapes`): (row, vertices, neighbours).

    The vertices (in the joint's frame) and each one's hull neighbours (local indices) for a
    hull or a box, else None and []; the row's first vertex and count are left for the caller.
    """
    from scipy.spatial import ConvexHull

    R, t = np.asarray(o.placement.rotation), np.asarray(o.placement.translation)
    g, kind = o.geometry, type(o.geometry).__name__
    row = np.zeros(11)
    row[5:8], row[8:11] = t, R[:, 2]
    local, nbrs = None, []
    if hull is not None:
        points = np.asarray(hull.points(), dtype=float)
        qh = ConvexHull(points)
        local = points[qh.vertices]  # the extreme points only, each on the hull's edges
        index = {int(v): k for k, v in enumerate(qh.vertices)}
        sets: list[set[int]] = [set() for _ in local]
        for tri in qh.simplices:
            a, b, c = (index[int(v)] for v in tri)
            sets[a] |= {b, c}
            sets[b] |= {a, c}
            sets[c] |= {a, b}
        nbrs = [sorted(n) for n in sets]
    elif kind == "Box":
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        local = corners * np.asarray(g.halfSide)
        nbrs = [[] for _ in local]  # few enough to look at all
    elif kind == "Sphere":
        row[0], row[3] = 2, float(g.radius)
    elif kind == "Cylinder":
        row[0], row[3], row[4] = 3, float(g.radius), float(g.halfLength)
    if local is not None:
        row[0] = 1
        local = local @ R.T + t
    return row, local, nbrs


def bounding_sphere(centres: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, float]:
    """(centre, radius) of a sphere holding the given spheres, centred on their centres' box."""
    c = 0.5 * (centres.min(axis=0) + centres.max(axis=0))
    return c, float(np.max(np.linalg.norm(centres - c, axis=1) + radii))


def fit_geometry(o: Any, padding: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(centres (S, 3) in its joint's frame, radii (S,)) of one geometry object's spheres."""
    P = surface_points(o.geometry)  # coal's geometry is scaled already (meshScale)
    M = o.placement
    P = P @ np.asarray(M.rotation).T + np.asarray(M.translation)  # in the joint frame
    return fit_spheres(P, SAMPLE_SPACING, padding)


#: ``native/spheres.cpp``'s obstacle codes; a mesh is its bounding box for the spheres (and left to
#: coal by GJK).
_SHAPES = {"sphere": 0, "box": 1, "cylinder": 2, "mesh": 3}


def _packed_obstacles(obstacles: list) -> np.ndarray:
    """(O, 20) rows of shape code, size (3) and T_world_obstacle (16) for ``native/spheres.cpp``."""
    out = np.zeros((len(obstacles), 20))
    for row, (shape, size, T) in zip(out, obstacles, strict=True):
        row[0] = _SHAPES[shape]
        row[1 : 1 + len(size)] = size
        row[4:] = np.ravel(T)
    return out


def _place3(R: np.ndarray, p: np.ndarray, groups: list, count: int) -> np.ndarray:
    """(3, N, count) points given in their joints' frames, coordinate-major."""
    N = R.shape[0]
    out = np.empty((3, N, count), dtype=R.dtype)
    for j, idx, local in groups:
        Rt = np.ascontiguousarray(R[:, j].transpose(1, 0, 2)).reshape(3 * N, 3)
        out[:, :, idx] = (Rt @ local).reshape(3, N, -1) + p[:, j].T[:, :, None]
    return out


def _signed3(shape: str, size: Any, T: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Signed distance from points ``P`` (3, M) in world axes to an obstacle at ``T``: (M,)."""
    R, t = T[:3, :3].astype(P.dtype), T[:3, 3:4].astype(P.dtype)
    x, y, z = R.T @ (P - t)  # in the obstacle's frame
    if shape == "sphere":
        return np.sqrt(x * x + y * y + z * z) - size[0]
    if shape in ("box", "mesh"):  # a mesh as its bounding box
        hx, hy, hz = 0.5 * np.asarray(size, dtype=float)
        qx, qy, qz = np.abs(x) - hx, np.abs(y) - hy, np.abs(z) - hz
        ox, oy, oz = np.maximum(qx, 0.0), np.maximum(qy, 0.0), np.maximum(qz, 0.0)
        inner = np.minimum(np.maximum(np.maximum(qx, qy), qz), 0.0)
        return np.sqrt(ox * ox + oy * oy + oz * oz) + inner
    radial = np.sqrt(x * x + y * y) - size[0]  # a cylinder along z
    axial = np.abs(z) - 0.5 * size[1]
    ro, ao = np.maximum(radial, 0.0), np.maximum(axial, 0.0)
    return np.sqrt(ro * ro + ao * ao) + np.minimum(np.maximum(radial, axial), 0.0)


def _place(R: np.ndarray, p: np.ndarray, groups: list, count: int) -> np.ndarray:
    """(N, count, 3) points given in their joints' frames, for joint placements (R, p)."""
    N = R.shape[0]
    out = np.empty((N, count, 3))
    for j, idx, local in groups:  # rows of the stacked rotations times the local points
        Rs = np.ascontiguousarray(R[:, j]).reshape(3 * N, 3)
        out[:, idx] = np.swapaxes((Rs @ local).reshape(N, 3, -1), 1, 2) + p[:, j, None, :]
    return out


def obstacles(scene: Any) -> list[tuple[str, tuple[float, ...], np.ndarray]]:
    """The free objects of a scene as (shape, size, T_world_object) for :class:`SphereModel`.

    A mesh is checked as its bounding box (conservative): ("mesh", the box's size, the box's
    pose).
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
            out.append(("mesh", tuple((hi - lo).tolist()), T @ box))  # as its box
        else:
            out.append((o.shape, o.size, T))
    return out


def _nearest_on(shape: str, size: tuple, P: np.ndarray) -> np.ndarray:
    """The nearest surface points of an obstacle (in its frame) to points P (S, 3)."""
    if shape == "sphere":
        n = np.linalg.norm(P, axis=1, keepdims=True)
        return P / np.maximum(n, 1e-12) * size[0]
    if shape in ("box", "mesh"):  # a mesh as its bounding box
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
    if shape in ("box", "mesh"):  # a mesh as its bounding box
        return np.all(np.abs(P) < 0.5 * np.asarray(size), axis=1)
    return (np.linalg.norm(P[:, :2], axis=1) < size[0]) & (np.abs(P[:, 2]) < 0.5 * size[1])
