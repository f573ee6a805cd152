"""Meshes scaled in the URDF (``<mesh scale=...>``): the sphere model and the motion bound.

coal's geometry already carries the URDF's scale (Pinocchio applies it when it loads the
mesh); scaling it again by ``meshScale`` shrank the spheres of a mesh scaled below 1 so that
they no longer contained it (a state could be called free through a collision).
"""

import numpy as np
import pytest

from armkit import Robot
from armkit.collision.motion import joint_reach
from armkit.collision.spheres import SphereModel

CORNERS = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
FACES = [  # the unit cube's 12 triangles, outward, as indices into CORNERS
    (0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
    (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5),
]  # fmt: skip


def cube_urdf(tmp_path, scale: float) -> str:
    stl = ["solid cube"]
    for f in FACES:
        a, b, c = CORNERS[list(f)]
        n = np.cross(b - a, c - a)
        stl.append(f"facet normal {n[0]} {n[1]} {n[2]}\n outer loop")
        stl += [f"  vertex {p[0]} {p[1]} {p[2]}" for p in (a, b, c)]
        stl.append(" endloop\nendfacet")
    stl.append("endsolid cube")
    mesh = tmp_path / "cube.stl"
    mesh.write_text("\n".join(stl) + "\n")
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(
        f"""<robot name="scaled">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.6 0 0"/>
    <geometry><mesh filename="{mesh}" scale="{scale} {scale} {scale}"/></geometry></collision>
    <visual><origin xyz="0.6 0 0"/>
    <geometry><mesh filename="{mesh}" scale="{scale} {scale} {scale}"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>"""
    )
    return str(urdf)


@pytest.mark.parametrize("scale", [0.25, 0.5, 2.0])
def test_the_spheres_contain_a_scaled_mesh_and_the_reach_bounds_it(tmp_path, scale):
    robot = Robot.from_urdf(cube_urdf(tmp_path, scale))
    cm = robot.collision
    g = cm.geometry_names.index(next(n for n in cm.geometry_names if n.startswith("arm")))
    o = cm.geometry.geometryObjects[g]
    assert np.allclose(np.asarray(o.meshScale), scale)
    # the cube as the file and the URDF define it, in the joint frame (independent of coal)
    M = o.placement
    corners = CORNERS * scale @ np.asarray(M.rotation).T + np.asarray(M.translation)
    rng = np.random.default_rng(3)
    faces = CORNERS * scale
    P = rng.uniform(-0.5, 0.5, (600, 3)) * scale
    axis = rng.integers(0, 3, len(P))
    P[np.arange(len(P)), axis] = np.sign(rng.uniform(-1, 1, len(P))) * 0.5 * scale
    P = np.vstack([faces, P]) @ np.asarray(M.rotation).T + np.asarray(M.translation)
    sm = SphereModel(cm)
    mine = sm.owner == g
    d = np.linalg.norm(P[:, None] - sm.centres[mine][None], axis=2) - sm.radii[mine][None]
    assert np.all(d.min(axis=1) <= 1e-12)
    reach = joint_reach(robot.model.model, cm.geometry.geometryObjects)
    assert reach[0] >= np.max(np.linalg.norm(corners, axis=1)) - 1e-12
    # and coal's mesh is the scaled cube (the premise: its vertices carry the scale)
    V = np.asarray(o.geometry.vertices())
    assert np.allclose(np.abs(V).max(axis=0), 0.5 * scale)


def test_the_viewer_frames_a_scaled_mesh_at_its_size(tmp_path):
    """The camera fit's boxes of the visual geometry: the scaled cube, not scaled twice."""
    from armkit.viz import Viewer

    robot = Robot.from_urdf(cube_urdf(tmp_path, 0.5))
    with Viewer(robot) as v:
        pts = v._visual_corners(np.zeros(robot.nq))
    arm = pts[np.abs(pts[:, 0] - 0.6) < 0.3 + 1e-9]  # the cube's corners, around x = 0.6
    np.testing.assert_allclose(arm.max(axis=0) - arm.min(axis=0), 0.5, atol=1e-9)


def test_a_mesh_obstacle_is_checked_on_its_mesh(tmp_path):
    """A scene's mesh: the spheres see its box, GJK leaves it to coal, the answers are coal's."""
    import pinocchio as pin

    from armkit import SE3, Scene

    cube_urdf(tmp_path, 1.0)  # writes cube.stl
    robot = Robot.load("puma560")
    scene = Scene()
    scene.add_mesh("block", tmp_path / "cube.stl", SE3.Trans(0.45, 0.0, 0.3), scale=0.3)
    cm = robot.collision
    geom, gdata, _ = cm.checks(scene).geometry
    model, mdata = robot.model.model, robot.model.model.createData()
    rng = np.random.default_rng(4)
    Q = np.array([robot.random_q(rng) for _ in range(300)])
    truth = [pin.computeCollisions(model, mdata, geom, gdata, q, True) for q in Q]
    assert 0 < sum(truth) < len(Q)
    assert [robot.in_collision(q, scene=scene) for q in Q] == truth
    np.testing.assert_array_equal(robot.in_collision_batch(Q, scene=scene), truth)
