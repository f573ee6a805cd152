import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from armkit import SE3, SO3, ArmkitError, InvalidInput
from tests.helpers import homog, random_rotation, rotx, roty, rotz, skew_ref, transl

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def rand_T(rng, scale=2.0):
    return homog(random_rotation(rng), rng.uniform(-scale, scale, 3))


def close(A, B, atol=1e-12):
    np.testing.assert_allclose(np.asarray(A), np.asarray(B), rtol=0, atol=atol)


# ----------------------------------------------------------------------------- construction
def test_constructors_match_textbook_matrices():
    close(SE3.Trans(1, 2, 3).as_matrix(), transl(1, 2, 3))
    close(SE3.Trans([1, 2, 3]).as_matrix(), transl(1, 2, 3))
    close(SE3.Rx(0.3).as_matrix(), homog(rotx(0.3)))
    close(SE3.Ry(0.3).as_matrix(), homog(roty(0.3)))
    close(SE3.Rz(0.3).as_matrix(), homog(rotz(0.3)))
    R = rotz(0.4) @ rotx(-1.0)
    T = SE3.from_rotation_translation(R, [1, 2, 3])
    close(T.as_matrix(), homog(R, [1, 2, 3]))
    close(SE3.from_rotation_translation(SO3(R), [1, 2, 3]).as_matrix(), homog(R, [1, 2, 3]))
    close(T.rotation.as_matrix(), R)
    close(T.translation, [1, 2, 3])
    close(
        SE3.from_xyz_rpy([1, 2, 3], [0.1, 0.2, 0.3]).as_matrix(),
        homog(rotz(0.3) @ roty(0.2) @ rotx(0.1), [1, 2, 3]),
    )
    close(SE3().as_matrix(), np.eye(4))
    close(SE3.identity().as_matrix(), np.eye(4))


