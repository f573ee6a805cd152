"""Batch IK on the serial, process and Dask back ends: the same results, in order; failing
chunks retried once and then reported; the user's Dask client left open."""

import os

import numpy as np
import pytest

from armkit import InvalidInput, Robot, SolverError
from armkit.workspace.backends import run_chunks

distributed = pytest.importorskip("distributed")

PUMA = Robot.load("puma560")  # closed form first
ARM3 = Robot.load("planar3")  # numerical (with a closed form too, kept off below)


def targets(robot, n, seed):
    rng = np.random.default_rng(seed)
    return [robot.fk(robot.random_q(rng)) for _ in range(n)]


def qs(results):
    return np.array([r.q for r in results]), [r.success for r in results]


# timeout=None: a wall-clock budget is not a seed; on a loaded machine (the suite runs on every
# core) an iterated request can stop at its 50 ms budget in one back end and not in another.
@pytest.mark.parametrize(
    "robot, options", [(PUMA, {}), (ARM3, {"analytic": False, "timeout": None})]
)
def test_every_backend_gives_the_serial_results_in_order(client, robot, options):
    T = targets(robot, 300, 7)
    ref_q, ref_ok = qs(robot.ik_batch(T, rng=3, **options))
    for kw in (
        {"backend": "serial", "chunk_size": 64},
        {"backend": "processes", "workers": 2, "chunk_size": 64},
        {"backend": "dask", "client": client, "chunk_size": 64},
    ):
        q, ok = qs(robot.ik_batch(T, rng=3, **options, **kw))
        assert ok == ref_ok
        np.testing.assert_array_equal(q, ref_q)
    assert all(ref_ok)
    assert client.status == "running"  # the user's client is not closed


def _flaky(init, chunk):
    """Fails on its first try at the chunk holding 13, then works (a marker file counts)."""
    if 13 in chunk:
        marker = os.path.join(init["dir"], "tried")
        if not os.path.exists(marker):
            open(marker, "w").close()
            raise RuntimeError("transient")
    return [2 * x for x in chunk]


def _broken(init, chunk):
    if 13 in chunk:
        raise RuntimeError("always")
    return list(chunk)


@pytest.mark.parametrize("backend", ["serial", "processes", "dask"])
def test_a_failing_chunk_is_retried_once_then_reported_with_its_indices(backend, client, tmp_path):
    kw = {"client": client} if backend == "dask" else {}
    if backend != "serial":
        out = run_chunks(
            _flaky, list(range(40)), {"dir": str(tmp_path)}, backend=backend, size=8, **kw
        )
        assert out == [2 * x for x in range(40)]
    with pytest.raises(SolverError, match=r"requests 8\.\.15"):
        run_chunks(_broken, list(range(40)), {}, backend=backend, size=8, **kw)


def test_a_client_that_is_not_the_default_one_works():
    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    )
    other = distributed.Client(cluster, set_as_default=False)
    try:
        out = run_chunks(_slow, list(range(10)), {}, backend="dask", client=other, size=5)
        assert out == list(range(1, 11))
    finally:
        other.close()
        cluster.close()


def test_bad_backend_arguments():
    T = targets(PUMA, 3, 1)
    with pytest.raises(InvalidInput, match="backend"):
        PUMA.ik_batch(T, backend="threads")
    with pytest.raises(InvalidInput, match="chunk_size"):
        PUMA.ik_batch(T, backend="serial", chunk_size=0)
    with pytest.raises(InvalidInput, match="client"):
        PUMA.ik_batch(T, backend="serial", client=object())


def test_fk_batch_on_every_backend_equals_the_vectorised_one(client):
    Q = np.random.default_rng(5).uniform(-2, 2, size=(500, PUMA.nq))
    ref = PUMA.fk_batch(Q)
    for kw in (
        {"backend": "serial", "chunk_size": 128},
        {"backend": "processes", "workers": 2, "chunk_size": 128},
        {"client": client, "chunk_size": 128},
    ):
        np.testing.assert_array_equal(PUMA.fk_batch(Q, **kw), ref)


