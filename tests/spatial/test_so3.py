import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from armkit import SO3, ArmkitError, InvalidInput
from armkit.spatial import EULER_SEQUENCES, skew, vex
from tests.helpers import ROT, assert_rot_close, random_rotation, rotx, roty, rotz, skew_ref

angles = st.floats(min_value=-3 * math.pi, max_value=3 * math.pi, allow_nan=False)
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def rand_R(seed):
    return random_rotation(np.random.default_rng(seed))


# ----------------------------------------------------------------------------- elementary
def test_rx_quarter_turn_maps_y_to_z():
    np.testing.assert_allclose(SO3.Rx(np.pi / 2) @ np.array([0.0, 1, 0]), [0, 0, 1], atol=1e-15)


def test_ry_quarter_turn_maps_z_to_x():
    np.testing.assert_allclose(SO3.Ry(np.pi / 2) @ np.array([0.0, 0, 1]), [1, 0, 0], atol=1e-15)


def test_rz_quarter_turn_maps_x_to_y():
    np.testing.assert_allclose(SO3.Rz(np.pi / 2) @ np.array([1.0, 0, 0]), [0, 1, 0], atol=1e-15)


@given(angles)
def test_elementary_match_textbook(a):
    assert_rot_close(SO3.Rx(a).as_matrix(), rotx(a))
    assert_rot_close(SO3.Ry(a).as_matrix(), roty(a))
    assert_rot_close(SO3.Rz(a).as_matrix(), rotz(a))


# ----------------------------------------------------------------------------- properties
@given(seeds)
def test_orthonormal_det_one_inverse_is_transpose(seed):
    R = SO3(rand_R(seed))
    M = R.as_matrix()
    np.testing.assert_allclose(M.T @ M, np.eye(3), atol=1e-12)
    assert abs(np.linalg.det(M) - 1) < 1e-12
    np.testing.assert_allclose(R.inverse().as_matrix(), M.T, atol=1e-15)
    np.testing.assert_allclose((R @ R.inverse()).as_matrix(), np.eye(3), atol=1e-12)


@given(seeds)
def test_rotation_preserves_length_and_angles(seed):
    rng = np.random.default_rng(seed)
    R = SO3(random_rotation(rng))
    u, v = rng.normal(size=3), rng.normal(size=3)
    assert np.isclose(np.linalg.norm(R @ u), np.linalg.norm(u), rtol=1e-12)
    assert np.isclose((R @ u) @ (R @ v), u @ v, rtol=1e-10, atol=1e-12)


@given(seeds)
def test_group_axioms(seed):
    rng = np.random.default_rng(seed)
    A, B, C = (SO3(random_rotation(rng)) for _ in range(3))
    I = SO3.identity()
    assert ((A @ B) @ C).isclose(A @ (B @ C), atol=1e-12)
    assert (A @ I).isclose(A, atol=0) and (I @ A).isclose(A, atol=0)
    assert (A @ A.inverse()).isclose(I, atol=1e-12)
    assert (A.inverse() @ A).isclose(I, atol=1e-12)


def test_composition_is_not_commutative():
    A, B = SO3.Rx(np.pi / 2), SO3.Ry(np.pi / 2)
    assert not (A @ B).isclose(B @ A, atol=1e-6)


def test_rotates_point_arrays():
    rng = np.random.default_rng(1)
    R = SO3(random_rotation(rng))
    P = rng.normal(size=(10, 3))
    np.testing.assert_allclose(R @ P, P @ R.as_matrix().T, atol=1e-15)
    assert (R @ P[0]).shape == (3,)


def test_long_chain_stays_orthonormal():
    rng = np.random.default_rng(2)
    steps = [SO3(random_rotation(rng)) for _ in range(100)]
    R = SO3.identity()
    for k in range(100_000):
        R = R @ steps[k % 100]
    M = R.as_matrix()
    assert np.max(np.abs(M.T @ M - np.eye(3))) < 1e-9
    SO3.from_matrix(M)  # still accepted as a rotation without normalize


# ----------------------------------------------------------------------------- RPY
@given(angles, angles, angles)
def test_from_rpy_is_zyx_product(r, p, y):
    assert_rot_close(SO3.from_rpy(r, p, y).as_matrix(), rotz(y) @ roty(p) @ rotx(r))


@given(angles, angles, angles)
def test_rpy_round_trip_as_rotation(r, p, y):
    R = SO3.from_rpy(r, p, y)
    rpy = R.as_rpy()
    assert -np.pi / 2 <= rpy[1] <= np.pi / 2
    assert_rot_close(SO3.from_rpy(*rpy).as_matrix(), R.as_matrix())


