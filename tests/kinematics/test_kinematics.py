"""FK, Jacobians and manipulability against independent references.

References: the DH product and the textbook Jacobian columns written in tests/helpers.py,
central finite differences, scipy's Euler angles, and the definitions of the measures.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from armkit import (
    SE3,
    DHLink,
    DHRobot,
    FrameNotFound,
    InvalidInput,
    NotSupported,
    Robot,
    SingularityError,
)
from armkit.models.library import BUNDLED
from tests.helpers import dh_fk_ref, dh_jacob0_ref, random_q_ref
from tests.models.test_dh import random_dh

ROBOTS = {name: Robot.load(name) for name in BUNDLED}
H = 1e-6


def fd_twist_world(robot, q, frame=None, h=H):
    """[v; ω] columns in world axes by central differences of FK (ω via the SE3/SO3 log)."""
    J = np.zeros((6, robot.nv))
    for i in range(robot.nv):
        dq = np.zeros(robot.nq)
        dq[i] = h
        Tp, Tm = robot.fk(q + dq, frame=frame), robot.fk(q - dq, frame=frame)
        J[:3, i] = (Tp.translation - Tm.translation) / (2 * h)
        J[3:, i] = (Tp.rotation @ Tm.rotation.inverse()).log() / (2 * h)
    return J


def fd_body_twist(robot, q, frame=None, h=H):
    """Body twist columns: log6(T(q - h)⁻¹ T(q + h)) / 2h (the local Jacobian)."""
    J = np.zeros((6, robot.nv))
    for i in range(robot.nv):
        dq = np.zeros(robot.nq)
        dq[i] = h
        J[:, i] = (
            robot.fk(q - dq, frame=frame).inverse() @ robot.fk(q + dq, frame=frame)
        ).log() / (2 * h)
    return J


# ----------------------------------------------------------------------------- FK
@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_pinocchio_fk_equals_dh_product(name):
    robot = ROBOTS[name]
    rng = np.random.default_rng(0)
    for _ in range(100):
        q = random_q_ref(robot.dh, rng)
        frames, T = dh_fk_ref(robot.dh, q)
        np.testing.assert_allclose(robot.fk(q).as_matrix(), T, atol=1e-12)
        allf = robot.fk_all(q)
        assert list(allf) == [f"link{j}" for j in range(robot.dh.n + 1)]
        for Ta, Tb in zip(allf.values(), frames, strict=True):
            np.testing.assert_allclose(Ta.as_matrix(), Tb, atol=1e-12)


@pytest.mark.parametrize("seed", range(30))
def test_random_dh_robots_fk_and_jacobian(seed):
    """Standard and modified DH, prismatic joints, offsets, flips, continuous joints, base, tool."""
    rng = np.random.default_rng(100 + seed)
    dh = random_dh(rng)
    robot = Robot.from_dh(dh)
    for _ in range(5):
        q = random_q_ref(dh, rng)
        np.testing.assert_allclose(robot.fk(q).as_matrix(), dh_fk_ref(dh, q)[1], atol=1e-12)
        np.testing.assert_allclose(robot.jacobian(q), dh_jacob0_ref(dh, q), atol=1e-12)


def test_fk_input_forms_and_errors():
    robot = ROBOTS["puma560"]
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    ref = robot.fk(q)
    assert robot.fk(q.tolist()).isclose(ref, atol=0)
    assert robot.fk(q.astype(np.float32)).isclose(ref, atol=1e-6)
    with pytest.raises(InvalidInput, match=r"shape \(6,\)"):
        robot.fk(q[:5])
    with pytest.raises(InvalidInput, match="finite"):
        robot.fk(np.r_[q[:5], np.nan])
    with pytest.raises(InvalidInput, match="finite"):
        robot.fk(np.r_[np.inf, q[1:]])
    with pytest.raises(InvalidInput, match="numeric"):
        robot.fk(["a"] * 6)
    with pytest.raises(FrameNotFound, match=r"available: .*link3") as e:
        robot.fk(q, frame="hand")
    assert "tool" in e.value.available
    with pytest.raises(InvalidInput):
        robot.jacobian(q, reference="body")


def test_fk_of_named_frames():
    robot = ROBOTS["planar2"]
    q = np.array([0.3, -0.5])
    np.testing.assert_allclose(
        robot.fk(q, frame="link1").translation, [np.cos(0.3), np.sin(0.3), 0], atol=1e-15
    )
    assert "link1" in robot.frames and "joint2" in robot.frames


def test_batch_forms_match_single_calls():
    for name in ("puma560", "panda_mdh", "stanford"):
        robot = ROBOTS[name]
        rng = np.random.default_rng(1)
        Q = np.array([robot.random_q(rng) for _ in range(20)])
        Ts = robot.fk_batch(Q)
        Js = robot.jacobian_batch(Q, reference="local")
        assert Ts.shape == (20, 4, 4) and Js.shape == (20, 6, robot.nv)
        for i in range(20):
            np.testing.assert_allclose(Ts[i], robot.fk(Q[i]).as_matrix(), atol=0)
            np.testing.assert_allclose(Js[i], robot.jacobian(Q[i], reference="local"), atol=0)
    with pytest.raises(InvalidInput, match=r"\(N, 6\)"):
        ROBOTS["puma560"].fk_batch(np.zeros((3, 5)))


# ----------------------------------------------------------------------------- Jacobians
@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_geometric_jacobians(name):
    robot = ROBOTS[name]
    rng = np.random.default_rng(2)
    for _ in range(20):
        q = random_q_ref(robot.dh, rng)
        J0 = robot.jacobian(q)
        Je = robot.jacobian(q, reference="local")
        assert J0.shape == (6, robot.nv)
        np.testing.assert_allclose(J0, dh_jacob0_ref(robot.dh, q), atol=1e-12)
        np.testing.assert_allclose(J0, fd_twist_world(robot, q), atol=1e-8)
        np.testing.assert_allclose(Je, fd_body_twist(robot, q), atol=1e-8)
        # local = the world twist expressed in tool axes
        R = robot.fk(q).rotation.as_matrix()
        np.testing.assert_allclose(Je[:3], R.T @ J0[:3], atol=1e-12)
        np.testing.assert_allclose(Je[3:], R.T @ J0[3:], atol=1e-12)


def test_jacobian_of_other_frames():
    robot = ROBOTS["puma560"]
    q = np.array([0.3, -0.4, 0.5, 0.1, 0.9, -0.2])
    np.testing.assert_allclose(
        robot.jacobian(q, frame="link3"), fd_twist_world(robot, q, "link3"), atol=1e-8
    )


def angles_of(T, representation):
    R = T.rotation.as_matrix()
    if representation == "rpy":
        return Rotation.from_matrix(R).as_euler("ZYX")[::-1]  # roll, pitch, yaw (scipy)
    if representation == "euler":
        return Rotation.from_matrix(R).as_euler("ZYZ")
    return Rotation.from_matrix(R).as_rotvec()


@pytest.mark.parametrize("representation", ["rpy", "euler", "exp"])
@pytest.mark.parametrize("name", ["puma560", "panda_mdh", "stanford", "kr5", "ur5_dh"])
def test_analytical_jacobian_by_finite_differences(name, representation):
    robot = ROBOTS[name]
    rng = np.random.default_rng(3)
    checked = 0
    while checked < 10:
        q = random_q_ref(robot.dh, rng)
        try:
            Ja = robot.jacobian_analytical(q, representation)
        except SingularityError:
            continue
        a0 = angles_of(robot.fk(q), representation)
        fd = np.zeros((6, robot.nv))
        for i in range(robot.nv):
            dq = np.zeros(robot.nq)
            dq[i] = H
            Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
            ap, am = angles_of(Tp, representation), angles_of(Tm, representation)
            if np.max(np.abs(ap - am)) > 1.0:  # crossed a wrap; skip this configuration
                break
            fd[:3, i] = (Tp.translation - Tm.translation) / (2 * H)
            fd[3:, i] = (ap - am) / (2 * H)
        else:
            scale = max(1.0, np.max(np.abs(Ja)))
            np.testing.assert_allclose(Ja, fd, atol=1e-6 * scale)
            np.testing.assert_allclose(Ja[:3], robot.jacobian(q)[:3], atol=0)
            assert np.all(np.isfinite(a0))
            checked += 1


def test_analytical_jacobian_singularities_raise():
    # a 3-joint spherical wrist with q2 = ±π/2 puts RPY pitch at the gimbal lock
    dh = DHRobot([DHLink(qlim=(-3, 3)) for _ in range(3)], tool=SE3.Ry(np.pi / 2))
    robot = Robot.from_dh(dh)
    with pytest.raises(SingularityError, match="pitch"):
        robot.jacobian_analytical([0.0, 0.0, 0.0], "rpy")
    with pytest.raises(SingularityError, match="theta"):
        Robot.from_dh(DHRobot([DHLink(qlim=(-3, 3))])).jacobian_analytical([0.2], "euler")
    with pytest.raises(SingularityError, match="π"):
        Robot.from_dh(DHRobot([DHLink(qlim=(-4, 4))])).jacobian_analytical([np.pi], "exp")
    with pytest.raises(InvalidInput, match="representation"):
        ROBOTS["puma560"].jacobian_analytical(np.zeros(6), "quaternion")


@pytest.mark.parametrize("reference", ["world", "local"])
@pytest.mark.parametrize("name", ["puma560", "panda_mdh", "stanford", "cobra600"])
def test_jacobian_dot_by_finite_differences(name, reference):
    robot = ROBOTS[name]
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = random_q_ref(robot.dh, rng)
        qd = rng.normal(size=robot.nv)
        Jd = robot.jacobian_dot(q, qd, reference=reference)
        fd = (
            robot.jacobian(q + H * qd, reference=reference)
            - robot.jacobian(q - H * qd, reference=reference)
        ) / (2 * H)
        np.testing.assert_allclose(Jd, fd, atol=1e-7)


# ----------------------------------------------------------------------------- manipulability
def test_planar2_manipulability_closed_form():
    # 2-link planar arm: det J = a1 a2 sin q2 (Corke RVC §8.2.2)
    robot = ROBOTS["planar2"]
    for q2 in np.linspace(-3, 3, 13):
        q = np.array([0.4, q2])
        assert robot.manipulability(q, axes=[0, 1]) == pytest.approx(abs(np.sin(q2)), abs=1e-12)
    assert robot.manipulability(np.array([0.4, 0.0]), axes=[0, 1]) == pytest.approx(0, abs=1e-12)


@pytest.mark.parametrize("name", ["puma560", "panda_mdh", "ur5_dh", "stanford"])
def test_manipulability_definitions(name):
    robot = ROBOTS[name]
    rng = np.random.default_rng(5)
    for _ in range(10):
        q = random_q_ref(robot.dh, rng)
        J = dh_jacob0_ref(robot.dh, q)
        for axes, rows in (("all", slice(0, 6)), ("trans", slice(0, 3)), ("rot", slice(3, 6))):
            Js = J[rows]
            s = np.linalg.svd(Js, compute_uv=False)
            assert robot.manipulability(q, "yoshikawa", axes) == pytest.approx(
                np.sqrt(np.linalg.det(Js @ Js.T)), rel=1e-9, abs=1e-12
            )
            assert robot.manipulability(q, "yoshikawa", axes) == pytest.approx(
                np.prod(s), rel=1e-9, abs=1e-12
            )
            assert robot.manipulability(q, "invcondition", axes) == pytest.approx(
                s[-1] / s[0], rel=1e-9, abs=1e-12
            )
            assert robot.manipulability(q, "minsingular", axes) == pytest.approx(
                s[-1], rel=1e-9, abs=1e-12
            )


def test_asada_uses_the_inertia_and_needs_one():
    import pinocchio as pin

    robot = ROBOTS["puma560"]
    q = np.array([0.1, -0.6, 0.4, 0.2, 0.8, -0.3])
    J = dh_jacob0_ref(robot.dh, q)
    M = pin.crba(robot.model.model, robot.model.model.createData(), q)
    M = np.triu(M) + np.triu(M, 1).T
    Mx = np.linalg.inv(J).T @ M @ np.linalg.inv(J)
    ev = np.linalg.eigvalsh(Mx)
    assert robot.manipulability(q, "asada") == pytest.approx(ev[0] / ev[-1], rel=1e-8)
    with pytest.raises(NotSupported, match="inertias"):
        ROBOTS["panda_mdh"].manipulability(np.zeros(7) + 0.1, "asada")
    with pytest.raises(InvalidInput, match="method"):
        robot.manipulability(q, "volume")
    with pytest.raises(InvalidInput, match="axes"):
        robot.manipulability(q, axes="xyz")
    with pytest.raises(InvalidInput, match="axes"):
        robot.manipulability(q, axes=[0, 7])


def test_velocity_ellipsoid():
    robot = ROBOTS["puma560"]
    q = np.array([0.1, -0.6, 0.4, 0.2, 0.8, -0.3])
    J = dh_jacob0_ref(robot.dh, q)
    for axes, rows in (("trans", slice(0, 3)), ("rot", slice(3, 6))):
        E = robot.velocity_ellipsoid(q, axes)
        A = J[rows] @ J[rows].T
        w = np.linalg.eigvalsh(A)
        np.testing.assert_allclose(E.radii, np.sqrt(w[::-1]), rtol=1e-10)
        for k in range(3):  # each axis is an eigenvector: A u = r² u
            np.testing.assert_allclose(A @ E.axes[:, k], E.radii[k] ** 2 * E.axes[:, k], atol=1e-10)
        np.testing.assert_allclose(E.axes.T @ E.axes, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(E.center, robot.fk(q).translation, atol=1e-15)
    with pytest.raises(InvalidInput):
        robot.velocity_ellipsoid(q, "all")


# ----------------------------------------------------------------------------- Robot
def test_robot_properties():
    r = ROBOTS["stanford"]
    assert r.nq == r.nv == 6 and len(r.joint_names) == 6
    lo, hi = r.qlim
    assert lo[2] == pytest.approx(0.3048) and hi[2] == pytest.approx(1.2192)
    rng = np.random.default_rng(6)
    for _ in range(100):
        q = r.random_q(rng)
        assert r.within_limits(q)
    assert r.within_limits(r.neutral())
    assert r.neutral()[2] == pytest.approx(0.5 * (0.3048 + 1.2192))
    c = ROBOTS["cobra600"]
    assert c.continuous.tolist() == [False, False, False, True]
    qs = np.array([c.random_q(rng) for _ in range(200)])
    assert np.all(np.abs(qs[:, 3]) <= np.pi)
    with pytest.raises(InvalidInput, match="Generator"):
        r.random_q(0)
    assert "stanford" in repr(r)
    assert ROBOTS["panda_mdh"].velocity_limit[0] == pytest.approx(2.175)


def test_robot_load_errors_name_what_exists():
    from armkit import RobotNotFound

    with pytest.raises(RobotNotFound, match="puma560") as e:
        Robot.load("puma561")
    assert "planar2" in e.value.available
    with pytest.raises(FrameNotFound):
        Robot.load("puma560", tool_frame="nope")