def test_without_a_client_a_local_cluster_is_made_and_closed(tmp_path):
    """In a fresh interpreter (no client around): the call makes its own LocalCluster and
    closes it, leaving no client behind."""
    import subprocess
    import sys

    script = tmp_path / "own_cluster.py"
    script.write_text(
        "import numpy as np, distributed\n"
        "from armkit import Robot\n"
        "if __name__ == '__main__':\n"
        "    r = Robot.load('puma560')\n"
        "    T = [r.fk(q) for q in np.random.default_rng(0).uniform(-1, 1, (50, 6))]\n"
        "    out = r.ik_batch(T, backend='dask', workers=2, chunk_size=10, rng=1)\n"
        "    assert [o.q.tolist() for o in out] == [o.q.tolist() for o in r.ik_batch(T, rng=1)]\n"
        "    try:\n"
        "        distributed.get_client()\n"
        "        print('client left open')\n"
        "    except ValueError:\n"
        "        print('closed')\n"
    )
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().endswith("closed")


def _slow(init, chunk):
    import time

    time.sleep(0.15)
    return [x + 1 for x in chunk]


def test_a_worker_killed_mid_run_loses_no_chunk(client):
    import signal
    import threading
    import time

    pids = list(client.run(os.getpid).values())

    def kill_one():
        time.sleep(0.5)
        os.kill(pids[0], signal.SIGKILL)

    killer = threading.Thread(target=kill_one)
    killer.start()
    out = run_chunks(_slow, list(range(200)), {}, backend="dask", client=client, size=5)
    killer.join()
    assert out == [x + 1 for x in range(200)]
    client.wait_for_workers(2, timeout=60)  # the nanny restarts it
    assert pids[0] not in client.run(os.getpid).values()  # it did die during the run


def test_workers_means_the_same_in_every_batch_call():
    """None: the back end's default; 0: this process; N: N worker processes."""
    from armkit._parallel import resolve_backend

    assert resolve_backend(None, None, None) == "serial"
    assert resolve_backend(None, None, 0) == "serial"
    assert resolve_backend(None, None, 3) == "processes"
    assert resolve_backend(None, object(), None) == "dask"
    assert resolve_backend("processes", None, None) == "processes"
    for bad in (-1, 1.5, True, "2", 1025):
        with pytest.raises(InvalidInput, match="workers must be None"):
            resolve_backend(None, None, bad)
    with pytest.raises(InvalidInput, match="workers=0 runs in this process"):
        resolve_backend("processes", None, 0)
    with pytest.raises(InvalidInput, match="not 'serial'"):
        resolve_backend("serial", None, 2)
    Q = np.zeros((3, ARM3.nq))
    np.testing.assert_array_equal(ARM3.fk_batch(Q, workers=0), ARM3.fk_batch(Q))
    with pytest.raises(InvalidInput, match="workers must be None"):
        ARM3.fk_batch(Q, workers=-1)
    with pytest.raises(InvalidInput, match="workers must be None"):
        ARM3.ik_batch([ARM3.fk(Q[0])], workers=-1)


def test_a_client_without_a_backend_name_runs_on_dask(client, monkeypatch):
    """client= alone means Dask for ik_batch as for fk_batch (not this process)."""
    import armkit.ik.path as path

    def here(*args, **kwargs):
        raise AssertionError("ik_batch ran in this process though a client was given")

    T = targets(ARM3, 20, 3)
    ref = ARM3.ik_batch(T, rng=4, analytic=False, timeout=None)
    monkeypatch.setattr(path, "ik_batch", here)
    out = ARM3.ik_batch(T, rng=4, analytic=False, timeout=None, client=client)
    np.testing.assert_array_equal(qs(out)[0], qs(ref)[0])