@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9, -np.pi / 2 + 1e-12])
def test_rpy_gimbal_lock(pitch):
    R = SO3.from_rpy(0.3, pitch, -1.1)
    rpy = R.as_rpy()
    assert_rot_close(SO3.from_rpy(*rpy).as_matrix(), R.as_matrix())


def test_rpy_agrees_with_scipy():
    rng = np.random.default_rng(3)
    for _ in range(200):
        R = random_rotation(rng)
        ref = Rotation.from_matrix(R).as_euler("ZYX")  # yaw, pitch, roll
        np.testing.assert_allclose(SO3(R).as_rpy(), ref[::-1], atol=1e-12)


# ----------------------------------------------------------------------------- Euler
@pytest.mark.parametrize("seq", EULER_SEQUENCES + tuple(s.lower() for s in EULER_SEQUENCES))
def test_euler_definition_and_round_trip(seq):
    rng = np.random.default_rng(4)
    for _ in range(100):
        a = rng.uniform(-np.pi, np.pi, 3)
        if seq.isupper():  # intrinsic: left to right
            ref = ROT[seq[0].lower()](a[0]) @ ROT[seq[1].lower()](a[1]) @ ROT[seq[2].lower()](a[2])
        else:  # extrinsic: first rotation applied first (rightmost)
            ref = ROT[seq[2]](a[2]) @ ROT[seq[1]](a[1]) @ ROT[seq[0]](a[0])
        R = SO3.from_euler(seq, a)
        assert_rot_close(R.as_matrix(), ref)
        back = R.as_euler(seq)
        assert_rot_close(SO3.from_euler(seq, back).as_matrix(), ref)
        # same angles as scipy on generic rotations (scipy: uppercase intrinsic too)
        np.testing.assert_allclose(back, Rotation.from_matrix(ref).as_euler(seq), atol=1e-10)


@pytest.mark.parametrize("seq", EULER_SEQUENCES)
@pytest.mark.parametrize("mid", ["low", "high"])
def test_euler_gimbal_lock_round_trip(seq, mid):
    proper = seq[0] == seq[2]
    b = (0.0 if mid == "low" else np.pi) if proper else (-np.pi / 2 if mid == "low" else np.pi / 2)
    for eps in (0.0, 1e-13, 1e-9):
        a = np.array([0.7, b + (eps if mid == "low" else -eps), -0.4])
        R = SO3.from_euler(seq, a)
        back = R.as_euler(seq)
        assert np.all(np.isfinite(back))
        assert_rot_close(SO3.from_euler(seq, back).as_matrix(), R.as_matrix())


def test_euler_default_is_zyz():
    a = np.array([0.1, 0.2, 0.3])
    assert_rot_close(SO3.from_euler(angles=a).as_matrix(), rotz(0.1) @ roty(0.2) @ rotz(0.3))
    np.testing.assert_allclose(SO3.from_euler(angles=a).as_euler(), a, atol=1e-12)


def test_euler_ranges():
    rng = np.random.default_rng(5)
    for _ in range(200):
        R = SO3(random_rotation(rng))
        zyz = R.as_euler("ZYZ")
        assert 0 <= zyz[1] <= np.pi and np.all(np.abs(zyz[[0, 2]]) <= np.pi)
        zyx = R.as_euler("ZYX")
        assert -np.pi / 2 <= zyx[1] <= np.pi / 2


@pytest.mark.parametrize("seq", ["ZZY", "XYZW", "ZyZ", "abc", 3, ""])
def test_bad_euler_sequence(seq):
    with pytest.raises(InvalidInput, match="Euler sequence must be one of"):
        SO3.from_euler(seq, [0, 0, 0])


# ----------------------------------------------------------------------------- quaternions
@given(seeds)
def test_quaternion_agrees_with_scipy_and_round_trips(seed):
    R = rand_R(seed)
    q_xyzw_ref = Rotation.from_matrix(R).as_quat()
    q_wxyz = SO3(R).as_quaternion_wxyz()
    assert q_wxyz[0] >= 0
    ref = q_xyzw_ref[[3, 0, 1, 2]]
    ref = ref if ref[0] >= 0 else -ref
    np.testing.assert_allclose(q_wxyz, ref, atol=1e-12)
    np.testing.assert_allclose(SO3(R).as_quaternion_xyzw(), ref[[1, 2, 3, 0]], atol=1e-12)
    assert_rot_close(SO3.from_quaternion_wxyz(q_wxyz).as_matrix(), R)
    assert_rot_close(SO3.from_quaternion_xyzw(q_xyzw_ref).as_matrix(), R)
    assert_rot_close(SO3.from_quaternion_wxyz(-q_wxyz).as_matrix(), R)  # double cover


def test_quaternion_hand_example():
    # 90 degrees about z: q = (cos 45°, 0, 0, sin 45°)
    q = SO3.Rz(np.pi / 2).as_quaternion_wxyz()
    np.testing.assert_allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=1e-15)


