import os
import tempfile

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "armkit",
    max_examples=200,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("armkit")


@pytest.fixture
def rng():
    return np.random.default_rng(0)


def pytest_configure(config):
    """armkit's cache (the allowed collision pairs) in a directory of this run, not the user's."""
    os.environ.setdefault("ARMKIT_CACHE_DIR", tempfile.mkdtemp(prefix="armkit-cache-"))
