"""Seeds for work split into seeded parts (ik_batch, reachability maps, base placement)."""

import numpy as np
import pytest

from armkit import InvalidInput, Robot
from armkit._validation import as_seed
from armkit.workspace import base_placement, reachability_map


def test_as_seed_takes_what_every_rng_takes():
    """An int seed >= 0, None (0) or a Generator (one seed drawn from it), as as_rng."""
    assert as_seed(3) == 3 and as_seed(np.int64(4)) == 4 and as_seed(None) == 0
    drawn = int(np.random.default_rng(5).integers(0, 2**31 - 1))
    assert as_seed(np.random.default_rng(5)) == drawn
    for bad in (-1, 1.5, "1", True, np.bool_(True)):
        with pytest.raises(InvalidInput, match="seed"):
            as_seed(bad)


def test_a_batch_seeded_by_a_generator_equals_the_one_seeded_by_the_seed_it_draws():
    robot = Robot.load("puma560")
    rng = np.random.default_rng(2)
    T = [robot.fk(robot.random_q(rng)) for _ in range(4)]
    drawn = int(np.random.default_rng(7).integers(0, 2**31 - 1))
    a = robot.ik_batch(T, rng=np.random.default_rng(7), method="numerical", timeout=None)
    b = robot.ik_batch(T, rng=drawn, method="numerical", timeout=None)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.q, y.q)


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