def test_quaternion_sign_at_half_turn():
    q = SO3.Rx(np.pi).as_quaternion_wxyz()
    np.testing.assert_allclose(q, [0, 1, 0, 0], atol=1e-15)
    # exact w == 0: the first non-zero of x, y, z is made positive
    R = SO3.from_matrix(np.diag([-1.0, 1.0, -1.0]))  # half turn about y
    np.testing.assert_array_equal(R.as_quaternion_wxyz(), [0, 0, 1, 0])
    q = SO3.from_angle_axis(np.pi, [0, -1, 0]).as_quaternion_wxyz()
    assert q[0] >= 0 and abs(abs(q[2]) - 1) < 1e-15


def test_quaternion_validation():
    with pytest.raises(InvalidInput, match="norm"):
        SO3.from_quaternion_wxyz([1, 1, 0, 0])
    assert_rot_close(SO3.from_quaternion_wxyz([2, 0, 0, 0], normalize=True).as_matrix(), np.eye(3))
    with pytest.raises(InvalidInput, match="zero norm"):
        SO3.from_quaternion_wxyz([0, 0, 0, 0], normalize=True)
    with pytest.raises(InvalidInput, match=r"shape \(4,\)"):
        SO3.from_quaternion_wxyz([1, 0, 0])
    with pytest.raises(InvalidInput, match="finite"):
        SO3.from_quaternion_wxyz([np.nan, 0, 0, 1])


# ----------------------------------------------------------------------------- angle-axis, exp/log
def rodrigues_ref(theta, v):
    v = np.asarray(v, float) / np.linalg.norm(v)
    # the notes: R = I + sin θ S(v) + (1 - cos θ)(v vᵀ - I)
    return (
        np.eye(3) + np.sin(theta) * skew_ref(v) + (1 - np.cos(theta)) * (np.outer(v, v) - np.eye(3))
    )


@given(
    st.floats(-10, 10),
    st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 1e-3),
)
def test_angle_axis_matches_notes_formula(theta, axis):
    assert_rot_close(SO3.from_angle_axis(theta, axis).as_matrix(), rodrigues_ref(theta, axis))


