"""The same kernel in Cython's pure-Python mode: compiled by cythonize, or run as Python."""

import cython


@cython.boundscheck(False)
@cython.wraparound(False)
def overlaps(C: cython.double[:, ::1], R: cython.double[::1], P: cython.int[:, ::1]) -> cython.long:
    hits: cython.long = 0
    k: cython.Py_ssize_t
    i: cython.int
    j: cython.int
    dx: cython.double
    dy: cython.double
    dz: cython.double
    s: cython.double
    with cython.nogil:
        for k in range(P.shape[0]):
            i = P[k, 0]
            j = P[k, 1]
            dx = C[i, 0] - C[j, 0]
            dy = C[i, 1] - C[j, 1]
            dz = C[i, 2] - C[j, 2]
            s = R[i] + R[j]
            hits += dx * dx + dy * dy + dz * dz < s * s
    return hits
