"""Vectorised FK of many configurations against the independent DH product and Pinocchio."""

import numpy as np
import pytest

from armkit import Robot
from armkit.kinematics.batch import chain_placements, fk_many
from tests.helpers import dh_fk_ref
from tests.models.test_dh import random_dh


def test_fk_many_equals_the_dh_product_on_random_tables():
    rng = np.random.default_rng(21)
    for k in range(30):  # standard and modified DH, R/P joints, offsets, flips, base, tool
        dh = random_dh(rng)
        robot = Robot.from_dh(dh)
        Q = np.array([robot.random_q(rng) for _ in range(20)])
        T = fk_many(robot.model, Q, robot.model.tool_frame_id)
        for q, Tk in zip(Q, T, strict=True):
            np.testing.assert_allclose(Tk, dh_fk_ref(dh, q)[1], atol=1e-12, err_msg=str(k))


@pytest.mark.erd
@pytest.mark.parametrize("name", ["panda", "ur5", "kinova", "so101"])
def test_fk_many_equals_pinocchio_on_urdf_arms(name):
    robot = Robot.load(name)
    rng = np.random.default_rng(22)
    Q = np.array([robot.random_q(rng) for _ in range(50)])
    for frame in (robot.tool_frame, robot.frames[len(robot.frames) // 2]):
        fid = robot.model.frame_id(frame)
        np.testing.assert_allclose(
            fk_many(robot.model, Q, fid), robot.fk_batch(Q, frame=frame), atol=1e-12
        )
        R32, p32 = chain_placements(robot.model, Q, fid, np.float32)
        assert R32.dtype == p32.dtype == np.float32
        np.testing.assert_allclose(p32, robot.fk_batch(Q, frame=frame)[:, :3, 3], atol=2e-6)


def test_joint_placements_equal_pinocchio_for_every_joint():
    import pinocchio as pin

    from armkit.kinematics.batch import joint_placements

    rng = np.random.default_rng(23)
    for _ in range(10):
        robot = Robot.from_dh(random_dh(rng))
        model = robot.model.model
        Q = np.array([robot.random_q(rng) for _ in range(10)])
        R, p = joint_placements(robot.model, Q)
        data = model.createData()
        for n, q in enumerate(Q):
            pin.forwardKinematics(model, data, q)
            for j in range(model.njoints):
                np.testing.assert_allclose(R[n, j], data.oMi[j].rotation, atol=1e-12)
                np.testing.assert_allclose(p[n, j], data.oMi[j].translation, atol=1e-12)