@given(seeds)
def test_angle_axis_round_trip_and_eigenvector(seed):
    R = rand_R(seed)
    theta, axis = SO3(R).as_angle_axis()
    assert 0 <= theta <= np.pi and np.isclose(np.linalg.norm(axis), 1)
    assert_rot_close(SO3.from_angle_axis(theta, axis).as_matrix(), R)
    # Euler's rotation theorem: the axis is the eigenvector of eigenvalue 1, the angle is the
    # argument of the complex pair e^{±iθ}
    w, V = np.linalg.eig(R)
    k = np.argmin(np.abs(w - 1))
    v = np.real(V[:, k])
    v /= np.linalg.norm(v)
    assert abs(abs(v @ axis) - 1) < 1e-9
    others = np.delete(w, k)
    assert np.allclose(np.sort(np.abs(np.angle(others))), [theta, theta], atol=1e-7)
    # the sign: rotating a vector orthogonal to the axis by theta about +axis
    u = np.cross(axis, [1.0, 0, 0] if abs(axis[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    np.testing.assert_allclose(
        R @ u, np.cos(theta) * u + np.sin(theta) * np.cross(axis, u), atol=1e-12
    )


def test_identity_angle_axis():
    theta, axis = SO3.identity().as_angle_axis()
    assert theta == 0 and np.linalg.norm(axis) == 1


def test_zero_axis_rejected():
    with pytest.raises(InvalidInput, match="non-zero"):
        SO3.from_angle_axis(1.0, [0, 0, 0])


@given(seeds, st.sampled_from([1.0, 1e-3, 1e-7, 1e-10, 0.0, np.pi - 1e-6, np.pi - 1e-10, np.pi]))
def test_exp_log_round_trips(seed, angle):
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    w = angle * axis
    R = SO3.exp(w)
    assert_rot_close(R.as_matrix(), Rotation.from_rotvec(w).as_matrix(), atol=1e-12)
    w2 = R.log()
    assert_rot_close(SO3.exp(w2).as_matrix(), R.as_matrix())
    if angle < np.pi - 1e-7:  # log is unique below π
        np.testing.assert_allclose(w2, w, atol=1e-9)
    assert np.linalg.norm(w2) <= np.pi + 1e-12


@given(seeds)
def test_log_exp_on_random_rotations(seed):
    R = rand_R(seed)
    w = SO3(R).log()
    np.testing.assert_allclose(w, Rotation.from_matrix(R).as_rotvec(), atol=1e-10)
    assert_rot_close(SO3.exp(w).as_matrix(), R)


def test_skew_vex():
    v = np.array([1.0, -2.0, 3.0])
    u = np.array([0.3, 0.1, -0.7])
    np.testing.assert_allclose(skew(v) @ u, np.cross(v, u), atol=1e-15)
    np.testing.assert_allclose(vex(skew(v)), v)
    S = skew(v)
    np.testing.assert_allclose(S.T, -S)


def test_rotation_derivative_is_skew_times_R():
    # d/dt R = [ω]x R for R(t) = exp(t [ω]x) R0, checked by central differences
    rng = np.random.default_rng(6)
    R0 = random_rotation(rng)
    w = rng.normal(size=3)
    h = 1e-6
    Rp = SO3.exp(h * w).as_matrix() @ R0
    Rm = SO3.exp(-h * w).as_matrix() @ R0
    Rdot = (Rp - Rm) / (2 * h)
    np.testing.assert_allclose(Rdot, skew_ref(w) @ R0, atol=1e-8)
    np.testing.assert_allclose(vex(Rdot @ R0.T), w, atol=1e-8)


# ----------------------------------------------------------------------------- interpolation
def test_slerp_endpoints_midpoint_shortest_path():
    A = SO3.Rz(0.2)
    B = SO3.Rz(0.2 + 1.5)
    assert A.interpolate(B, 0).isclose(A, atol=1e-15)
    assert A.interpolate(B, 1).isclose(B, atol=1e-12)
    assert A.interpolate(B, 0.5).isclose(SO3.Rz(0.2 + 0.75), atol=1e-12)
    # shortest path: from 170° to -170° goes through 180°, not through 0°
    C, D = SO3.Rz(np.radians(170)), SO3.Rz(np.radians(-170))
    assert C.interpolate(D, 0.5).isclose(SO3.Rz(np.pi), atol=1e-12)
    with pytest.raises(InvalidInput, match=r"\[0, 1\]"):
        A.interpolate(B, 1.5)


# ----------------------------------------------------------------------------- validation
def test_not_a_rotation_reports_the_error():
    with pytest.raises(InvalidInput, match=r"RᵀR - I\| = 3, det = 8"):
        SO3.from_matrix(2 * np.eye(3))
    with pytest.raises(InvalidInput, match="det = -1"):
        SO3.from_matrix(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(InvalidInput, match=r"shape \(3, 3\)"):
        SO3.from_matrix(np.eye(4))
    with pytest.raises(InvalidInput, match="finite"):
        SO3.from_matrix(np.full((3, 3), np.nan))
    with pytest.raises(InvalidInput, match="numeric"):
        SO3.from_matrix("eye")


def test_normalize_repairs_drift_but_not_garbage():
    R = SO3.from_rpy(0.3, -0.2, 1.0).as_matrix()
    noisy = R + 1e-6 * np.random.default_rng(7).normal(size=(3, 3))
    with pytest.raises(InvalidInput):
        SO3.from_matrix(noisy)
    fixed = SO3.from_matrix(noisy, normalize=True).as_matrix()
    np.testing.assert_allclose(fixed.T @ fixed, np.eye(3), atol=1e-14)
    assert np.max(np.abs(fixed - R)) < 1e-5
    printed = np.round(R, 4)  # a matrix copied with 4 decimals
    SO3.from_matrix(printed, normalize=True)
    with pytest.raises(InvalidInput, match="too far"):
        SO3.from_matrix(np.diag([1.0, 1.0, -1.0]), normalize=True)
    with pytest.raises(InvalidInput, match="too far"):
        SO3.from_matrix(1.5 * R, normalize=True)


def test_immutable_and_copies():
    R = SO3.Rz(0.5)
    with pytest.raises(AttributeError):
        R._R = np.eye(3)
    M = R.as_matrix()
    M[0, 0] = 99
    assert R.as_matrix()[0, 0] != 99
    src = np.eye(3)
    R2 = SO3(src)
    src[0, 0] = 5
    assert R2.as_matrix()[0, 0] == 1


def test_bad_operands_raise_armkit_errors():
    with pytest.raises(ArmkitError):
        SO3.Rz(0.1) @ np.zeros(4)
    with pytest.raises(ArmkitError):
        SO3.Rz(0.1) @ "x"
    with pytest.raises(ArmkitError):
        SO3.Rx(np.nan)
    with pytest.raises(ArmkitError):
        SO3.Rx([1.0, 2.0])


def test_hash_eq_pickle():
    import pickle

    R = SO3.from_rpy(0.1, 0.2, 0.3)
    R2 = pickle.loads(pickle.dumps(R))
    assert R2 == R and hash(R2) == hash(R)
    assert "SO3.from_rpy(roll=0.1" in repr(R)
