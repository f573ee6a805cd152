"""The batched reference DH product agrees with the one-configuration reference."""

import numpy as np
import pytest

from armkit.models.library import BUNDLED
from tests.helpers import dh_fk_ref, dh_fk_ref_batch


@pytest.mark.parametrize("name", ["puma560", "ur5_dh", "planar2", "panda_mdh", "stanford"])
def test_batch_reference_matches_the_single_reference(name):
    dh = BUNDLED[name]()
    rng = np.random.default_rng(3)
    Q = rng.uniform(-4.0, 4.0, size=(25, dh.n))
    T = dh_fk_ref_batch(dh, Q)
    for q, Tq in zip(Q, T, strict=True):
        np.testing.assert_allclose(Tq, dh_fk_ref(dh, q)[1], rtol=0, atol=1e-12)
