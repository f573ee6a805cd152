"""One robot.ik request, steady state and first call: for comparing two checkouts run alternately.

Run: python benchmarks/ik_request.py [robot]        (default: panda_mdh)

Steady state: 400 random targets solved from the neutral pose, best of 5 rounds (after 50
warm-up requests), in this process. First call: the median of 15 fresh processes of
benchmarks/cold_start.py's first-IK measurement on the Panda.
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import cold_start

from armkit import Robot


def steady(name: str) -> float:
    robot = Robot.load(name)
    rng = np.random.default_rng(0)
    targets = [robot.fk(robot.random_q(rng)) for _ in range(400)]
    q0 = robot.neutral()
    for T in targets[:50]:
        robot.ik(T, q0)
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        for T in targets:
            robot.ik(T, q0)
        best = min(best, (time.perf_counter() - t) / len(targets))
    return best


if __name__ == "__main__":
    name = sys.argv[1] if len(sys.argv) > 1 else "panda_mdh"
    print(f"{name}: {1e3 * steady(name):.3f} ms per request (best of 5 x 400)")
    first, second = cold_start.first_ik("panda", 15)
    print(f"first robot.ik, panda (cold_start): {1e3 * first:.2f} ms, second {1e3 * second:.2f} ms")
