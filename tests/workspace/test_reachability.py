"""Reachability maps: indices against poses solved one by one, the box's edges, the back ends
agreeing, and files read back."""

import numpy as np
import pytest

from armkit import InvalidInput, Robot
from armkit.workspace import ReachabilityMap, orientation_set, reachability_map, sphere_directions

PUMA = Robot.load("puma560")


@pytest.fixture(scope="module")
def rmap():
    return reachability_map(PUMA, resolution=0.3, n_orientations=8, n_spins=2, progress=False)


def test_the_orientation_set_is_uniform_and_made_of_rotations():
    d = sphere_directions(500)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.linalg.norm(d.mean(axis=0)) < 0.01  # balanced over the sphere
    assert abs(np.mean(d[:, 2] > 0) - 0.5) < 0.01  # half in each hemisphere
    R = orientation_set(12, 3)
    assert R.shape == (36, 3, 3)
    np.testing.assert_allclose(
        np.einsum("nji,njk->nik", R, R), np.broadcast_to(np.eye(3), R.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0)
    np.testing.assert_allclose(R[::3, :, 2], -sphere_directions(12), atol=1e-12)  # approach inwards


def test_a_voxel_index_equals_its_poses_solved_one_by_one(rmap):
    rng = np.random.default_rng(0)
    reachable = np.flatnonzero(rmap.index > 0)
    for i in [*rng.choice(reachable, 4, replace=False), *rng.choice(len(rmap.index), 4)]:
        poses = rmap.poses(int(i))
        solved = sum(bool(PUMA.ik_analytic(T)) for T in poses)  # the closed form, one by one
        assert rmap.index[i] == pytest.approx(100.0 * solved / len(poses))
        if solved:
            best = max(PUMA.manipulability(s.q) for T in poses for s in PUMA.ik_analytic(T))
            assert rmap.manipulability[i] == pytest.approx(best)
        else:
            assert np.isnan(rmap.manipulability[i])


def test_beyond_the_reach_is_zero_and_the_neutral_tool_is_reachable(rmap):
    assert rmap.index_at([10.0, 0.0, 0.0]) == 0.0
    assert rmap.index_at(rmap.centers[0]) == 0.0  # a corner of the box, beyond the reach
    assert rmap.index_at(PUMA.fk(PUMA.neutral()).translation) > 0.0


def test_serial_process_and_dask_maps_are_identical_and_files_read_back(rmap, client, tmp_path):
    settings = dict(resolution=0.3, n_orientations=8, n_spins=2, progress=False)
    other = reachability_map(
        PUMA, backend="processes", chunk_size=500, path=tmp_path / "puma.h5", **settings
    )
    on_dask = reachability_map(PUMA, backend="dask", client=client, chunk_size=300, **settings)
    for m in (other, on_dask):
        np.testing.assert_array_equal(m.index, rmap.index)
        np.testing.assert_array_equal(m.manipulability, rmap.manipulability)
    # timeout=None: a wall-clock budget is not a seed; on a loaded machine an iterated request
    # can stop at its 50 ms budget in one back end and not in the other (seen in CI's second leg)
    numerical = dict(
        resolution=0.5, extent=0.5, n_orientations=3, progress=False, rng=3,
        ik_options={"timeout": None},
    )  # fmt: skip
    arm = Robot.load("kr5")  # no closed form: the numerical IK path
    serial = reachability_map(arm, **numerical)
    np.testing.assert_array_equal(
        reachability_map(arm, backend="dask", client=client, chunk_size=12, **numerical).index,
        serial.index,
    )
    back = ReachabilityMap.load(tmp_path / "puma.h5")
    np.testing.assert_array_equal(back.index, rmap.index)
    np.testing.assert_array_equal(back.centers, rmap.centers)
    assert back.resolution == rmap.resolution and back.meta["robot"] == "puma560"
    assert back.meta["n_spins"] == 2 and "armkit_version" in back.meta


def test_bad_settings_raise():
    for kw in ({"resolution": 0.0}, {"resolution": 0.3, "n_orientations": 0},
               {"resolution": 0.3, "extent": -1.0}, {"resolution": 1e-3, "extent": 5.0}):  # fmt: skip
        with pytest.raises(InvalidInput):
            reachability_map(PUMA, progress=False, **kw)
    with pytest.raises(InvalidInput):
        ReachabilityMap.load("/nonexistent/map.h5")


def test_pruning_by_flood_fill_saves_requests_and_changes_nothing(rmap):
    full = reachability_map(
        PUMA, resolution=0.3, n_orientations=8, n_spins=2, progress=False, prune=False
    )
    np.testing.assert_array_equal(rmap.index, full.index)
    np.testing.assert_array_equal(rmap.manipulability, full.manipulability)
    assert rmap.meta["pruned"] and rmap.meta["requests_saved"] > 0
    assert rmap.meta["requests"] + rmap.meta["requests_saved"] == full.meta["requests"]
    assert full.meta["requests_saved"] == 0


@pytest.mark.parametrize("prune", [True, False])
def test_an_interrupted_run_resumes_without_recomputing_and_equals_an_uninterrupted_one(
    prune, tmp_path, monkeypatch
):
    import armkit.workspace.reachability as backends  # where reachability_map looks it up

    settings = dict(resolution=0.3, n_orientations=8, n_spins=2, progress=False, prune=prune)
    whole = reachability_map(PUMA, **settings)
    real = backends.reach_chunk
    solved = []

    def interrupted(init, jobs):
        if len(solved) >= 2:
            raise KeyboardInterrupt  # the user stops the run after two chunks
        solved.append(len(jobs))
        return real(init, jobs)

    path = tmp_path / "map.h5"
    monkeypatch.setattr(backends, "reach_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reachability_map(PUMA, path=path, chunk_size=100, **settings)
    first = sum(solved)
    assert first > 0

    def counted(init, jobs):
        solved.append(len(jobs))
        return real(init, jobs)

    monkeypatch.setattr(backends, "reach_chunk", counted)
    resumed = reachability_map(PUMA, path=path, chunk_size=100, **settings)
    np.testing.assert_array_equal(resumed.index, whole.index)
    np.testing.assert_array_equal(resumed.manipulability, whole.manipulability)
    assert sum(solved) - first < whole.meta["requests"]  # the finished part was not redone
    solved.clear()
    again = reachability_map(PUMA, path=path, **settings)  # finished: nothing to solve
    assert not solved and np.array_equal(again.index, whole.index)
    np.testing.assert_array_equal(ReachabilityMap.load(path).index, whole.index)


def test_base_placement_finds_a_base_that_reaches_every_task(rmap):
    from armkit import SE3
    from armkit.workspace import base_placement

    true_base = SE3.Trans(1.2, -0.4, 0.0) @ SE3.Rz(0.7)
    rng = np.random.default_rng(4)
    tasks = []
    while len(tasks) < 4:  # task poses the arm reaches from true_base, in its middle region
        q = PUMA.random_q(rng)
        T = PUMA.fk(q)
        if 0.2 < np.linalg.norm(T.translation) < 0.6:
            tasks.append(true_base @ T)
    best = base_placement(PUMA, tasks, rmap=rmap, n_candidates=10)
    assert best and best[0].reached == len(tasks)
    assert [c.reached for c in best] == sorted((c.reached for c in best), reverse=True)
    inv = best[0].base.inverse()
    assert all(PUMA.ik(inv @ T).success for T in tasks)  # checked again, independently
    assert abs(best[0].base.translation[2]) < 1e-12  # on the floor
    with pytest.raises(InvalidInput):
        base_placement(PUMA, [], rmap=rmap)
