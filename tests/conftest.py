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