def test_from_matrix_validation():
    with pytest.raises(InvalidInput, match="bottom row"):
        SE3.from_matrix(np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 1.0]]))
    with pytest.raises(InvalidInput, match="not a rotation"):
        SE3.from_matrix(np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(InvalidInput, match=r"shape \(4, 4\)"):
        SE3.from_matrix(np.eye(3))
    with pytest.raises(InvalidInput, match="finite"):
        SE3.from_matrix(np.full((4, 4), np.inf))
    with pytest.raises(InvalidInput):
        SE3.from_rotation_translation(np.eye(3), [1, 2])
    with pytest.raises(InvalidInput):
        SE3.from_rotation_translation(2 * np.eye(3), [1, 2, 3])
    with pytest.raises(InvalidInput):
        SE3.Trans(1, 2)
    drift = homog(rotz(0.3) + 1e-7, [1, 2, 3])
    fixed = SE3.from_matrix(drift, normalize=True).as_matrix()
    close(fixed[:3, :3].T @ fixed[:3, :3], np.eye(3), atol=1e-14)


# ----------------------------------------------------------------------------- group
@given(seeds)
def test_group_axioms_and_inverse(seed):
    rng = np.random.default_rng(seed)
    A, B, C = (SE3(rand_T(rng)) for _ in range(3))
    assert ((A @ B) @ C).isclose(A @ (B @ C), atol=1e-12)
    assert (A @ A.inverse()).isclose(SE3.identity(), atol=1e-12)
    assert (A.inverse() @ A).isclose(SE3.identity(), atol=1e-12)
    close(A.inverse().as_matrix(), np.linalg.inv(A.as_matrix()), atol=1e-12)
    close((A @ B).as_matrix(), A.as_matrix() @ B.as_matrix(), atol=1e-14)


def test_not_commutative():
    A, B = SE3.Trans(1, 0, 0), SE3.Rz(np.pi / 2)
    assert not (A @ B).isclose(B @ A, atol=1e-6)


def test_transform_points():
    rng = np.random.default_rng(0)
    T = SE3(rand_T(rng))
    P = rng.normal(size=(7, 3))
    ref = (T.as_matrix() @ np.c_[P, np.ones(7)].T).T[:, :3]
    close(T @ P, ref, atol=1e-14)
    close(T @ P[3], ref[3], atol=1e-14)
    with pytest.raises(InvalidInput):
        T @ np.zeros((3, 4))


def test_compose_with_so3_both_ways():
    T = SE3.Trans(1, 2, 3)
    R = SO3.Rz(0.5)
    close((T @ R).as_matrix(), transl(1, 2, 3) @ homog(rotz(0.5)))
    close((R @ T).as_matrix(), homog(rotz(0.5)) @ transl(1, 2, 3))


def test_long_chain_stays_rigid():
    rng = np.random.default_rng(1)
    steps = [SE3(rand_T(rng, 0.01)) for _ in range(50)]
    T = SE3.identity()
    for k in range(100_000):
        T = T @ steps[k % 50]
    M = T.as_matrix()
    assert np.max(np.abs(M[:3, :3].T @ M[:3, :3] - np.eye(3))) < 1e-9
    SE3.from_matrix(M)


# ----------------------------------------------------------------------------- exp / log
@given(seeds, st.sampled_from([1.0, 1e-3, 1e-6, 1e-9, 0.0, np.pi - 1e-6, np.pi - 1e-9, 2.5]))
def test_exp_log_agree_with_pinocchio(seed, angle):
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    xi = np.r_[rng.uniform(-2, 2, 3), angle * axis]
    T = SE3.exp(xi)
    ref = pin.exp6(pin.Motion(xi[:3], xi[3:]))  # Pinocchio's Motion is [v; w] too
    close(T.as_matrix(), ref.homogeneous, atol=1e-12)
    xi2 = T.log()
    assert SE3.exp(xi2).isclose(T, atol=1e-12)
    if angle < np.pi - 1e-7:
        close(xi2, xi, atol=1e-8)
        close(xi2, pin.log6(ref).vector, atol=1e-8)


@given(seeds)
def test_log_of_random_transforms(seed):
    rng = np.random.default_rng(seed)
    T = SE3(rand_T(rng))
    xi = T.log()
    assert SE3.exp(xi).isclose(T, atol=1e-11)
    close(xi, pin.log6(pin.SE3(T.as_matrix())).vector, atol=1e-8)


def test_exp_pure_translation_and_pure_rotation():
    close(SE3.exp([1, 2, 3, 0, 0, 0]).as_matrix(), transl(1, 2, 3), atol=0)
    close(SE3.exp([0, 0, 0, 0, 0, 0.7]).as_matrix(), homog(rotz(0.7)), atol=1e-15)


# ----------------------------------------------------------------------------- adjoint
def test_adjoint_structure_and_pinocchio():
    rng = np.random.default_rng(2)
    for _ in range(50):
        T = SE3(rand_T(rng))
        R, t = T.rotation.as_matrix(), T.translation
        Ad = T.adjoint()
        close(Ad[:3, :3], R)
        close(Ad[3:, 3:], R)
        close(Ad[:3, 3:], skew_ref(t) @ R)
        close(Ad[3:, :3], np.zeros((3, 3)))
        close(Ad, pin.SE3(T.as_matrix()).action, atol=1e-14)


def test_adjoint_is_a_homomorphism_and_moves_twists():
    rng = np.random.default_rng(3)
    A, B = SE3(rand_T(rng)), SE3(rand_T(rng))
    close((A @ B).adjoint(), A.adjoint() @ B.adjoint(), atol=1e-12)
    # T exp(xi) T⁻¹ = exp(Ad_T xi)
    xi = rng.normal(size=6)
    assert (A @ SE3.exp(xi) @ A.inverse()).isclose(SE3.exp(A.adjoint() @ xi), atol=1e-10)


def test_twist_example_from_the_notes():
    # {B} relative to {C}: R = Rz(pi/4), t = [0, 3, 0]; B's twist in B: [-√2/2, √2/2, 0, 0, 0, 1]
    T_C_B = SE3.from_rotation_translation(SO3.Rz(np.pi / 4), [0, 3, 0])
    v_B = np.array([-np.sqrt(2) / 2, np.sqrt(2) / 2, 0, 0, 0, 1])
    v_C = T_C_B.adjoint() @ v_B
    # by hand: R v = [-1, 0, 0]; ω_C = [0, 0, 1]; t × ω_C = [3, 0, 0]; v_C = [2, 0, 0]
    close(v_C, [2, 0, 0, 0, 0, 1], atol=1e-15)


# ----------------------------------------------------------------------------- interpolation
def test_interpolate_endpoints_midpoint():
    A = SE3.from_rotation_translation(SO3.Rx(0.2), [0, 0, 0])
    B = SE3.from_rotation_translation(SO3.Rx(1.2), [2, -4, 6])
    assert A.interpolate(B, 0).isclose(A, atol=1e-15)
    assert A.interpolate(B, 1).isclose(B, atol=1e-12)
    mid = A.interpolate(B, 0.5)
    close(mid.translation, [1, -2, 3], atol=1e-15)
    assert mid.rotation.isclose(SO3.Rx(0.7), atol=1e-12)
    # shortest rotation arc
    C = SE3.Rz(np.radians(170))
    D = SE3.Rz(np.radians(-170))
    assert C.interpolate(D, 0.5).rotation.isclose(SO3.Rz(np.pi), atol=1e-12)
    with pytest.raises(InvalidInput):
        A.interpolate(B, -0.1)
    with pytest.raises(InvalidInput):
        A.interpolate(SO3.identity(), 0.5)


def test_interpolation_is_straight_and_constant_speed():
    rng = np.random.default_rng(4)
    A, B = SE3(rand_T(rng)), SE3(rand_T(rng))
    s = np.linspace(0, 1, 11)
    pts = np.array([A.interpolate(B, si).translation for si in s])
    close(pts, A.translation + s[:, None] * (B.translation - A.translation), atol=1e-14)
    angles = [A.rotation.inverse().__matmul__(A.interpolate(B, si).rotation).angle() for si in s]
    close(np.diff(angles), np.full(10, angles[-1] / 10), atol=1e-12)


# ----------------------------------------------------------------------------- pinocchio
def test_pinocchio_round_trip():
    rng = np.random.default_rng(5)
    T = SE3(rand_T(rng))
    M = T.to_pin()
    assert isinstance(M, pin.SE3)
    close(M.homogeneous, T.as_matrix(), atol=0)
    assert SE3.from_pin(M) == T
    with pytest.raises(InvalidInput):
        SE3.from_pin(np.eye(4))


def test_immutable_repr_pickle():
    import pickle

    T = SE3.from_xyz_rpy([1, 2, 3], [0.1, 0.2, 0.3])
    with pytest.raises(AttributeError):
        T.foo = 1
    assert pickle.loads(pickle.dumps(T)) == T
    assert repr(T) == "SE3(xyz=[1, 2, 3], rpy=[0.1, 0.2, 0.3])"
    with pytest.raises(ArmkitError):
        T @ 3
