/* The inner loops of armkit.navigation's grid searches, in C: A* and D* Lite.
 *
 * Optional: the build compiles this file when a C compiler is there (see CMakeLists.txt);
 * without it armkit uses the pure-Python loops of astar.py and dstar_lite.py, which are the
 * reference: the same moves, costs, keys and tie-breaking, so both give the same paths (the
 * tests compare them cell by cell on random maps).
 *
 * Cells are flat indices of a grid framed by one occupied cell (navigation.grid.padded_free):
 * cell (x, y) is (y + 1) * W + x + 1 with W the padded row width, its eight neighbours are at
 * fixed offsets, and no neighbour of a free cell lies outside the array. `open_` is one byte per
 * cell, non-zero where free. Moves follow grid.MOVES: four straight steps of cost 1, then four
 * diagonal ones of cost sqrt 2, a diagonal only when both cells beside it are free (no corner
 * cutting). Priority queues are binary heaps of (a, b, u) compared lexicographically, as
 * Python's heapq compares the tuples of the Python loops.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const int MDX[8] = {1, -1, 0, 0, 1, 1, -1, -1};
static const int MDY[8] = {0, 0, 1, -1, 1, -1, 1, -1};

/* ------------------------------------------------------------------ binary heap */
typedef struct {
    double a, b;
    Py_ssize_t u;
} Entry;

typedef struct {
    Entry *e;
    size_t n, cap;
} Heap;

static int entry_less(const Entry *x, const Entry *y) {
    if (x->a != y->a) return x->a < y->a;
    if (x->b != y->b) return x->b < y->b;
    return x->u < y->u;
}

static int heap_push(Heap *h, double a, double b, Py_ssize_t u) {
    if (h->n == h->cap) {
        size_t cap = h->cap ? 2 * h->cap : 1024;
        Entry *e = realloc(h->e, cap * sizeof(Entry));
        if (!e) return -1;
        h->e = e;
        h->cap = cap;
    }
    size_t i = h->n++;
    Entry x = {a, b, u};
    while (i > 0) {
        size_t p = (i - 1) / 2;
        if (!entry_less(&x, &h->e[p])) break;
        h->e[i] = h->e[p];
        i = p;
    }
    h->e[i] = x;
    return 0;
}

static Entry heap_pop(Heap *h) { /* the smallest entry; h->n > 0 */
    Entry top = h->e[0], x = h->e[--h->n];
    size_t i = 0, n = h->n;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && entry_less(&h->e[c + 1], &h->e[c])) c++;
        if (!entry_less(&h->e[c], &x)) break;
        h->e[i] = h->e[c];
        i = c;
    }
    if (n) h->e[i] = x;
    return top;
}

/* ------------------------------------------------------------------ grid helpers */
typedef struct {
    Py_ssize_t W, off[8];
    double cost[8], r2m1;
} Moves;

static void moves_init(Moves *m, Py_ssize_t W) {
    m->W = W;
    for (int k = 0; k < 8; k++) {
        m->off[k] = MDY[k] * W + MDX[k];
        m->cost[k] = k < 4 ? 1.0 : sqrt(2.0); /* math.hypot(1, 1) == math.sqrt(2.0) */
    }
    m->r2m1 = sqrt(2.0) - 1.0;
}

/* The move k from u is allowed (v = u + off[k] free, and no occupied corner cut). */
static int can_move(const unsigned char *open_, const Moves *m, Py_ssize_t u, int k) {
    if (!open_[u + m->off[k]]) return 0;
    return k < 4 || (open_[u + MDX[k]] && open_[u + MDY[k] * m->W]);
}

/* Octile distance between cells a and b. */
static double octile(const Moves *m, Py_ssize_t a, Py_ssize_t b) {
    Py_ssize_t W = m->W;
    double dx = (double)llabs((long long)(a % W - b % W));
    double dy = (double)llabs((long long)(a / W - b / W));
    return dx > dy ? dx + m->r2m1 * dy : dy + m->r2m1 * dx;
}

