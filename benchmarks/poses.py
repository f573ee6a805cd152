"""Pose types beside Pinocchio: time per call of SE3.from_matrix, log, @ point, inverse.

Run: python benchmarks/poses.py [repeats]

Each row is the best of ``repeats`` (default 7) timeit runs of 20 000 calls on the same random
transform, armkit's call beside the Pinocchio call that does the same work, in one process.
armkit's ``from_matrix`` validates (orthonormality and determinant within 1e-9, bottom row,
finiteness); ``pinocchio.SE3(M)`` does not. Targets (issue 12): each armkit call <= 3 µs.
"""

import sys
import timeit

import numpy as np
import pinocchio as pin

from armkit import SE3

N = 20_000


def per_call(fn, repeats):
    return min(timeit.repeat(fn, number=N, repeat=repeats)) / N * 1e6


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    rng = np.random.default_rng(0)
    T = SE3.sample_uniform(rng)
    M = T.as_matrix()
    p = rng.normal(size=3)
    Mp = pin.SE3(M)
    rows = [
        ("SE3.from_matrix(M)", lambda: SE3.from_matrix(M), "pinocchio.SE3(M)", lambda: pin.SE3(M)),
        ("T.log()", T.log, "pinocchio.log6(M).vector", lambda: pin.log6(Mp).vector),
        ("T @ p", lambda: T @ p, "M.act(p)", lambda: Mp.act(p)),
        ("T.inverse()", T.inverse, "M.inverse()", Mp.inverse),
        ("T @ T", lambda: T @ T, "M * M", lambda: Mp * Mp),
    ]
    print(f"best of {repeats} x {N} calls, µs per call; target: armkit <= 3 µs")
    print(f"{'armkit':<22}{'µs':>8}   {'pinocchio':<26}{'µs':>8}{'ratio':>8}")
    for name, fn, pname, pfn in rows:
        a, b = per_call(fn, repeats), per_call(pfn, repeats)
        print(f"{name:<22}{a:>8.2f}   {pname:<26}{b:>8.2f}{a / b:>8.1f}")


if __name__ == "__main__":
    main()
