/* The Cholesky solve of an IK step (armkit.ik.qp), in C.
 *
 * Optional (see hatch_build.py); without it armkit uses Eigen's LLT through eigenpy, which
 * comes with Pinocchio but costs 4-5 ms to import on a robot's first IK request. A damped
 * Gauss-Newton step solves H x = g with H = AᵀA + λD symmetric positive definite and n the
 * number of joints (at most 64 here): H = L Lᵀ by rows (Cholesky-Banachiewicz), then two
 * triangular solves. A pivot that is not positive (H not positive definite to round-off)
 * gives NaN for x, a step whose cost every caller rejects.
 *
 *   solve_into(H, g, out) -> bool    H (n, n), g (n,), out (n,) contiguous float64:
 *                                    out = H⁻¹ g (False, and out NaN, when H is not SPD)
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#include "../_buffer.h"

#define MAX_N 64

/* x = H⁻¹ g for SPD H (n x n); returns 0, or -1 (x all NaN) when a pivot is not positive. */
static int cholesky_solve(const double *H, const double *g, double *x, int n) {
    double L[MAX_N * MAX_N];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j <= i; j++) {
            double s = H[i * n + j];
            for (int k = 0; k < j; k++) s -= L[i * n + k] * L[j * n + k];
            if (i == j) {
                if (!(s > 0.0)) {
                    for (int r = 0; r < n; r++) x[r] = NAN;
                    return -1;
                }
                L[i * n + i] = sqrt(s);
            } else {
                L[i * n + j] = s / L[j * n + j];
            }
        }
    }
    for (int i = 0; i < n; i++) { /* L y = g */
        double s = g[i];
        for (int k = 0; k < i; k++) s -= L[i * n + k] * x[k];
        x[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) { /* Lᵀ x = y */
        double s = x[i];
        for (int k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
    return 0;
}

static PyObject *solve_into(PyObject *self, PyObject *args) {
    PyObject *ho, *go, *oo;
    if (!PyArg_ParseTuple(args, "OOO", &ho, &go, &oo)) return NULL;
    Py_buffer h, g, out;
    if (get_buffer(ho, &h, "d", 0, "H")) return NULL;
    if (get_buffer(go, &g, "d", 0, "g")) {
        PyBuffer_Release(&h);
        return NULL;
    }
    if (get_buffer(oo, &out, "d", 1, "out")) {
        PyBuffer_Release(&h);
        PyBuffer_Release(&g);
        return NULL;
    }
    Py_ssize_t n = g.len / 8;
    PyObject *result = NULL;
    if (n < 1 || n > MAX_N || h.len != n * n * 8 || out.len != n * 8) {
        PyErr_Format(PyExc_ValueError, "solve_into needs H (n, n), g (n,) and out (n,) with 1 <= n <= %d", MAX_N);
    } else {
        int ok = cholesky_solve(h.buf, g.buf, out.buf, (int)n) == 0;
        result = PyBool_FromLong(ok);
    }
    PyBuffer_Release(&h);
    PyBuffer_Release(&g);
    PyBuffer_Release(&out);
    return result;
}

static PyMethodDef methods[] = {
    {"solve_into", solve_into, METH_VARARGS,
     "solve_into(H, g, out) -> bool: out = H⁻¹ g by Cholesky (False and NaN: H not positive definite)"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_cholesky", "armkit.ik's Cholesky solve in C (optional).", -1, methods,
};

PyMODINIT_FUNC PyInit__cholesky(void) { return PyModule_Create(&module); }
