"""The C restart-bank query (native/bank.c, on a grid) against the NumPy scan it replaces.

Both return the bank configurations nearest a target pose by the same distance; they may
differ only in the order of seeds at equal distances to float32 rounding. The full distance
is recomputed here in float64 from the bank's poses, independently of both.
"""

import numpy as np
import pytest

from armkit import SE3, Robot
from armkit._native import kernel
from armkit.ik.seeds import _BANK_CANDIDATES, _ROT_WEIGHT, SeedBank

C = kernel("bank")
pytestmark = pytest.mark.skipif(
    C is None,
    reason="the compiled bank query is not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


def full_distance(bank, T, idx):
    P, R = bank.P.astype(float)[idx], bank.R.astype(float)[idx]
    return ((P - T[:3, 3]) ** 2).sum(axis=1) + _ROT_WEIGHT * (3.0 - R @ T[:3, :3].ravel())


def reference(bank, T, k):
    """The k nearest by full distance among the _BANK_CANDIDATES nearest by position."""
    P = bank.P.astype(float)
    by_position = np.argsort(((P - T[:3, 3]) ** 2).sum(axis=1), kind="stable")
    candidates = by_position[:_BANK_CANDIDATES]
    return candidates[np.argsort(full_distance(bank, T, candidates), kind="stable")[:k]]


@pytest.mark.parametrize("name", ["panda_mdh", "ur5_dh", "planar3"])
def test_the_grid_query_returns_the_nearest_seeds(name):
    robot = Robot.load(name)
    km = robot.model
    bank = SeedBank(km, km.tool_frame_id)
    rng = np.random.default_rng(31)
    targets = [robot.fk(km.random_q(rng))._T for _ in range(400)]
    targets += [SE3.Trans(5.0, 0.0, 0.0)._T, SE3.Trans(0.0, -3.0, -3.0)._T, np.eye(4)]
    exact = 0
    for T in targets:
        fast = bank.nearest(T, 32)
        want = reference(bank, T, 32)
        np.testing.assert_allclose(
            full_distance(bank, T, fast), full_distance(bank, T, want), rtol=0, atol=1e-6
        )
        exact += list(fast) == list(want)
        grid = bank._grid
        bank._grid = None  # the NumPy scan
        try:
            slow = bank.nearest(T, 32)
        finally:
            bank._grid = grid
        np.testing.assert_allclose(
            full_distance(bank, T, fast), full_distance(bank, T, slow), rtol=0, atol=1e-6
        )
    assert exact >= 0.99 * len(targets)


def test_the_grid_query_refuses_arrays_that_do_not_fit():
    robot = Robot.load("ur5_dh")
    bank = SeedBank(robot.model, robot.model.tool_frame_id)
    P, R, order, start, grid = bank._grid
    T = np.eye(4)
    assert len(C.nearest(P, R, order, start, grid, T, 5, 128, 0.1)) == 5
    with pytest.raises(ValueError, match="fit"):
        C.nearest(P[:-1], R, order, start, grid, T, 5, 128, 0.1)
    with pytest.raises(TypeError):  # float64 positions: refused by the binding, not copied
        C.nearest(P.astype(float), R, order, start, grid, T, 5, 128, 0.1)
    with pytest.raises(TypeError):  # not (N, 3)
        C.nearest(P[:, :2].copy(), R, order, start, grid, T, 5, 128, 0.1)


@pytest.mark.parametrize(
    "name", ["puma560", "ur5_dh", "stanford", pytest.param("panda", marks=pytest.mark.erd)]
)
def test_the_c_bank_poses_are_the_chain_fk(name):
    """poses (C, float64 FK on float32 sines and cosines) against chain_placements in float64."""
    from armkit.ik.seeds import _poses
    from armkit.kinematics.batch import chain_placements

    robot = Robot.load(name)
    km = robot.model
    fid = km.model.nframes - 1
    Q = np.random.default_rng(6).uniform(km.lower, km.upper, (500, km.nq))
    R, P = _poses(km, Q, fid)
    R0, P0 = chain_placements(km, Q, fid)
    assert R.dtype == P.dtype == np.float32
    np.testing.assert_allclose(R, R0, atol=2e-6)
    np.testing.assert_allclose(P, P0, atol=2e-6)