static int check_cell(Py_ssize_t u, Py_ssize_t n, Py_ssize_t W, const char *name) {
    if (u < W + 1 || u >= n - W - 1) {
        PyErr_Format(PyExc_ValueError, "%s index %zd is not an inner cell of the padded grid", name, u);
        return -1;
    }
    return 0;
}

static int check_grid(Py_ssize_t n, Py_ssize_t W) {
    if (W < 3 || n < 3 * W || n % W) {
        PyErr_Format(PyExc_ValueError, "a padded grid of %zd cells cannot have rows of %zd", n, W);
        return -1;
    }
    return 0;
}

/* Flat indices from `from`'s chain of parents, reversed into a list ending at `last`. */
static PyObject *chain_list(const Py_ssize_t *parent, Py_ssize_t last) {
    Py_ssize_t len = 0;
    for (Py_ssize_t u = last; u != -1; u = parent[u]) len++;
    PyObject *out = PyList_New(len);
    if (!out) return NULL;
    Py_ssize_t i = len;
    for (Py_ssize_t u = last; u != -1; u = parent[u]) {
        PyObject *x = PyLong_FromSsize_t(u);
        if (!x) {
            Py_DECREF(out);
            return NULL;
        }
        PyList_SET_ITEM(out, --i, x);
    }
    return out;
}

/* ------------------------------------------------------------------ A* */
PyDoc_STRVAR(astar_doc,
             "astar(free, W, s, g) -> (cells or None, expanded)\n\n"
             "A* from flat cell s to g (astar.py's loop): the path's flat indices, start first,\n"
             "or None when g is not reachable, and the number of cells expanded.");

static PyObject *astar(PyObject *self, PyObject *args) {
    Py_buffer fb;
    Py_ssize_t W, s, g;
    if (!PyArg_ParseTuple(args, "y*nnn", &fb, &W, &s, &g)) return NULL;
    const unsigned char *open_ = fb.buf;
    Py_ssize_t n = fb.len;
    PyObject *result = NULL;
    double *cost = NULL;
    Py_ssize_t *parent = NULL;
    unsigned char *closed = NULL;
    Heap heap = {0};
    if (check_grid(n, W) || check_cell(s, n, W, "start") || check_cell(g, n, W, "goal")) goto done;
    cost = malloc(n * sizeof(double));
    parent = malloc(n * sizeof(Py_ssize_t));
    closed = calloc(n, 1);
    if (!cost || !parent || !closed) {
        PyErr_NoMemory();
        goto done;
    }
    Moves m;
    moves_init(&m, W);
    Py_ssize_t expanded = 0;
    int found = 0, oom = 0;
    Py_BEGIN_ALLOW_THREADS;
    for (Py_ssize_t i = 0; i < n; i++) cost[i] = INFINITY;
    cost[s] = 0.0;
    parent[s] = -1;
    oom = heap_push(&heap, 0.0, 0.0, s);
    while (heap.n && !oom) {
        Entry e = heap_pop(&heap);
        Py_ssize_t u = e.u;
        if (closed[u]) continue;
        if (u == g) {
            found = 1;
            break;
        }
        closed[u] = 1;
        expanded++;
        for (int k = 0; k < 8; k++) {
            Py_ssize_t v = u + m.off[k];
            if (closed[v] || !can_move(open_, &m, u, k)) continue;
            double nc = e.b + m.cost[k];
            if (nc < cost[v]) {
                cost[v] = nc;
                parent[v] = u;
                if (heap_push(&heap, nc + octile(&m, v, g), nc, v)) {
                    oom = 1;
                    break;
                }
            }
        }
    }
    Py_END_ALLOW_THREADS;
    if (oom) {
        PyErr_NoMemory();
        goto done;
    }
    if (found) {
        PyObject *cells = chain_list(parent, g);
        if (cells) result = Py_BuildValue("(Nn)", cells, expanded);
    } else {
        result = Py_BuildValue("(On)", Py_None, expanded);
    }
done:
    free(cost);
    free(parent);
    free(closed);
    free(heap.e);
    PyBuffer_Release(&fb);
    return result;
}

