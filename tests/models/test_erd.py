"""example-robot-data arms: loaded offline from the installed data, checked against yourdfpy."""

import re
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from armkit import SE3, Robot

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
            np.testing.assert_allclose(erd_robot.fk(q, frame=name).as_matrix(), T_ref, atol=1e-12)


def test_panda_mdh_table_matches_franka_urdf():
    """The bundled modified-DH Panda and Franka's URDF describe the same arm (flange = link8)."""
    dh = Robot.load("panda_mdh")
    urdf = Robot.load("panda")
    rng = np.random.default_rng(1)
    for _ in range(30):
        q = urdf.random_q(rng)
        np.testing.assert_allclose(
            dh.fk(q).as_matrix(), urdf.fk(q, frame="panda_link8").as_matrix(), atol=1e-12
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


# ----------------------------------------------------------------------------- SO-ARM arms
@pytest.mark.parametrize("name", ["so100", "so101"])
def test_so_arm_loads_as_a_fixed_base_five_dof_arm(name):
    robot = Robot.load(name)  # the loaders mark these desk arms free-flyer
    assert robot.nq == 5
    assert "gripper" not in robot.joint_names  # the jaw is locked
    # FK agrees with yourdfpy's own (jaw at 0) on the fixed-base URDF
    urdf = yourdfpy.URDF.load(
        robot.model.urdf_path, load_meshes=False, build_collision_scene_graph=False
    )
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = robot.random_q(rng)
        cfg = dict(zip(robot.joint_names, q, strict=True))
        cfg["gripper"] = 0.0
        urdf.update_cfg(cfg)
        T_ref = urdf.get_transform(robot.tool_frame, urdf.base_link)
        np.testing.assert_allclose(robot.fk(q).as_matrix(), T_ref, atol=1e-9)


@pytest.mark.parametrize("name", ["so100", "so101"])
def test_so_arm_approach_axis_is_the_wrist_roll_axis(name):
    # turning the last joint (wrist roll) leaves the approach axis where it is (and SO-100's
    # tool origin, which is on the roll axis; SO-101's gripper frame is 7.9 mm off it)
    robot = Robot.load(name)
    axis = robot.model.approach_axis
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = robot.random_q(rng)
        q2 = q.copy()
        q2[4] = np.clip(q[4] + 0.7, *robot.qlim[:, 4])
        T1, T2 = robot.fk(q).as_matrix(), robot.fk(q2).as_matrix()
        if name == "so100":
            np.testing.assert_allclose(T1[:3, 3], T2[:3, 3], atol=1e-9)
        # SO-101's URDF writes π as 3.14159: its gripper z is 2.7e-6 rad off the roll axis
        np.testing.assert_allclose(
            T1[:3, axis], T2[:3, axis], atol=1e-9 if name == "so100" else 1e-5
        )


@pytest.mark.parametrize("name", ["so100", "so101"])
def test_so_arm_reaches_position_and_pointing_direction(name):
    robot = Robot.load(name)
    axis = robot.model.approach_axis
    rng = np.random.default_rng(5)
    n, ok = 1000 if name == "so101" else 200, 0
    for k in range(n):
        T = robot.fk(robot.random_q(rng)).as_matrix()  # reachable: position + approach axis
        res = robot.ik(SE3(T), robot.neutral(), mask="pointing", rng=k)
        M = robot.fk(res.q).as_matrix()
        assert robot.within_limits(res.q)
        dp = np.linalg.norm(M[:3, 3] - T[:3, 3])
        angle = np.arccos(np.clip(M[:3, axis] @ T[:3, axis], -1, 1))
        good = dp < 1e-6 and angle < 1e-5
        assert good == res.success or not res.success, (dp, angle, res)
        ok += good
    assert ok / n >= 0.995


def test_preset_tool_frames_are_end_effectors():
    assert Robot.load("kinova").tool_frame == "j2s6s200_end_effector"  # not a finger tip
    z1 = Robot.load("z1")
    assert z1.nq == 6 and z1.tool_frame == "gripperStator"  # the jaw joint is locked
