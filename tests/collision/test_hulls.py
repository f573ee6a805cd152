"""Hulls of nearly convex meshes (GJK's shapes): chosen only for convex closed meshes, and
containing them; the checks give the meshes' answers."""

import coal
import numpy as np
import pinocchio as pin
import pytest

from armkit import SE3, Robot, Scene
from armkit.collision.hulls import _closed, _volume, hull_of


def mesh(V, T):
    m = coal.BVHModelOBBRSS()
    m.beginModel(len(T), len(V))
    m.addVertices(np.asarray(V, dtype=float))
    m.addTriangles(np.asarray(T, dtype=np.int64))
    m.endModel()
    return m


def box_mesh(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    V = [[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    T = [
        [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
        [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
    ]  # fmt: skip
    return V, T


def outward(V, faces, cells):
    """The faces wound so that their normals point out of the union of unit cells."""
    out = []
    for f in faces:
        a, b, c = V[f]
        n = np.cross(b - a, c - a)
        probe = (a + b + c) / 3 + 1e-3 * n / np.linalg.norm(n)  # just off the face along n
        inside = (int(np.floor(probe[0])), int(np.floor(probe[1]))) in cells
        inside = inside and 0 < probe[2] < 1
        out.append([f[0], f[2], f[1]] if inside else list(f))
    return out


def test_a_convex_closed_mesh_gets_its_hull_and_others_do_not():
    V, T = box_mesh((0, 0, 0), (1, 2, 3))
    assert hull_of(mesh(V, T)) is not None
    assert hull_of(mesh(V, T[:-1])) is None  # open: one triangle missing
    assert hull_of(mesh(V, [T[0][::-1], *T[1:]])) is None  # one triangle wound the wrong way
    # an L: two boxes sharing a face, as one closed concave surface (a quarter of its hull
    # is empty)
    V = [[x, y, z] for x in (0, 1, 2) for y in (0, 1, 2) for z in (0, 1)]
    idx = {tuple(v): i for i, v in enumerate(V)}
    cells = [(0, 0), (1, 0), (0, 1)]  # unit squares of the L in the x-y plane
    faces = []
    for cx, cy in cells:
        for dx, dy, a, b in [(-1, 0, (0, 0), (0, 1)), (1, 0, (1, 1), (1, 0)),
                             (0, -1, (1, 0), (0, 0)), (0, 1, (0, 1), (1, 1))]:  # fmt: skip
            if (cx + dx, cy + dy) in cells:
                continue
            p, q = (cx + a[0], cy + a[1]), (cx + b[0], cy + b[1])
            faces.append([idx[(*p, 0)], idx[(*q, 0)], idx[(*q, 1)]])
            faces.append([idx[(*p, 0)], idx[(*q, 1)], idx[(*p, 1)]])
        c = [(cx, cy), (cx + 1, cy), (cx + 1, cy + 1), (cx, cy + 1)]
        faces.append([idx[(*c[0], 0)], idx[(*c[2], 0)], idx[(*c[1], 0)]])
        faces.append([idx[(*c[0], 0)], idx[(*c[3], 0)], idx[(*c[2], 0)]])
        faces.append([idx[(*c[0], 1)], idx[(*c[1], 1)], idx[(*c[2], 1)]])
        faces.append([idx[(*c[0], 1)], idx[(*c[2], 1)], idx[(*c[3], 1)]])
    faces = outward(np.array(V, float), faces, cells)
    assert _closed(np.array(faces)) and _volume(
        np.array(V, float), np.array(faces)
    ) == pytest.approx(3)
    assert hull_of(mesh(V, faces)) is None  # closed, but 3 of its hull's 3.5 m^3


@pytest.mark.erd
def test_every_panda_mesh_gets_a_hull_that_contains_it():
    """GJK's "apart" on a hull holds for its mesh only if the hull contains every vertex."""
    from scipy.spatial import ConvexHull

    from armkit.collision.hulls import robot_hulls
    from armkit.collision.spheres import mesh_arrays

    cm = Robot.load("panda").collision
    meshes = [(o, h) for o, h in zip(cm.geometry.geometryObjects, robot_hulls(cm), strict=True)
              if hasattr(o.geometry, "num_tris")]  # fmt: skip
    assert len(meshes) == 9 and all(h is not None for _, h in meshes)  # links 0-7 and the hand
    for o, h in meshes:
        V, _ = mesh_arrays(o.geometry)
        P = np.asarray(h.points(), dtype=float)
        eq = ConvexHull(P).equations  # n . x + d <= 0 inside
        assert np.max(V @ eq[:, :3].T + eq[:, 3]) <= 1e-9, o.name


@pytest.mark.erd
def test_checks_give_the_meshes_answers():
    robot = Robot.load("panda")
    cm = robot.collision
    scene = Scene()
    scene.add_box("shelf", (0.3, 0.8, 0.02), SE3.Trans(0.5, 0.0, 0.4))
    scene.add_cylinder("post", 0.03, 1.0, SE3.Trans(0.3, 0.3, 0.5))
    model = robot.model.model
    data = model.createData()
    geom, gdata, _ = cm.checks(scene).geometry
    rng = np.random.default_rng(21)
    padded = cm.checks(scene).hit_test(0.02)
    for k in range(600):
        q = robot.random_q(rng)
        truth = pin.computeCollisions(model, data, geom, gdata, q, True)
        assert cm.in_collision(q, scene=scene) == truth
        assert cm.checks(scene).hit_test()(q) == truth
        if k < 40 and not truth and not padded(q):  # clear by 2 cm
            assert cm.distance(q, scene=scene, model="meshes").distance >= 0.02 - 1e-9
