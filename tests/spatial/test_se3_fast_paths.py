"""The float kernels behind SE3.from_matrix, log, @ point and inverse, against NumPy and
Pinocchio, at and around the validation tolerance."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from armkit import SE3, InvalidInput
from armkit.spatial.so3 import ORTHONORMAL_TOL


def array_criteria(M):
    """The acceptance rule of from_matrix, evaluated with NumPy (independent of the kernel)."""
    R = M[:3, :3]
    err = np.max(np.abs(R.T @ R - np.eye(3)))
    det = np.linalg.det(R)
    bottom = np.max(np.abs(M[3] - [0, 0, 0, 1]))
    finite = np.all(np.isfinite(M))
    return bool(
        finite
        and err <= ORTHONORMAL_TOL
        and abs(det - 1) <= ORTHONORMAL_TOL
        and bottom <= ORTHONORMAL_TOL
    )


@given(
    seed=st.integers(0, 2**32 - 1),
    scale=st.sampled_from([0.0, 1e-11, 3e-10, 1e-9, 2e-9, 1e-8, 1e-6]),
    entry=st.integers(0, 15),
)
def test_from_matrix_accepts_exactly_what_the_array_rule_accepts(seed, scale, entry):
    rng = np.random.default_rng(seed)
    M = SE3.sample_uniform(rng).as_matrix()
    M.flat[entry] += scale * rng.choice([-1.0, 1.0])  # perturb one entry (bottom row too)
    near_edge = False
    R = M[:3, :3]
    margin = abs(np.max(np.abs(R.T @ R - np.eye(3))) - ORTHONORMAL_TOL)
    near_edge = margin < 1e-14  # round-off may decide either way exactly at the tolerance
    if near_edge:
        return
    if array_criteria(M):
        T = SE3.from_matrix(M)
        np.testing.assert_array_equal(T.as_matrix()[:3], M[:3])
        np.testing.assert_array_equal(T.as_matrix()[3], [0, 0, 0, 1])  # made exact
    else:
        with pytest.raises(InvalidInput, match=r"rotation|bottom row"):
            SE3.from_matrix(M)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 1e308])
@pytest.mark.parametrize("entry", [0, 5, 3, 11, 12, 15])
def test_from_matrix_rejects_non_finite_and_huge_entries(bad, entry):
    M = np.eye(4)
    M.flat[entry] = bad
    if entry in (3, 11) and bad == 1e308:  # a huge but finite translation is a valid pose
        assert SE3.from_matrix(M).translation[entry // 4] == 1e308
        return
    with pytest.raises(InvalidInput):
        SE3.from_matrix(M)


def test_from_matrix_of_none_and_junk_raises():
    for junk in (None, "eye", b"1234", {"a": 1}, np.eye(4, dtype=complex), np.eye(3), []):
        with pytest.raises(InvalidInput):
            SE3.from_matrix(junk)
    assert SE3() == SE3.identity()  # SE3() is still the identity by definition


def test_log_matches_pinocchio_near_zero_and_near_pi():
    rng = np.random.default_rng(3)
    for angle in (0.0, 1e-12, 1e-8, 1e-5, 1e-2, 1.0, 3.0, math.pi - 1e-6, math.pi - 1e-9, math.pi):
        for _ in range(20):
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            xi = np.r_[rng.normal(size=3), angle * axis]
            M = pin.exp6(pin.Motion(xi[:3], xi[3:]))
            T = SE3.from_matrix(M.homogeneous)
            got = T.log()
            assert SE3.exp(got).isclose(T, atol=1e-12)
            if angle < math.pi - 1e-6:  # at π the sign of the axis is a convention
                np.testing.assert_allclose(got, pin.log6(M).vector, atol=1e-9)


def test_point_transform_and_inverse_match_numpy():
    rng = np.random.default_rng(4)
    for _ in range(200):
        T = SE3.sample_uniform(rng, 5.0)
        p = rng.normal(size=3) * 10
        M = T.as_matrix()
        np.testing.assert_allclose(T @ p, M[:3, :3] @ p + M[:3, 3], atol=1e-12)
        np.testing.assert_allclose(T.inverse().as_matrix(), np.linalg.inv(M), atol=1e-12)
    T = SE3.Trans(1e308, 0.0, 0.0)
    for bad in (np.array([np.nan, 0, 0]), np.array([1e308, 0, 0]), np.array([np.inf, 0, 0])):
        with pytest.raises(InvalidInput):
            T @ bad  # NaN in, or an image that overflows: never a non-finite point out
    with pytest.raises(InvalidInput, match="overflow"):
        T @ np.array([[1e308, 0, 0], [0, 0, 0]])
