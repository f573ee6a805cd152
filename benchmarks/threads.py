"""Threads: throughput of one Robot shared by 1 and 2 threads (issue 24).

Run: python benchmarks/threads.py [N]        (default N = 20000 configurations)

Protocol (printed with the results):
  * One Robot (example-robot-data Panda, fingers locked, its SRDF) and one scene of eight
    boxes and cylinders around it; N configurations uniform within the limits
    (default_rng(0)), and N IK targets (FK of other uniform configurations, default_rng(1)).
  * in_collision_batch: the N configurations in batches of 1,000; with 2 threads each thread
    checks every other batch. ik: robot.ik(target, q0) from the middle of the joint ranges,
    with 2 threads each takes every other target.
  * Throughput = calls (configurations or IK solves) per second of wall time; the 2-thread
    figure is divided by the 1-thread one measured in the same process, best of 3 passes.
  * Each thread's answers are compared with the serial ones: any mismatch is reported.
    The machine has 2 cores; the GIL is released in the sphere kernel's batch loop only,
    so the mesh checks and IK (Python and Pinocchio calls) run one thread at a time.
"""

from __future__ import annotations

import sys
import threading
import time

import numpy as np

from armkit import SE3, Robot, Scene

PASSES = 3


def scene() -> Scene:
    s = Scene()
    s.add_box("table", (1.2, 1.6, 0.04), SE3.Trans(0.55, 0.0, 0.2))
    s.add_box("shelf", (0.3, 0.8, 0.02), SE3.Trans(0.6, 0.0, 0.7))
    s.add_box("wall", (0.04, 1.6, 1.2), SE3.Trans(-0.45, 0.0, 0.6))
    s.add_cylinder("post1", 0.04, 1.0, SE3.Trans(0.45, 0.55, 0.5))
    s.add_cylinder("post2", 0.04, 1.0, SE3.Trans(0.45, -0.55, 0.5))
    s.add_box("crate", (0.2, 0.2, 0.2), SE3.Trans(0.5, 0.3, 0.32))
    s.add_box("bin", (0.2, 0.3, 0.15), SE3.Trans(0.5, -0.3, 0.3))
    s.add_cylinder("can", 0.05, 0.15, SE3.Trans(0.7, 0.1, 0.3))
    return s


def run(parts: list, work, threads: int) -> tuple[float, list]:
    """Wall time of ``work`` over the parts split among ``threads``, and the answers."""
    answers: list = [None] * len(parts)

    def worker(t: int) -> None:
        for i in range(t, len(parts), threads):
            answers[i] = work(parts[i])

    t0 = time.perf_counter()
    ts = [threading.Thread(target=worker, args=(t,)) for t in range(threads)]
    for th in ts:
        th.start()
    for th in ts:
        th.join()
    return time.perf_counter() - t0, answers


def same(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    return a.success == b.success and np.array_equal(a.q, b.q)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    robot = Robot.load("panda")
    sc = scene()
    g = np.random.default_rng(0)
    Q = np.array([robot.random_q(g) for _ in range(n)])
    g = np.random.default_rng(1)
    targets = [SE3(T) for T in robot.fk_batch(np.array([robot.random_q(g) for _ in range(n)]))]
    q0 = 0.5 * (robot.qlim[0] + robot.qlim[1])
    cases = {
        "in_collision_batch": ([Q[k : k + 1000] for k in range(0, n, 1000)],
                               lambda B: robot.in_collision_batch(B, scene=sc), n),
        "ik": (targets[: n // 10], lambda T: robot.ik(T, q0, timeout=None), n // 10),
    }  # fmt: skip
    print(__doc__.split("Protocol")[0].strip())
    print(f"\nPanda, {n} configurations, best of {PASSES} passes; calls per second")
    print(f"{'call':20s} {'1 thread':>12s} {'2 threads':>12s} {'ratio':>7s} {'mismatches':>11s}")
    for name, (parts, work, count) in cases.items():
        run(parts[:4], work, 1)  # warm: the scene's structures, each thread's own on first use
        run(parts[:4], work, 2)
        best = {}
        bad = 0
        for threads in (1, 2):
            times = []
            for _ in range(PASSES):
                dt, answers = run(parts, work, threads)
                times.append(dt)
                if threads == 1:
                    reference = answers
                bad += sum(not same(a, b) for a, b in zip(answers, reference, strict=True))
            best[threads] = count / min(times)
        print(f"{name:20s} {best[1]:12.0f} {best[2]:12.0f} {best[2] / best[1]:7.2f} {bad:11d}")


if __name__ == "__main__":
    main()
