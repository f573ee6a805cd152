"""Wall time of ``import armkit`` in a fresh interpreter, beside ``import numpy`` (its floor).

Run: python benchmarks/import_time.py [repeats]
Each figure is the median over fresh subprocesses; the interpreter start-up itself
(``python -c pass``) is measured too and subtracted in the last column.
"""

import statistics
import subprocess
import sys
import time

HEAVY = ("pinocchio", "meshcat", "ruckig", "matplotlib", "qpsolvers", "scipy", "yourdfpy")


def timed(code: str, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    base = timed("pass", repeats)
    rows = [
        ("python -c pass", base),
        ("import numpy", timed("import numpy", repeats)),
        ("import armkit", timed("import armkit", repeats)),
    ]
    print(f"median of {repeats} fresh interpreters, {sys.version.split()[0]}")
    print(f"{'command':<18}{'wall [ms]':>12}{'minus start-up [ms]':>22}")
    for name, t in rows:
        print(f"{name:<18}{1e3 * t:>12.1f}{1e3 * (t - base):>22.1f}")
    ratio = (rows[2][1] - base) / (rows[1][1] - base)
    print(f"armkit / numpy import (start-up subtracted): {ratio:.2f}x")
    code = f"import sys, armkit; print([m for m in {HEAVY!r} if m in sys.modules])"
    cmd = [sys.executable, "-c", code]
    loaded = subprocess.run(cmd, capture_output=True, text=True, check=True)
    print(f"heavy modules loaded by import armkit: {loaded.stdout.strip()}")


if __name__ == "__main__":
    main()
