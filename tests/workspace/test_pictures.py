"""Pictures of maps and base placements: the layer shown is the voxels' own indices, the
Meshcat cloud holds the voxels asked for, and the placement drawings take what they are given."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from armkit import SE3, InvalidInput, Robot
from armkit.viz import Viewer
from armkit.workspace import BaseCandidate, plot_placement, reachability_map

PUMA = Robot.load("puma560")


@pytest.fixture(scope="module")
def rmap():
    return reachability_map(PUMA, resolution=0.3, n_orientations=4, progress=False)


@pytest.mark.parametrize("axis, column, row", [("z", 0, 1), ("y", 0, 2), ("x", 1, 2)])
def test_a_layer_is_the_index_at_each_pixel_centre(rmap, axis, column, row):
    value = 0.1
    image, (left, right, bottom, top) = rmap.layer(axis, value)
    n = rmap.shape[0]
    assert image.shape == (n, n) and (left, bottom) == (-rmap.extent, -rmap.extent)
    centres = (np.arange(n) + 0.5) * rmap.resolution - rmap.extent
    for r in range(n):
        for c in range(n):
            p = np.zeros(3)
            p["xyz".index(axis)] = value
            p[column], p[row] = centres[c], centres[r]
            assert image[r, c] == rmap.index_at(p)
    assert image.max() > 0


def test_index_at_takes_many_points_and_zero_outside(rmap):
    pts = np.vstack([rmap.centers[::7], [[10.0, 0, 0], [0, -10.0, 0]]])
    many = rmap.index_at(pts)
    assert many.shape == (len(pts),)
    assert np.array_equal(many[:-2], [rmap.index_at(p) for p in pts[:-2]])
    assert np.array_equal(many[:-2], rmap.index[::7]) and not many[-2:].any()
    with pytest.raises(InvalidInput):
        rmap.index_at([[np.nan, 0, 0]])


def test_plot_slice_draws_the_layer_and_rejects_bad_cuts(rmap):
    ax = rmap.plot_slice("z", 0.1)
    shown = ax.images[0].get_array()
    image, _ = rmap.layer("z", 0.1)
    assert np.array_equal(shown.filled(0.0), image)
    assert np.all(shown.mask == (image == 0))  # unreachable voxels are left blank
    for axis, value in (("w", 0.0), ("z", 10.0)):
        with pytest.raises(InvalidInput):
            rmap.layer(axis, value)


def test_the_meshcat_cloud_holds_the_chosen_voxels(rmap):
    with Viewer() as v:
        assert v.reachability(rmap) == int(np.sum(rmap.index > 0))
        half = rmap.centers[:, 1] <= 0
        assert v.reachability(rmap, min_index=50, mask=half) == int(
            np.sum((rmap.index > 50) & half)
        )
        with pytest.raises(InvalidInput):
            v.reachability(rmap, mask=half[:-1])
        with pytest.raises(InvalidInput):
            v.reachability("map")


def test_placement_pictures(rmap):
    base = SE3.Trans(0.5, 0.2, 0.0) @ SE3.Rz(0.4)
    q = PUMA.random_q(np.random.default_rng(1))
    task = base @ PUMA.fk(q)
    cands = [BaseCandidate(base, 1, 50.0), BaseCandidate(SE3.Trans(-0.5, 0, 0), 0, 10.0)]
    ax = plot_placement(cands, [task])
    assert len(ax.patches) == 2 and len(ax.texts) == 2
    with Viewer(PUMA) as v:
        v.base_placement(cands, [task])
        # the robot stands on the best base: its tool is at the task seen from that base
        tool = PUMA.fk(v._q)
        assert np.allclose((base @ tool).translation, task.translation, atol=1e-6)
        with pytest.raises(InvalidInput):
            v.base_placement([], [task])
    with pytest.raises(InvalidInput):
        plot_placement([], [task])
