"""Map and checkpoint files that cannot mix maps, tear, or be shared by mistake (issue 24).

Each test sets up the situation a user or the machine would create (a copy of a robot with
other limits resuming on the original's file, a kill during a write, a damaged file, a full
disk, two processes on one path, a hostile file) and checks the answer: an ArmkitError that
says what to do, or the map the uninterrupted run gives.
"""

import dataclasses
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import h5py
import numpy as np
import pytest

from armkit import ArmkitError, Robot, StorageError
from armkit.models.dh import DHRobot
from armkit.models.library import puma560
from armkit.workspace import ReachabilityMap, reachability_map, store

SETTINGS = dict(resolution=0.3, n_orientations=8, n_spins=2, progress=False)


def unnamed_puma(wrist=None):
    """The Puma560's table under DHRobot's default name, its wrist limits optionally narrowed."""
    links = list(puma560().links)
    if wrist is not None:
        links[3:] = [dataclasses.replace(link, qlim=(-wrist, wrist)) for link in links[3:]]
    return Robot.from_dh(DHRobot(links))


@pytest.fixture(scope="module")
def reference():
    return reachability_map(unnamed_puma(), **SETTINGS)


def test_a_copy_with_other_limits_is_refused_not_mixed_in(tmp_path, reference):
    path = tmp_path / "map.h5"
    original = reachability_map(unnamed_puma(), path=path, **SETTINGS)
    np.testing.assert_array_equal(original.index, reference.index)
    narrow = unnamed_puma(wrist=0.3)
    assert narrow.name == unnamed_puma().name == "dh_robot"
    with pytest.raises(StorageError, match="joint limits") as e:
        reachability_map(narrow, path=path, **SETTINGS)
    assert "overwrite=True" in str(e.value)
    fresh = reachability_map(narrow, path=path, overwrite=True, **SETTINGS)
    alone = reachability_map(narrow, **SETTINGS)
    np.testing.assert_array_equal(fresh.index, alone.index)
    assert (fresh.index > 0).sum() < (original.index > 0).sum()  # the copy reaches less


@pytest.mark.parametrize(
    ("change", "part"),
    [
        ({"ik_options": {"max_restarts": 2}}, "IK options"),
        ({"rng": 1}, "map settings"),
        ({"n_spins": 3}, "map settings"),
    ],
)
def test_every_part_of_the_fingerprint_is_named(tmp_path, change, part):
    path = tmp_path / "map.h5"
    robot = Robot.load("puma560")
    reachability_map(robot, path=path, **SETTINGS)
    with pytest.raises(StorageError, match=part):
        reachability_map(robot, path=path, **{**SETTINGS, **change})


def test_another_tool_frame_is_named(tmp_path):
    path = tmp_path / "map.h5"
    reachability_map(Robot.load("puma560"), path=path, **SETTINGS)
    with pytest.raises(StorageError, match="tool frame"):
        reachability_map(Robot.load("puma560", tool_frame="link6"), path=path, **SETTINGS)


def _child(script, *args, env=None):
    return subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script), *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, **(env or {})},
    )


STALL_AT = """
    import os, sys, time
    from pathlib import Path
    import armkit.workspace.reachability as R
    import armkit.workspace.store as S
    where = sys.argv[2]
    final = [False]
    real_finished = R._finished
    def finished(*a, **k):
        final[0] = True
        return real_finished(*a, **k)
    R._finished = finished
    def stall():
        print("STALLED", flush=True)
        time.sleep(120)
    if where == "fsync":  # the final file written to its temporary name, not yet moved
        real_fsync = os.fsync
        def fsync(fd):
            if final[0]:
                stall()
            return real_fsync(fd)
        S.os.fsync = fsync
    else:  # half-way through writing the final file's arrays
        import h5py
        real_create = h5py.Group.create_dataset
        def create(self, name, *a, **k):
            if final[0] and name == "manipulability":
                stall()
            return real_create(self, name, *a, **k)
        h5py.Group.create_dataset = create
    from armkit import Robot
    from armkit.models.dh import DHRobot
    from armkit.models.library import puma560
    R.reachability_map(Robot.from_dh(DHRobot(list(puma560().links))), path=Path(sys.argv[1]),
                       resolution=0.3, n_orientations=8, n_spins=2, progress=False)
"""


