import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from armkit import SE2, SE3, InvalidInput
from armkit.spatial import wrap_angle

coords = st.floats(-100, 100)
angles = st.floats(-20, 20)


def mat(x, y, th):
    c, s = np.cos(th), np.sin(th)
    return np.array([[c, -s, x], [s, c, y], [0, 0, 1.0]])


@given(coords, coords, angles)
def test_matrix_and_wrapping(x, y, th):
    T = SE2(x, y, th)
    assert -math.pi <= T.theta < math.pi
    np.testing.assert_allclose(T.as_matrix(), mat(x, y, th), atol=1e-12)
    assert SE2.from_matrix(T.as_matrix()).isclose(T, atol=1e-12)


@given(coords, coords, angles, coords, coords, angles)
def test_compose_inverse_match_matrices(x1, y1, t1, x2, y2, t2):
    A, B = SE2(x1, y1, t1), SE2(x2, y2, t2)
    np.testing.assert_allclose((A @ B).as_matrix(), mat(x1, y1, t1) @ mat(x2, y2, t2), atol=1e-9)
    np.testing.assert_allclose(A.inverse().as_matrix(), np.linalg.inv(mat(x1, y1, t1)), atol=1e-9)
    assert (A @ A.inverse()).isclose(SE2.identity(), atol=1e-9)


def test_points_and_se3():
    T = SE2(1, 2, np.pi / 2)
    np.testing.assert_allclose(T @ np.array([1.0, 0]), [1, 3], atol=1e-15)
    P = np.array([[1.0, 0], [0, 1]])
    np.testing.assert_allclose(T @ P, [[1, 3], [0, 2]], atol=1e-15)
    T3 = T.to_se3()
    assert isinstance(T3, SE3)
    np.testing.assert_allclose(T3 @ np.array([1.0, 0, 5]), [1, 3, 5], atol=1e-15)


@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(-3.1, 3.1))
def test_exp_log(vx, vy, w):
    T = SE2.exp([vx, vy, w])
    np.testing.assert_allclose(T.log(), [vx, vy, w], atol=1e-9)
    # constant-twist motion: integrate the body-frame velocity in many small steps
    n = 2000
    P = SE2.identity()
    step = SE2.exp(np.array([vx, vy, w]) / n)
    for _ in range(n):
        P = P @ step
    assert P.isclose(T, atol=1e-8)


def test_exp_arc_by_hand():
    # unit speed forward while turning at 1 rad/s for pi/2 s: quarter circle of radius 1
    T = SE2.exp([np.pi / 2, 0, np.pi / 2])
    assert T.isclose(SE2(1, 1, np.pi / 2), atol=1e-12)


def test_wrap_angle():
    assert wrap_angle(np.pi) == -np.pi
    assert wrap_angle(-np.pi) == -np.pi
    assert wrap_angle(3 * np.pi / 2) == pytest.approx(-np.pi / 2)
    assert wrap_angle(0.0) == 0.0
    a = np.linspace(-50, 50, 10001)
    w = wrap_angle(a)
    assert np.all(w >= -np.pi) and np.all(w < np.pi)
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-12)
    assert wrap_angle(-1e-300) == -1e-300
    assert -np.pi <= wrap_angle(-np.pi - 1e-17) < np.pi
    with pytest.raises(InvalidInput):
        wrap_angle(float("nan"))
    with pytest.raises(InvalidInput):
        wrap_angle(np.array([0.0, np.inf]))


def test_validation():
    with pytest.raises(InvalidInput):
        SE2(np.nan, 0, 0)
    with pytest.raises(InvalidInput):
        SE2.from_matrix(np.eye(4))
    with pytest.raises(InvalidInput):
        SE2.from_matrix(np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(InvalidInput):
        SE2.from_vector([1, 2])
    with pytest.raises(AttributeError):
        SE2().x = 3
    np.testing.assert_allclose(SE2.from_vector([1, 2, 3]).as_vector(), [1, 2, 3])