/* ------------------------------------------------------------------ D* Lite */
/* dstar_lite.py's _Core in C: g, rhs, the key of every queued cell (k1 = NaN: not queued)
 * and the queue, which persists between replans. `free` is the planner's bytearray, shared:
 * its set_occupied writes are what the next update_around sees. */
typedef struct {
    PyObject_HEAD
    Py_buffer fb;
    int has_fb;
    Py_ssize_t n, goal;
    double *g, *rhs, *k1, *k2;
    Heap q;
    Moves m;
} DStar;

#define KEY_SCALE 1e8 /* dstar_lite.KEY_DECIMALS = 8 */

static double round_key(double x) { return isfinite(x) ? nearbyint(x * KEY_SCALE) / KEY_SCALE : x; }

static double rhs_of(const DStar *d, Py_ssize_t u) {
    const unsigned char *open_ = d->fb.buf;
    if (!open_[u]) return INFINITY;
    double best = INFINITY;
    for (int k = 0; k < 8; k++) {
        if (!can_move(open_, &d->m, u, k)) continue;
        double t = d->m.cost[k] + d->g[u + d->m.off[k]];
        if (t < best) best = t;
    }
    return best;
}

/* UpdateVertex once rhs[u] is set: (re)key u if inconsistent, else take it off the queue. */
static int requeue(DStar *d, Py_ssize_t u, Py_ssize_t s, double km) {
    double g = d->g[u], rhs = d->rhs[u];
    if (g == rhs) {
        d->k1[u] = NAN;
        return 0;
    }
    double mn = g < rhs ? g : rhs;
    double a = round_key(mn + octile(&d->m, s, u) + km);
    if (d->k1[u] == a && d->k2[u] == mn) return 0;
    d->k1[u] = a;
    d->k2[u] = mn;
    return heap_push(&d->q, a, mn, u);
}

static int update(DStar *d, Py_ssize_t u, Py_ssize_t s, double km) {
    if (u != d->goal) d->rhs[u] = rhs_of(d, u);
    d->k1[u] = NAN;
    return requeue(d, u, s, km);
}

static void dstar_dealloc(DStar *d) {
    if (d->has_fb) PyBuffer_Release(&d->fb);
    free(d->g);
    free(d->rhs);
    free(d->k1);
    free(d->k2);
    free(d->q.e);
    Py_TYPE(d)->tp_free((PyObject *)d);
}

static int dstar_init(DStar *d, PyObject *args, PyObject *kw) {
    Py_buffer gb;
    Py_ssize_t W, goal;
    if (d->has_fb) {
        PyErr_SetString(PyExc_RuntimeError, "DStarLite is initialised once");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "y*ny*n", &d->fb, &W, &gb, &goal)) return -1;
    d->has_fb = 1;
    Py_ssize_t n = d->fb.len;
    int bad = check_grid(n, W) || check_cell(goal, n, W, "goal");
    if (!bad && gb.len != n * (Py_ssize_t)sizeof(double)) {
        PyErr_Format(PyExc_ValueError, "g must hold %zd float64 values, got %zd bytes", n, gb.len);
        bad = 1;
    }
    if (!bad) {
        d->n = n;
        d->goal = goal;
        moves_init(&d->m, W);
        d->g = malloc(n * sizeof(double));
        d->rhs = malloc(n * sizeof(double));
        d->k1 = malloc(n * sizeof(double));
        d->k2 = malloc(n * sizeof(double));
        if (!d->g || !d->rhs || !d->k1 || !d->k2) {
            PyErr_NoMemory();
            bad = 1;
        } else {
            memcpy(d->g, gb.buf, n * sizeof(double));
            memcpy(d->rhs, gb.buf, n * sizeof(double));
            for (Py_ssize_t i = 0; i < n; i++) d->k1[i] = d->k2[i] = NAN;
        }
    }
    PyBuffer_Release(&gb);
    return bad ? -1 : 0;
}