@pytest.mark.parametrize("where", ["fsync", "arrays"])
def test_a_kill_during_the_final_save_leaves_the_last_checkpoint(tmp_path, reference, where):
    path = tmp_path / "map.h5"
    child = _child(STALL_AT, path, where)
    line = child.stdout.readline()
    assert line.strip() == b"STALLED", child.stderr.read().decode()
    child.send_signal(signal.SIGKILL)
    child.wait()
    arrays, attrs = store.read(path, ("ok", "best", "done"))  # complete and checksummed
    assert "centers" not in arrays  # the old file: the checkpoint, not a torn map
    resumed = reachability_map(unnamed_puma(), path=path, **SETTINGS)
    np.testing.assert_array_equal(resumed.index, reference.index)
    np.testing.assert_array_equal(resumed.manipulability, reference.manipulability)
    np.testing.assert_array_equal(ReachabilityMap.load(path).index, reference.index)


def _damaged(path, how):
    data = bytearray(path.read_bytes())
    if how == "truncated":
        del data[len(data) // 2 :]
    else:  # bytes flipped inside the stored (compressed) index array
        with h5py.File(path, "r") as f:
            chunk = f["index"].id.get_chunk_info(0)
        k, n = chunk.byte_offset, min(chunk.size, 64)
        data[k : k + n] = bytes(b ^ 0xFF for b in data[k : k + n])
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("how", ["truncated", "flipped"])
def test_a_damaged_file_is_named_with_what_to_do(tmp_path, how):
    path = tmp_path / "map.h5"
    robot = Robot.load("puma560")
    reachability_map(robot, path=path, **SETTINGS)
    _damaged(path, how)
    with pytest.raises(StorageError, match="delete it"):
        ReachabilityMap.load(path)
    with pytest.raises(StorageError, match="delete it"):
        reachability_map(robot, path=path, **SETTINGS)
    fresh = reachability_map(robot, path=path, overwrite=True, **SETTINGS)
    np.testing.assert_array_equal(ReachabilityMap.load(path).index, fresh.index)


def test_a_foreign_file_is_not_overwritten(tmp_path):
    path = tmp_path / "notes.h5"
    with h5py.File(path, "w") as f:
        f["mine"] = np.arange(10)
    with pytest.raises(StorageError):
        reachability_map(Robot.load("puma560"), path=path, **SETTINGS)
    with h5py.File(path, "r") as f:
        np.testing.assert_array_equal(f["mine"], np.arange(10))


def test_an_unwritable_path_is_refused_before_any_solve(tmp_path, monkeypatch):
    import armkit.workspace.backends as backends

    solved = []
    monkeypatch.setattr(backends, "reach_chunk", lambda init, jobs: solved.append(jobs))
    with pytest.raises(StorageError, match="directory"):
        reachability_map(Robot.load("puma560"), path=tmp_path / "no" / "map.h5", **SETTINGS)
    assert not solved


FULL_DISK = """
    import resource, signal, sys
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # writes past the limit fail with EFBIG
    from armkit import Robot, StorageError
    import armkit.workspace.backends as backends
    from armkit.workspace import reachability_map
    robot = Robot.load("puma560")
    solved = []
    backends.reach_chunk = lambda init, jobs: solved.append(jobs)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))  # a disk with 2 kB left
    try:
        reachability_map(robot, path=sys.argv[1], resolution=0.3, n_orientations=8,
                         progress=False)
    except StorageError as e:
        print("StorageError", len(solved), e)
"""


@pytest.mark.skipif(not hasattr(signal, "SIGXFSZ"), reason="POSIX file-size limit")
def test_a_full_disk_is_an_armkit_error_before_any_solve(tmp_path):
    child = _child(FULL_DISK, tmp_path / "map.h5")
    out, err = child.communicate(timeout=120)
    assert out.startswith(b"StorageError 0 "), out + err
    assert b"free space" in out


SLOW_RUN = """
    import sys, time
    import armkit.workspace.backends as backends
    from armkit import Robot
    from armkit.workspace import reachability_map
    real = backends.reach_chunk
    calls = [0]
    def slow(init, jobs):  # the first chunks slow: the run holds its lock a second or more
        calls[0] += 1
        if calls[0] <= 10:
            time.sleep(0.1)
        return real(init, jobs)
    backends.reach_chunk = slow
    robot = Robot.load("puma560")
    print("START", flush=True)
    reachability_map(robot, path=sys.argv[1], resolution=0.3, n_orientations=8, n_spins=2,
                     progress=False, chunk_size=16)
    print("DONE", flush=True)
"""


def test_a_second_process_on_the_same_path_is_refused_and_the_first_finishes(tmp_path):
    path = tmp_path / "map.h5"
    first = _child(SLOW_RUN, path, env={"HDF5_USE_FILE_LOCKING": "FALSE"})
    assert first.stdout.readline().strip() == b"START"
    lock = path.with_name("map.h5.lock")
    end = time.monotonic() + 60
    while not (lock.exists() and lock.read_text().strip()) and time.monotonic() < end:
        time.sleep(0.02)
    with pytest.raises(StorageError, match="another process"):
        reachability_map(Robot.load("puma560"), path=path, **SETTINGS)
    out, err = first.communicate(timeout=300)
    assert first.returncode == 0 and out.strip() == b"DONE", err.decode()
    alone = reachability_map(Robot.load("puma560"), **SETTINGS)
    np.testing.assert_array_equal(ReachabilityMap.load(path).index, alone.index)


def _write_map(path, **changes):
    """A map file with a valid checksum whose contents are ``changes`` away from sound."""
    n = 2
    arrays = {
        "centers": np.zeros((n**3, 3)),
        "index": np.zeros(n**3),
        "manipulability": np.zeros(n**3),
        "rotations": np.eye(3)[None],
    }
    attrs = {"resolution": 0.5, "extent": 0.5}
    for k, v in changes.items():
        (arrays if isinstance(v, np.ndarray) else attrs)[k] = v
    store.write(path, arrays, attrs)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"resolution": 0.0}, "finite and > 0"),
        ({"resolution": -0.5}, "finite and > 0"),
        ({"extent": math.inf}, "finite and > 0"),
        ({"extent": 1e6}, "voxels a side"),
        ({"index": np.full(8, 150.0)}, r"\[0, 100\]"),
        ({"index": np.full(8, np.nan)}, r"\[0, 100\]"),
        ({"index": np.zeros(9)}, "shape"),
        ({"rotations": np.zeros((2, 3))}, "rotations"),
    ],
)
def test_load_checks_what_it_reads(tmp_path, changes, message):
    path = tmp_path / "map.h5"
    _write_map(path, **changes)
    with pytest.raises(StorageError, match=message):
        ReachabilityMap.load(path)


def test_a_small_file_declaring_a_huge_array_is_refused_fast(tmp_path):
    path = tmp_path / "bomb.h5"
    with h5py.File(path, "w") as f:  # 22 GiB declared, nothing stored
        f.create_dataset("index", shape=(3 * 10**9,), dtype="f8", chunks=(10**6,))
        for name in ("centers", "manipulability", "rotations"):
            f.create_dataset(name, shape=(3 * 10**9,), dtype="f8", chunks=(10**6,))
    assert path.stat().st_size < 10_000
    t0 = time.perf_counter()
    with pytest.raises(StorageError, match="declares"):
        ReachabilityMap.load(path)
    assert time.perf_counter() - t0 < 1.0


def test_storage_errors_are_armkit_errors():
    assert issubclass(StorageError, ArmkitError)
