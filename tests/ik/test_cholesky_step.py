"""The Cholesky solve of an IK step against NumPy's LAPACK solve: the one in use
(armkit.ik.qp.cholesky: the kernel when compiled) and the fallback (Eigen's LLT)."""

import threading

import numpy as np
import pytest

from armkit.ik.qp import _eigen_solve, cholesky


def damped_normal_equations(n, damping, rng):
    A = rng.normal(size=(6, n))
    return A.T @ A + damping * np.eye(n), rng.normal(size=n)  # rank 6 plus damping


@pytest.mark.parametrize("solver", ["in use", "eigen"])
@pytest.mark.parametrize("n", [1, 2, 6, 7, 12, 16, 17, 65])
def test_the_solve_matches_lapack_on_damped_normal_equations(n, solver):
    rng = np.random.default_rng(n)
    solve = cholesky(n) if solver == "in use" else _eigen_solve(n)
    for damping in (1e-9, 1e-3, 10.0):
        H, g = damped_normal_equations(n, damping, rng)
        x = solve(H, g)
        want = np.linalg.solve(H, g)
        assert np.linalg.norm(x - want) <= 1e-9 * np.linalg.cond(H) * np.linalg.norm(want)
        residual = np.linalg.norm(H @ x - g)  # backward stable: of the order of eps |H| |x|
        assert residual <= 1e-13 * n * np.linalg.norm(H) * np.linalg.norm(x) + 1e-300


@pytest.mark.parametrize("make", [cholesky, _eigen_solve], ids=["in use", "eigen"])
def test_a_matrix_that_is_not_positive_definite_gives_nan(make):
    assert np.isnan(make(2)(np.array([[1.0, 2.0], [2.0, 1.0]]), np.ones(2))).all()
    assert np.isnan(make(2)(np.full((2, 2), np.nan), np.ones(2))).all()


def test_each_thread_has_its_own_factorisation():
    mine = cholesky(3)
    other = []
    t = threading.Thread(target=lambda: other.append(cholesky(3)))
    t.start()
    t.join()
    assert other[0] is not mine
    assert cholesky(3) is mine
