"""Batch IK throughput on the serial, process and Dask back ends (issue 15, item 5, first part).

Run: python benchmarks/backends.py [N]          (default: 4000 targets per robot)

Protocol (fixed; printed with the results):
  * Robots: the UR5 from its DH table ("ur5_dh", closed form first) and the Panda
    ("panda", numerical); N targets from the FK of uniform random configurations
    (default_rng(0)), rng=1, default IK options.
  * Back ends, in one run: serial (this process); processes with 1 and 2 workers; Dask on a
    LocalCluster of 1 and of 2 worker processes (one thread each), created before timing.
    Chunks of N / 8 targets. Before its timed run each Dask client solves 200 targets in 8
    chunks, so that its workers have built the robot (once per worker); a process pool is
    started by each call, so its start-up (spawning, importing armkit) is in its figure.
  * Figures: IK requests per second (wall time of the whole ik_batch call), the scaling from
    1 to 2 workers, and the Dask overhead per chunk: the wall time of 64 empty chunks
    (returning at once) divided by 64.
Target (issue 15): >= 1.8x from 1 to 2 workers.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def _empty(init, chunk):
    return list(chunk)


def main(n: int) -> None:
    import distributed

    from armkit import Robot
    from armkit.workspace.backends import run_chunks

    print(__doc__.split("Protocol", 1)[1].split("Target")[0].rstrip())
    clusters = {
        k: distributed.LocalCluster(
            n_workers=k, threads_per_worker=1, processes=True, dashboard_address=None
        )
        for k in (1, 2)
    }
    clients = {k: distributed.Client(c, set_as_default=False) for k, c in clusters.items()}
    print(f"\n{'robot':8s} {'backend':22s} {'requests/s':>11s} {'vs serial':>10s}")
    try:
        for name in ("ur5_dh", "panda"):
            robot = Robot.load(name)
            rng = np.random.default_rng(0)
            T = [robot.fk(robot.random_q(rng)) for _ in range(n)]
            size = max(1, n // 8)
            robot.ik_batch(T[:50], rng=1)  # warm-up (restart bank)
            runs = {"serial": {"backend": "serial"}}
            for k in (1, 2):
                runs[f"processes, {k} worker(s)"] = {
                    "backend": "processes",
                    "workers": k,
                    "chunk_size": size,
                }
                runs[f"dask, {k} worker(s)"] = {
                    "backend": "dask",
                    "client": clients[k],
                    "chunk_size": size,
                }
            rate = {}
            for label, kw in runs.items():
                if kw["backend"] == "dask":  # the workers build the robot once
                    robot.ik_batch(T[:200], rng=1, **{**kw, "chunk_size": 25})
                t0 = time.perf_counter()
                robot.ik_batch(T, rng=1, **kw)
                rate[label] = n / (time.perf_counter() - t0)
                print(
                    f"{name:8s} {label:22s} {rate[label]:11.0f} {rate[label] / rate['serial']:9.2f}x"
                )
            for kind in ("processes", "dask"):
                s = rate[f"{kind}, 2 worker(s)"] / rate[f"{kind}, 1 worker(s)"]
                print(f"{name:8s} {kind}: 1 -> 2 workers {s:.2f}x (target >= 1.8)")
        t0 = time.perf_counter()
        run_chunks(_empty, list(range(64)), {}, backend="dask", client=clients[2], size=1)
        print(f"dask overhead per chunk: {(time.perf_counter() - t0) / 64 * 1e3:.2f} ms")
    finally:
        for c in clients.values():
            c.close()
        for c in clusters.values():
            c.close()


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 4000)
