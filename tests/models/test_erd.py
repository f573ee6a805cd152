"""example-robot-data arms: loaded offline from the installed data, checked against yourdfpy."""

import re
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from armkit import Robot

pytestmark = pytest.mark.erd


@pytest.fixture(scope="module", params=["panda", "ur5"])
def erd_robot(request):
    return Robot.load(request.param)


def test_loads_offline_with_expected_shape(erd_robot):
    assert erd_robot.nq == (7 if erd_robot.name == "panda" else 6)
    assert erd_robot.model.urdf_path and Path(erd_robot.model.urdf_path).is_file()
    assert erd_robot.tool_frame in ("panda_hand_tcp", "tool0")


def test_mesh_paths_resolve_on_disk(erd_robot):
    pkg = [Path(p) for p in erd_robot.model.package_dirs]
    meshes = set(re.findall(r'filename="package://([^"]+)"', erd_robot.urdf))
    assert meshes
    for m in meshes:
        assert any((p / m).is_file() for p in pkg), m


def test_fk_agrees_with_yourdfpy(erd_robot):
    u = yourdfpy.URDF.load(erd_robot.model.urdf_path, load_meshes=False, build_scene_graph=True)
    root = u.base_link
    rng = np.random.default_rng(0)
    for _ in range(30):
        q = erd_robot.random_q(rng)
        cfg = dict(zip(erd_robot.joint_names, q, strict=True))
        if erd_robot.name == "panda":
            cfg.update(panda_finger_joint1=0.0, panda_finger_joint2=0.0)
        u.update_cfg(cfg)
        middle = "panda_link4" if erd_robot.name == "panda" else "forearm_link"
        for name in (erd_robot.tool_frame, middle):
            T_ref = u.get_transform(name, root)
            np.testing.assert_allclose(erd_robot.fk(q, name).as_matrix(), T_ref, atol=1e-12)


def test_panda_mdh_table_matches_franka_urdf():
    """The bundled modified-DH Panda and Franka's URDF describe the same arm (flange = link8)."""
    dh = Robot.load("panda_mdh")
    urdf = Robot.load("panda")
    rng = np.random.default_rng(1)
    for _ in range(30):
        q = urdf.random_q(rng)
        np.testing.assert_allclose(
            dh.fk(q).as_matrix(), urdf.fk(q, "panda_link8").as_matrix(), atol=1e-12
        )


def test_jacobian_by_finite_differences(erd_robot):
    rng = np.random.default_rng(2)
    q = erd_robot.random_q(rng)
    J = erd_robot.jacobian(q)
    h = 1e-6
    for i in range(erd_robot.nv):
        dq = np.zeros(erd_robot.nq)
        dq[i] = h
        Tp, Tm = erd_robot.fk(q + dq), erd_robot.fk(q - dq)
        np.testing.assert_allclose(J[:3, i], (Tp.translation - Tm.translation) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(
            J[3:, i], (Tp.rotation @ Tm.rotation.inverse()).log() / (2 * h), atol=1e-8
        )


def test_ik_round_trip(erd_robot):
    rng = np.random.default_rng(3)
    for k in range(30):
        T = erd_robot.fk(erd_robot.random_q(rng))
        for method in ("auto", "numerical"):
            res = erd_robot.ik(T, erd_robot.random_q(rng), rng=k, timeout=0.2, method=method)
            assert res.success and erd_robot.within_limits(res.q)
            assert np.linalg.norm((T.inverse() @ erd_robot.fk(res.q)).log()) <= 1e-6


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_ur_closed_form_from_the_urdf(name):
    from tests.ik.test_ik import check_three_parallel_solutions

    robot = Robot.load(name)
    check_three_parallel_solutions(robot, np.random.default_rng(5), n_poses=30)
    assert not Robot.load("panda")._analytic_solver()


def test_ur3_is_the_ur3():
    """example-robot-data-loaders maps "ur3" to its UR5 loader; armkit reads the UR3's URDF.

    At q = 0 the tool sits at (a2 + a3, d4 + d6, d1 - d5) of Universal Robots' published UR3
    DH table (a2 = 0.24365, a3 = 0.21325, d1 = 0.1519, d4 = 0.11235, d5 = 0.08535,
    d6 = 0.0819; signs as in the URDF's frames).
    """
    ur3 = Robot.load("ur3")
    assert ur3.model.urdf_path.endswith("ur3_robot.urdf")
    expected = [0.24365 + 0.21325, 0.11235 + 0.0819, 0.1519 - 0.08535]
    np.testing.assert_allclose(ur3.fk(np.zeros(6)).translation, expected, atol=1e-9)
