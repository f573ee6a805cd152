"""The kernel of docs/design/native.md three ways: call cost, loop speed, argument checks.

Run: bash benchmarks/bindings/build.sh   (builds the modules, then runs this in the output dir)

overlaps(centres (n, 3), radii (n,), pairs (p, 2) int32): the pairs closer than their radii,
as the C API with the buffer protocol (capi.c), Cython typed memoryviews (cy_pure.py,
compiled), nanobind (nb.cpp), vectorised NumPy, and cy_pure.py run as plain Python.
"""

import time

import capi  # the modules build.sh puts beside this script's copy
import cy_pure
import cyk
import nbk
import numpy as np


def np_overlaps(C, R, P):
    d = C[P[:, 0]] - C[P[:, 1]]
    s = R[P[:, 0]] + R[P[:, 1]]
    return int(np.count_nonzero(np.einsum("ij,ij->i", d, d) < s * s))


rng = np.random.default_rng(0)
C = rng.uniform(-1, 1, (100, 3))
R = rng.uniform(0.05, 0.2, 100)


def pairs(n):
    return np.ascontiguousarray(rng.integers(0, 100, (n, 2)).astype(np.int32))


IMPL = {
    "C API": capi.overlaps,
    "Cython": cyk.overlaps,
    "nanobind": nbk.overlaps_strict,
    "NumPy": np_overlaps,
    "Cython pure mode as Python": cy_pure.overlaps,
}

for n, reps in ((1, 20000), (1000, 2000), (100000, 20)):
    P = pairs(n)
    ref = np_overlaps(C, R, P)
    best = dict.fromkeys(IMPL, 1e9)
    for _ in range(5):
        for k, f in IMPL.items():
            r = reps if "pure" not in k or n == 1 else max(1, reps // 200)
            t = time.perf_counter()
            for _ in range(r):
                out = f(C, R, P)
            best[k] = min(best[k], (time.perf_counter() - t) / r)
            assert out == ref, (k, out, ref)
    print(f"pairs={n}: " + ", ".join(f"{k} {v * 1e6:.2f} us" for k, v in best.items()))

BAD = {
    "float32 centres": C.astype(np.float32),
    "(n, 2) centres": C[:, :2].copy(),
    "F-order centres": np.asfortranarray(C),
}
for k in ("C API", "Cython", "nanobind"):
    for what, bad in BAD.items():
        try:
            IMPL[k](bad, R, pairs(3))
            print(f"{k}, {what}: accepted")
        except Exception as e:
            print(f"{k}, {what}: {type(e).__name__}")