static int parse_s_km(DStar *d, PyObject *args, Py_ssize_t *s, double *km, PyObject **extra) {
    int ok = extra ? PyArg_ParseTuple(args, "Ond", extra, s, km) : PyArg_ParseTuple(args, "nd", s, km);
    if (!ok) return -1;
    return check_cell(*s, d->n, d->m.W, "start");
}

PyDoc_STRVAR(update_around_doc,
             "update_around(cells, s, km)\n\nUpdateVertex of every changed cell and its eight neighbours.");

static PyObject *dstar_update_around(DStar *d, PyObject *args) {
    PyObject *cells;
    Py_ssize_t s;
    double km;
    if (parse_s_km(d, args, &s, &km, &cells)) return NULL;
    PyObject *it = PyObject_GetIter(cells);
    if (!it) return NULL;
    PyObject *x;
    while ((x = PyIter_Next(it))) {
        Py_ssize_t u = PyLong_AsSsize_t(x);
        Py_DECREF(x);
        if (u == -1 && PyErr_Occurred()) break;
        if (check_cell(u, d->n, d->m.W, "changed cell")) break;
        if (update(d, u, s, km)) {
            PyErr_NoMemory();
            break;
        }
        for (int k = 0; k < 8; k++) {
            if (update(d, u + d->m.off[k], s, km)) {
                PyErr_NoMemory();
                break;
            }
        }
        if (PyErr_Occurred()) break;
    }
    Py_DECREF(it);
    if (PyErr_Occurred()) return NULL;
    Py_RETURN_NONE;
}

PyDoc_STRVAR(compute_doc,
             "compute(s, km) -> expanded\n\nComputeShortestPath until the start s is consistent.");

static PyObject *dstar_compute(DStar *d, PyObject *args) {
    Py_ssize_t s;
    double km;
    if (parse_s_km(d, args, &s, &km, NULL)) return NULL;
    const unsigned char *open_ = d->fb.buf;
    double *g = d->g, *rhs = d->rhs, *k1 = d->k1, *k2 = d->k2;
    const Moves *m = &d->m;
    Py_ssize_t expanded = 0, goal = d->goal;
    int oom = 0;
    /* no Python object is touched below; DStarLitePlanner serializes its calls per planner */
    Py_BEGIN_ALLOW_THREADS;
    while (d->q.n && !oom) {
        Entry top = d->q.e[0];
        Py_ssize_t u = top.u;
        if (!(k1[u] == top.a && k2[u] == top.b)) { /* stale: removed or re-keyed since */
            heap_pop(&d->q);
            continue;
        }
        double ms = g[s] < rhs[s] ? g[s] : rhs[s];
        double ks = round_key(ms + 0.0 + km);
        if ((top.a > ks || (top.a == ks && top.b >= ms)) && rhs[s] == g[s]) break;
        heap_pop(&d->q);
        k1[u] = NAN;
        expanded++;
        double gu = g[u], ru = rhs[u];
        double mn = gu < ru ? gu : ru;
        double na = round_key(mn + octile(m, s, u) + km);
        if (top.a < na || (top.a == na && top.b < mn)) {
            k1[u] = na;
            k2[u] = mn;
            oom = heap_push(&d->q, na, mn, u);
            continue;
        }
        if (gu > ru) { /* overconsistent: settle it, and offer it to its neighbours */
            g[u] = ru;
            for (int k = 0; k < 8 && !oom; k++) {
                Py_ssize_t v = u + m->off[k];
                if (v == goal || !can_move(open_, m, u, k)) continue;
                if (m->cost[k] + ru < rhs[v]) {
                    rhs[v] = m->cost[k] + ru;
                    oom = requeue(d, v, s, km);
                }
            }
            continue;
        }
        g[u] = INFINITY; /* underconsistent: raise it; the cells it supported look again */
        oom = requeue(d, u, s, km);
        for (int k = 0; k < 8 && !oom; k++) {
            Py_ssize_t v = u + m->off[k];
            if (v != goal && open_[v] && rhs[v] == m->cost[k] + gu) {
                rhs[v] = rhs_of(d, v);
                oom = requeue(d, v, s, km);
            }
        }
    }
    Py_END_ALLOW_THREADS;
    if (oom) return PyErr_NoMemory();
    return PyLong_FromSsize_t(expanded);
}

