"""Seeds for work split into seeded parts (ik_batch, reachability maps, base placement)."""

import numpy as np
import pytest

from armkit import InvalidInput, Robot
from armkit._validation import as_seed
from armkit.workspace import base_placement, reachability_map


def test_as_seed_takes_non_negative_ints_only():
    assert as_seed(3) == 3 and as_seed(np.int64(4)) == 4 and as_seed(None, default=0) == 0
    for bad in (None, -1, 1.5, "1", True, np.bool_(True), np.random.default_rng(0)):
        with pytest.raises(InvalidInput, match="seed"):
            as_seed(bad)


def test_batches_and_maps_say_the_same_about_a_bad_seed():
    robot = Robot.load("planar2")
    T = [robot.fk(robot.neutral())]
    calls = [
        lambda rng: robot.ik_batch(T, rng=rng),
        lambda rng: reachability_map(robot, resolution=0.5, n_orientations=1, rng=rng),
        lambda rng: base_placement(robot, T, rng=rng),
    ]
    for call in calls:
        for bad in (-1, 2.5, True):
            with pytest.raises(InvalidInput, match=r"int seed|seed must be an integer >= 0"):
                call(bad)
