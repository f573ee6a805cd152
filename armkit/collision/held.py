"""Held parts in the compiled sphere kernel: geometry of the link that holds them.

A part attached to a link (``scene.attach``) moves with that link's joint, so for the kernel
it is one more robot geometry: its spheres are fitted to its surface as the robot's are
(:func:`armkit.collision.spheres.fit_spheres`), GJK sees it as its box, sphere, cylinder or
hull, and its pairs are the scene checker's: the robot links it may not touch, and every free
object. The kernel numbers pairs its own way (its geometry pairs, then each free object
against each geometry); :func:`packed` returns, with the arrays, the scene checker's index of
each kernel code, so that coal decides the same pair where the kernel leaves it.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from .hulls import hull_of
from .spheres import bounding_sphere, convex_shape, fit_geometry


def packed(base: tuple, held: list[tuple[Any, list[int]]], n_free: int) -> tuple[tuple, np.ndarray]:
    """(the sphere model's arrays with the held parts, code map) for ``native/spheres.cpp``.

    ``base``: the robot's sphere model as the kernel reads it
    (:meth:`~armkit.collision.spheres.SphereModel.kernel_arrays`); ``held``: each part's
    GeometryObject (on its link's joint)
    and the robot geometries it is checked against, in the scene checker's order;
    ``n_free``: the scene's free objects. The code map: for each kernel code, the index of
    the same pair in the scene checker (:func:`armkit.collision.model._with_scene`).
    """
    (joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, spairs, geo_start,
     geo_spheres, shapes, verts, adj_start, adj) = base  # fmt: skip
    G, S = len(coarse), len(spheres)
    new_spheres, new_sjoint, new_coarse, new_cjoint, new_shapes = [], [], [], [], []
    new_verts, new_adj = [], []
    n_verts = len(verts)
    for go, _ in held:
        centres, radii = fit_geometry(go)
        new_spheres.append(np.c_[centres, radii])
        new_sjoint += [go.parentJoint] * len(radii)
        c, r = bounding_sphere(centres, radii)
        new_coarse.append([*c, r])
        new_cjoint.append(go.parentJoint)
        row, local, nbrs = convex_shape(go, hull_of(go.geometry))
        if local is not None:
            row[1], row[2] = n_verts, len(local)
            n_verts += len(local)
            new_verts.append(local)
            new_adj += nbrs
        new_shapes.append(row)
    # the spheres of each geometry (the held parts' follow the robot's, in order)
    counts = [len(s) for s in new_spheres]
    starts = S + np.concatenate([[0], np.cumsum(counts)]).astype(int)
    pairs = [tuple(p) for p in gpairs]
    fine = [spairs[a:b] for a, b in itertools.pairwise(pair_start)]
    by_geom = [geo_spheres[geo_start[g] : geo_start[g + 1]] for g in range(G)]
    by_geom += [np.arange(starts[h], starts[h + 1]) for h in range(len(held))]
    for h, (_, robots) in enumerate(held):
        for g in robots:
            pairs.append((g, G + h))
            a, b = np.meshgrid(by_geom[g], by_geom[G + h])
            fine.append(np.c_[a.ravel(), b.ravel()])
    i32 = np.int32
    degree = np.diff(adj_start).tolist() + [len(n) for n in new_adj]
    out = (
        joints,
        jint,
        np.ascontiguousarray(np.vstack([spheres, *new_spheres])),
        np.concatenate([sjoint, new_sjoint]).astype(i32),
        np.ascontiguousarray(np.vstack([coarse, np.reshape(new_coarse, (-1, 4))])),
        np.concatenate([cjoint, new_cjoint]).astype(i32),
        np.ascontiguousarray(np.reshape(pairs, (-1, 2)), dtype=i32),
        np.concatenate([[0], np.cumsum([len(f) for f in fine])]).astype(i32),
        np.ascontiguousarray(np.vstack(fine) if fine else np.zeros((0, 2)), dtype=i32),
        np.concatenate([[0], np.cumsum([len(b) for b in by_geom])]).astype(i32),
        np.concatenate(by_geom).astype(i32),
        np.ascontiguousarray(np.vstack([shapes, np.reshape(new_shapes, (-1, 11))])),
        np.ascontiguousarray(np.vstack([verts, *new_verts])),
        np.concatenate([[0], np.cumsum(degree)]).astype(i32),
        np.concatenate([adj, np.array([k for n in new_adj for k in n], dtype=i32)]).astype(i32),
    )
    return out, code_map(base, held, n_free)


def code_map(base: tuple, held: list[tuple[Any, list[int]]], n_free: int) -> np.ndarray:
    """:func:`packed`'s code map alone: it depends on the scene's free objects, the arrays not."""
    coarse, gpairs = base[4], base[6]  # the robot's geometries and their pairs (see packed)
    return _code_map(len(coarse), len(gpairs), [len(r) for _, r in held], n_free)


def parts_key(held: list[tuple[Any, list[int]]]) -> tuple | None:
    """What :func:`packed`'s arrays depend on in the held parts, or None (a held mesh).

    Per part: its joint, its placement on it, its primitive's type and dimensions, and the
    robot geometries it is checked against. The same parts held in another scene give the
    same arrays (a pick-and-place run builds many scenes holding one part).
    """
    key = []
    for go, robots in held:
        g = go.geometry
        kind = type(g).__name__
        if kind == "Box":
            size = tuple(np.asarray(g.halfSide).tolist())
        elif kind == "Sphere":
            size = (float(g.radius),)
        elif kind == "Cylinder":
            size = (float(g.radius), float(g.halfLength))
        else:
            return None
        M = go.placement
        pose = tuple(np.asarray(M.homogeneous).ravel().tolist())
        key.append((int(go.parentJoint), pose, kind, size, tuple(robots)))
    return tuple(key)


def _code_map(G: int, P: int, held_robots: list[int], n_free: int) -> np.ndarray:
    """The scene checker's pair index of each kernel code (see :func:`packed`).

    The checker's order: the robot's P pairs; each free object against the G robot
    geometries; then per held part, its robot pairs and then each free object. The kernel's:
    the P robot pairs, the held parts' robot pairs, then each free object against each of its
    G + H geometries.
    """
    H = len(held_robots)
    first = P + n_free * G  # the held parts' block in the checker
    offsets = first + np.concatenate([[0], np.cumsum([r + n_free for r in held_robots])])
    codes = list(range(P))
    for h, r in enumerate(held_robots):
        codes += range(offsets[h], offsets[h] + r)
    for o in range(n_free):
        codes += range(P + o * G, P + (o + 1) * G)
        codes += [offsets[h] + held_robots[h] + o for h in range(H)]
    return np.array(codes, dtype=np.int64)
