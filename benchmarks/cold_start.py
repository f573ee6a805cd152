"""Cold start: what a notebook cell or a one-shot command waits for on its first call.

Run: python benchmarks/cold_start.py [repeats]

Every figure is the median over ``repeats`` (default 5) fresh subprocesses:
- ``import armkit`` + ``Robot.load`` of a bundled DH robot, wall time of the whole process;
- the first ``robot.ik`` on a freshly loaded robot (Panda, UR5, Puma560), timed inside the
  process around that one call (the target is the FK of a configuration drawn by Python's
  ``random`` with a seed, q0 the robot's neutral configuration; the script checks that the call
  did not import ``numpy.random``, which NumPy 2 loads on first use in 20 ms);
- ``armkit ik puma560 --xyz 0.4 0.1 0.3``, wall time of the command.
Beside them, in the same run: the interpreter alone, ``import numpy`` and ``import pinocchio``
(the floor under any Pinocchio-based load), and the second ``robot.ik`` in the same process.
Targets (issue 12): load <= 0.2 s, first ik <= 10 ms, the command <= 0.4 s.

The subprocesses run as on a user's machine: with Python's bytecode cache (a session that sets
PYTHONDONTWRITEBYTECODE would otherwise compile every module from source on each start), after
one warm-up run that writes it.
"""

import os
import shutil
import statistics
import subprocess
import sys
import time

FIRST_IK = """
import random, sys, time
from armkit import Robot
r = Robot.load({name!r})
gen = random.Random({seed})  # not numpy.random: its import (20 ms) is not armkit's to pay
lo, hi = r.qlim
T, T2 = (r.fk([gen.uniform(a, b) for a, b in zip(lo, hi)]) for _ in range(2))
t0 = time.perf_counter(); res = r.ik(T, r.neutral()); t1 = time.perf_counter()
res2 = r.ik(T2, r.neutral()); t2 = time.perf_counter()
assert res.success and res2.success, (res, res2)
assert "numpy.random" not in sys.modules, "robot.ik imported numpy.random"
print(t1 - t0, t2 - t1)
"""


ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run(cmd: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, check=True, capture_output=True, env=ENV, text=True)


def wall(cmd: list[str], repeats: int) -> float:
    run(cmd)  # warm-up: writes the bytecode cache
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run(cmd)
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def first_ik(name: str, repeats: int) -> tuple[float, float]:
    first, second = [], []
    run([sys.executable, "-c", FIRST_IK.format(name=name, seed=99)])  # warm-up
    for seed in range(repeats):
        code = FIRST_IK.format(name=name, seed=seed)
        out = run([sys.executable, "-c", code])
        a, b = (float(x) for x in out.stdout.split())
        first.append(a)
        second.append(b)
    return statistics.median(first), statistics.median(second)


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    py = sys.executable
    print(f"median of {repeats} fresh processes, Python {sys.version.split()[0]}")
    print(f"{'what':<46}{'wall':>12}{'target':>10}")
    rows = [
        ("python -c pass", wall([py, "-c", "pass"], repeats), None),
        ("import numpy", wall([py, "-c", "import numpy"], repeats), None),
        ("import pinocchio", wall([py, "-c", "import pinocchio"], repeats), None),
        (
            "import armkit + Robot.load('puma560')",
            wall([py, "-c", "import armkit; armkit.Robot.load('puma560')"], repeats),
            0.2,
        ),
        (
            "import armkit + Robot.load('ur5_dh')",
            wall([py, "-c", "import armkit; armkit.Robot.load('ur5_dh')"], repeats),
            0.2,
        ),
    ]
    for name, t, target in rows:
        tgt = f"{target:.3g} s" if target else ""
        print(f"{name:<46}{t:>10.3f} s{tgt:>10}")
    for robot in ("panda", "ur5", "puma560"):
        a, b = first_ik(robot, repeats)
        print(f"{'first robot.ik, ' + robot:<46}{1e3 * a:>9.2f} ms{'10 ms':>10}")
        print(f"{'  second robot.ik, same process':<46}{1e3 * b:>9.2f} ms")
    exe = shutil.which("armkit") or "armkit"
    t = wall([exe, "ik", "puma560", "--xyz", "0.4", "0.1", "0.3"], repeats)
    print(f"{'armkit ik puma560 --xyz 0.4 0.1 0.3':<46}{t:>10.3f} s{'0.4 s':>10}")


if __name__ == "__main__":
    main()
