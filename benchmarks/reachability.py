"""Reachability at scale: batch IK throughput on every back end, then maps (issue 15, item 5).

Run: python benchmarks/reachability.py [N] [--no-maps | --maps-only]   (default N: 20000)

Protocol (fixed; printed with the results):
  * Robots: the UR5 from its DH table ("ur5_dh", closed form) and the Panda ("panda", from
    example-robot-data, numerical IK).
  * Throughput: N targets from the FK of uniform random configurations (default_rng(0)),
    rng=1, default IK options, solved by robot.ik_batch on: serial (this process); a
    process pool of 1 and of 2 workers; Dask LocalClusters of 1 and of 2 worker processes
    (one thread each), with Dask's default settings and with armkit's QUIET_WORKERS (the
    settings of the clusters armkit makes: no statistical profiler, 2 s ticks and monitors). One cluster at a time: each is made,
    warmed, timed and closed before the next (idle clusters' event loops took CPU from the
    runs being timed). Chunks of N / 8 targets. Before its timed run each Dask client solves 200 targets in 8 chunks, so that
    its workers have built the robot (once per worker); a process pool is started by each
    call, so its start-up (spawning, importing armkit) is in its figure. Figures: requests
    per second (wall time of the whole call), the scaling from 1 to 2 workers, and the Dask
    overhead per chunk (the wall time of 64 empty chunks on the 2-worker cluster / 64).
  * Maps: reachability_map(robot, resolution, n_orientations=50, n_spins=1, prune=True) with
    the default extent (the arm's reach plus a voxel), on a 2-worker quiet Dask cluster and, for
    the UR5 at 10 cm, also serially. Wall time of the whole call, the requests solved and
    those the flood fill saved. Every map is computed whole: nothing is extrapolated.
Targets (issue 15): >= 1.8x from 1 to 2 workers; the 5 cm UR5 map in under 30 minutes.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def _empty(init, chunk):
    return list(chunk)


def _cluster(k, quiet=False):
    """A LocalCluster of k workers (with armkit's QUIET_WORKERS settings if ``quiet``)."""
    import dask
    import distributed

    from armkit.workspace.backends import QUIET_WORKERS

    with dask.config.set(QUIET_WORKERS if quiet else {}):
        cluster = distributed.LocalCluster(
            n_workers=k, threads_per_worker=1, processes=True, dashboard_address=None
        )
    return cluster, distributed.Client(cluster, set_as_default=False)


def throughput(robot, n):
    """Requests per second of robot.ik_batch on each back end (printed, and returned).

    One Dask cluster at a time: each is made, warmed, timed and closed before the next,
    so that no idle cluster's event loops take CPU from the run being timed.
    """
    rng = np.random.default_rng(0)
    T = [robot.fk(robot.random_q(rng)) for _ in range(n)]
    size = max(1, n // 8)
    robot.ik_batch(T[:50], rng=1)  # warm-up (restart bank)
    runs = {"serial": ({"backend": "serial"}, None)}
    for k in (1, 2):
        runs[f"processes, {k} worker(s)"] = ({"backend": "processes", "workers": k}, None)
        runs[f"dask, {k} worker(s)"] = ({"backend": "dask"}, (k, False))
    for k in (1, 2):
        runs[f"dask quiet, {k} worker(s)"] = ({"backend": "dask"}, (k, True))
    rate = {}
    for label, (kw, cluster) in runs.items():
        if kw["backend"] != "serial":
            kw["chunk_size"] = size
        made = None
        if cluster is not None:  # the workers build the robot once, before timing
            made = _cluster(*cluster)
            kw["client"] = made[1]
            robot.ik_batch(T[:200], rng=1, **{**kw, "chunk_size": 25})
        t0 = time.perf_counter()
        robot.ik_batch(T, rng=1, **kw)
        rate[label] = n / (time.perf_counter() - t0)
        if made is not None:
            made[1].close()
            made[0].close()
        print(
            f"{robot.name:8s} {label:28s} {rate[label]:11.0f} {rate[label] / rate['serial']:9.2f}x"
        )
    for kind in ("processes", "dask", "dask quiet"):
        s = rate[f"{kind}, 2 worker(s)"] / rate[f"{kind}, 1 worker(s)"]
        print(f"{robot.name:8s} {kind}: 1 -> 2 workers {s:.2f}x (target >= 1.8)")
    print(
        f"{robot.name:8s} quiet vs default Dask workers, 1 worker: "
        f"{rate['dask quiet, 1 worker(s)'] / rate['dask, 1 worker(s)']:.2f}x"
    )
    return rate


def one_map(robot, resolution, **kw):
    from armkit.workspace import reachability_map

    t0 = time.perf_counter()
    m = reachability_map(robot, resolution=resolution, n_orientations=50, progress=False, **kw)
    wall = time.perf_counter() - t0
    how = kw.get("backend", "serial") + (", 2 workers" if kw.get("backend") == "dask" else "")
    req, saved = m.meta["requests"], m.meta["requests_saved"]
    print(
        f"{robot.name:8s} {100 * resolution:4.0f} cm  {how:16s} {m.shape[0]:3d}^3 voxels "
        f"{req + saved:>10,d} {saved:>10,d} {req / wall:8.0f} {wall:9.1f} s"
    )
    return m, wall


def main(n: int) -> None:
    from armkit import Robot
    from armkit.workspace.backends import run_chunks

    print(__doc__.split("Protocol", 1)[1].split("Targets")[0].rstrip())
    robots = {name: Robot.load(name) for name in ("ur5_dh", "panda")}
    print(f"\n{'robot':8s} {'backend':28s} {'requests/s':>11s} {'vs serial':>10s}")
    for robot in robots.values() if "--maps-only" not in sys.argv else ():
        throughput(robot, n)
    cluster, client = _cluster(2, quiet=True)
    try:
        t0 = time.perf_counter()
        run_chunks(_empty, list(range(64)), {}, backend="dask", client=client, size=1)
        print(f"dask overhead per chunk: {(time.perf_counter() - t0) / 64 * 1e3:.2f} ms")
        if "--no-maps" in sys.argv:
            return
        print(
            f"\n{'robot':8s} {'map':7s}  {'backend':16s} {'box':12s} {'requests':>10s} "
            f"{'saved':>10s} {'solved/s':>8s} {'wall':>11s}"
        )
        dask2 = {"backend": "dask", "client": client}
        _, serial = one_map(robots["ur5_dh"], 0.10)
        _, on_dask = one_map(robots["ur5_dh"], 0.10, **dask2)
        print(f"ur5_dh 10 cm: dask (2 workers) vs serial {serial / on_dask:.2f}x")
        _, wall = one_map(robots["ur5_dh"], 0.05, **dask2)
        print(f"ur5_dh 5 cm map: {wall / 60:.1f} min (target < 30 min)")
        one_map(robots["panda"], 0.10, **dask2)
        one_map(robots["panda"], 0.05, **dask2)
    finally:
        client.close()
        cluster.close()


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(int(args[0]) if args else 20000)
