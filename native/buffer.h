/* Reading NumPy arrays (any buffer) in armkit's C kernels, shared by them.
 *
 * get_buffer: a C-contiguous buffer of `fmt` items ("d" float64, "f" float32, "i" int32) of
 * `obj`, writable if asked. On failure it returns -1 with a ValueError naming `what` (or the
 * exporter's BufferError, e.g. for a non-contiguous array) and holds nothing.
 */
#ifndef ARMKIT_BUFFER_H
#define ARMKIT_BUFFER_H

#include <Python.h>
#include <string.h>

static int get_buffer(PyObject *obj, Py_buffer *view, const char *fmt, int writable, const char *what) {
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) < 0) return -1;
    Py_ssize_t item = fmt[0] == 'd' ? 8 : 4;
    const char *f = view->format ? view->format : "B";
    int same = strcmp(f, fmt) == 0 || (fmt[0] == 'i' && strcmp(f, "l") == 0); /* int32 is "l" on Windows */
    if (view->itemsize != item || !same) {
        PyErr_Format(PyExc_ValueError, "%s must be contiguous %s", what,
                     fmt[0] == 'd' ? "float64" : fmt[0] == 'f' ? "float32" : "int32");
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

#endif