PyDoc_STRVAR(cost_doc, "cost(u) -> g of cell u (its distance to the goal; inf if none)");

static PyObject *dstar_cost(DStar *d, PyObject *args) {
    Py_ssize_t u;
    if (!PyArg_ParseTuple(args, "n", &u)) return NULL;
    if (check_cell(u, d->n, d->m.W, "cell")) return NULL;
    return PyFloat_FromDouble(d->g[u]);
}

PyDoc_STRVAR(descend_doc,
             "descend(s) -> cells\n\nFrom s, to the neighbour minimising step + g, to the goal.");

static PyObject *dstar_descend(DStar *d, PyObject *args) {
    Py_ssize_t s;
    if (!PyArg_ParseTuple(args, "n", &s)) return NULL;
    if (check_cell(s, d->n, d->m.W, "start")) return NULL;
    const unsigned char *open_ = d->fb.buf;
    PyObject *out = PyList_New(0);
    if (!out) return NULL;
    Py_ssize_t u = s;
    for (Py_ssize_t i = 0; i < d->n; i++) {
        PyObject *x = PyLong_FromSsize_t(u);
        if (!x || PyList_Append(out, x)) {
            Py_XDECREF(x);
            Py_DECREF(out);
            return NULL;
        }
        Py_DECREF(x);
        if (u == d->goal) return out;
        double best = INFINITY;
        Py_ssize_t next = -1;
        for (int k = 0; k < 8; k++) {
            if (!can_move(open_, &d->m, u, k)) continue;
            double t = d->m.cost[k] + d->g[u + d->m.off[k]];
            if (t < best) {
                best = t;
                next = u + d->m.off[k];
            }
        }
        if (next < 0) break;
        u = next;
    }
    Py_DECREF(out);
    PyErr_SetString(PyExc_RuntimeError, "descent did not reach the goal");
    return NULL;
}

static PyMethodDef dstar_methods[] = {
    {"update_around", (PyCFunction)dstar_update_around, METH_VARARGS, update_around_doc},
    {"compute", (PyCFunction)dstar_compute, METH_VARARGS, compute_doc},
    {"cost", (PyCFunction)dstar_cost, METH_VARARGS, cost_doc},
    {"descend", (PyCFunction)dstar_descend, METH_VARARGS, descend_doc},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject DStarType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "armkit._core.gridsearch.DStarLite",
    .tp_doc = PyDoc_STR("DStarLite(free, W, g, goal): D* Lite's state (dstar_lite._Core in C)"),
    .tp_basicsize = sizeof(DStar),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)dstar_init,
    .tp_dealloc = (destructor)dstar_dealloc,
    .tp_methods = dstar_methods,
};

/* ------------------------------------------------------------------ module */
static PyMethodDef module_methods[] = {
    {"astar", astar, METH_VARARGS, astar_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_gridsearch", "armkit.navigation's grid searches in C (optional).", -1,
    module_methods,
};

PyObject *armkit_init_gridsearch(void) {
    if (PyType_Ready(&DStarType) < 0) return NULL;
    PyObject *mod = PyModule_Create(&module);
    if (!mod) return NULL;
    Py_INCREF(&DStarType);
    if (PyModule_AddObject(mod, "DStarLite", (PyObject *)&DStarType) < 0) {
        Py_DECREF(&DStarType);
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
