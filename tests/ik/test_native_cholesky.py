"""The Cholesky kernel of an IK step (native/cholesky.cpp) against NumPy's LAPACK solve."""

import numpy as np
import pytest

from armkit._native import kernel

C = kernel("cholesky")
pytestmark = pytest.mark.skipif(
    C is None,
    reason="the Cholesky kernel is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


@pytest.mark.parametrize("n", [1, 2, 6, 7, 12, 16, 17, 65])
def test_the_solve_matches_lapack_on_damped_normal_equations(n):
    rng = np.random.default_rng(n)
    for damping in (1e-9, 1e-3, 10.0):
        A = rng.normal(size=(6, n))
        H = A.T @ A + damping * np.eye(n)  # the IK step's matrix: rank 6 plus damping
        g = rng.normal(size=n)
        x = np.empty(n)
        assert C.solve_into(H, g, x)
        want = np.linalg.solve(H, g)
        assert np.linalg.norm(x - want) <= 1e-9 * np.linalg.cond(H) * np.linalg.norm(want)
        residual = np.linalg.norm(H @ x - g)  # backward stable: of the order of eps |H| |x|
        assert residual <= 1e-13 * n * np.linalg.norm(H) * np.linalg.norm(x) + 1e-300


def test_a_matrix_that_is_not_positive_definite_gives_nan():
    x = np.empty(2)
    assert not C.solve_into(np.array([[1.0, 2.0], [2.0, 1.0]]), np.ones(2), x)
    assert np.isnan(x).all()
    assert not C.solve_into(np.full((2, 2), np.nan), np.ones(2), x)


def test_the_binding_checks_shapes_types_and_layouts():
    x = np.empty(3)
    with pytest.raises(ValueError, match="n >= 1"):
        C.solve_into(np.eye(2), np.ones(3), x)
    with pytest.raises(TypeError):  # float32: refused, not silently copied
        C.solve_into(np.eye(3, dtype=np.float32), np.ones(3), x)
    with pytest.raises(TypeError):  # the output is not contiguous
        C.solve_into(np.eye(3), np.ones(3), np.empty(6)[::2])
    with pytest.raises(TypeError):  # a read-only output
        C.solve_into(np.eye(3), np.ones(3), np.broadcast_to(np.empty(1), (3,)))
