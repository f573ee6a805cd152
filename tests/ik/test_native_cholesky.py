"""The Cholesky kernel of an IK step (native/cholesky.cpp): its failure and its binding.

Its answers against LAPACK are in tests/ik/test_cholesky_step.py (the solver in use).
"""

import numpy as np
import pytest

from armkit._native import kernel

C = kernel("cholesky")
pytestmark = pytest.mark.skipif(
    C is None,
    reason="the Cholesky kernel is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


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
