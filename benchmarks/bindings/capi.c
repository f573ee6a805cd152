/* Pairs of spheres that overlap, with the C API and the buffer protocol (armkit today). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
static PyObject *overlaps(PyObject *self, PyObject *args) {
    Py_buffer c, r, p;
    if (!PyArg_ParseTuple(args, "y*y*y*", &c, &r, &p)) return NULL;  /* bytes-like: no format check */
    Py_ssize_t np_ = p.len / 8;
    const double *C = c.buf, *R = r.buf; const int *P = p.buf;
    long hits = 0;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t k = 0; k < np_; k++) {
        int i = P[2*k], j = P[2*k+1];
        double dx = C[3*i]-C[3*j], dy = C[3*i+1]-C[3*j+1], dz = C[3*i+2]-C[3*j+2], s = R[i]+R[j];
        hits += dx*dx+dy*dy+dz*dz < s*s;
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&c); PyBuffer_Release(&r); PyBuffer_Release(&p);
    return PyLong_FromLong(hits);
}
static PyMethodDef m[] = {{"overlaps", overlaps, METH_VARARGS, ""}, {NULL}};
static struct PyModuleDef mod = {PyModuleDef_HEAD_INIT, "capi", "", -1, m};
PyMODINIT_FUNC PyInit_capi(void) { return PyModule_Create(&mod); }
