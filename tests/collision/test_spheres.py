"""The sphere model: conservative for every surface point, never clearing a mesh collision."""

import numpy as np
import pytest

from armkit import SE3, Robot, Scene
from armkit.collision.spheres import SphereModel, surface_points
from tests.helpers import collides_along


def random_surface_points(geometry, rng, n=400):
    """Points drawn at random on the surface (not the fitting grid), in the geometry frame."""
    name = type(geometry).__name__
    if name == "Cylinder":
        a = rng.uniform(0, 2 * np.pi, n)
        z = rng.uniform(-geometry.halfLength, geometry.halfLength, n)
        return np.c_[geometry.radius * np.cos(a), geometry.radius * np.sin(a), z]
    if name == "Box":
        h = np.asarray(geometry.halfSide)
        P = rng.uniform(-h, h, (n, 3))
        axis = rng.integers(0, 3, n)
        P[np.arange(n), axis] = np.sign(rng.uniform(-1, 1, n)) * h[axis]
        return P
    if hasattr(geometry, "num_tris"):
        V = np.asarray(geometry.vertices())
        T = np.array(
            [[geometry.tri_indices(i)[k] for k in range(3)] for i in range(geometry.num_tris)]
        )
        t = T[rng.integers(0, len(T), n)]
        u, v = rng.uniform(0, 1, (2, n))
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        A, B, C = V[t[:, 0]], V[t[:, 1]], V[t[:, 2]]
        return A + u[:, None] * (B - A) + v[:, None] * (C - A)
    return surface_points(geometry)


@pytest.mark.parametrize("name", ["panda", "ur5", "ur5_dh", "stanford"])
def test_every_surface_point_is_inside_the_spheres(name):
    if name in ("panda", "ur5"):
        pytest.importorskip("example_robot_data")
    robot = Robot.load(name)
    cm = robot.collision
    sm = SphereModel(cm)
    rng = np.random.default_rng(15)
    for g, o in enumerate(cm.geometry.geometryObjects):
        P = random_surface_points(o.geometry, rng)  # coal's vertices carry the URDF's scale
        P = P @ np.asarray(o.placement.rotation).T + np.asarray(o.placement.translation)
        mine = sm.owner == g
        d = np.linalg.norm(P[:, None] - sm.centres[mine][None], axis=2) - sm.radii[mine][None]
        assert np.all(d.min(axis=1) <= 1e-12), (name, o.name)


@pytest.mark.erd
def test_spheres_never_clear_a_mesh_collision():
    robot = Robot.load("panda")
    cm = robot.collision
    scene = Scene()
    scene.add_box("table", (0.6, 1.0, 0.05), SE3.Trans(0.7, 0.0, 0.1))
    scene.add_sphere("ball", 0.1, SE3.Trans(0.3, -0.3, 0.6))
    scene.add_cylinder("post", 0.05, 1.0, SE3.Trans(-0.3, 0.3, 0.5))
    rng = np.random.default_rng(16)
    Q = np.array([robot.random_q(rng) for _ in range(400)])
    flagged = cm.checks(scene).sphere_candidates(Q)
    mesh = robot.in_collision_batch(Q, scene=scene)
    assert not np.any(mesh & ~flagged)  # a state the spheres clear is free on the meshes
    assert flagged.mean() < 0.9  # and the spheres do clear states


def test_a_free_motion_check_is_free_on_a_fine_plain_mesh_check():
    robot = Robot.load("ur5_dh")
    scene = Scene()
    scene.add_box("wall", (0.05, 1.0, 1.0), SE3.Trans(0.45, 0.0, 0.4))
    rng = np.random.default_rng(17)
    for _ in range(20):
        a, b = robot.random_q(rng), robot.random_q(rng)
        check = robot.check_motion(a, b, scene=scene, resolution=0.02)
        if not check.free:
            assert robot.in_collision(check.q, scene=scene)
            continue
        assert not collides_along(robot, scene, np.array([a, b]), 2e-3)
