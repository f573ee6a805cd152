/* The sphere model's batch check (armkit.collision.spheres.SphereModel.candidates) in C.
 *
 * Optional (see hatch_build.py); the NumPy kernel is the reference. The same test in float64
 * (the NumPy kernel runs in float32 with radii grown by FLOAT32_SLACK to cover its rounding,
 * so it flags a superset of these): per configuration, the joint placements
 * oMj = oMparent · M_j · exp(ξ_j q_j), the sphere centres R_j c + p_j, then each checked
 * geometry pair's bounding spheres first and their spheres only where those touch, then each
 * free obstacle against each geometry's bounding sphere and, where it reaches, its spheres
 * (exact signed distances to spheres, boxes and z-axis cylinders). A configuration is a
 * candidate at its first pair closer than the margin (0: touching).
 *
 *   Checker(joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, spairs,
 *           geo_start, geo_spheres, obstacles)      the model with one scene's obstacles
 *   .candidates(Q, margin=0) -> bytearray (N)     one byte per configuration, 1: a candidate
 *   .clear(q, margin) -> bool                      q's spheres at least margin from all
 *   .uncleared(q, margin, pairs) -> n              the n checked pairs closer than margin,
 *                                                  their codes written into pairs (int32)
 *   .segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh)
 *                                                  motion.segment's bisection (see below)
 *
 *   Q (N, nq) float64; joints (nj, 15) float64: R (9, row-major), t (3), unit axis (3) of
 *   M_j; jint (nj, 3) int32: parent, kind (0 revolute, 1 prismatic; row 0 the universe),
 *   q index; spheres (S, 4) and coarse (G, 4) float64: centre in the joint frame, radius;
 *   sjoint (S,), cjoint (G,) int32: their joints; gpairs (P, 2) int32 geometry pairs;
 *   pair_start (P + 1) int32 offsets into spairs (K, 2) int32, their sphere pairs;
 *   geo_start (G + 1) int32 offsets into geo_spheres, each geometry's spheres; obstacles
 *   (O, 20) float64: shape (0 sphere, 1 box, 2 cylinder), size (radius; x, y, z; radius,
 *   length), T_world_obstacle (16, row-major).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../_buffer.h"
#include "../_chain.h"

#define MAX_JOINTS 64
#define MAX_GEOMETRIES 1024

typedef struct {
    const double *joints, *spheres, *coarse, *obstacles;
    double *reach; /* per obstacle, bounding_radius */
    const int *jint, *sjoint, *cjoint, *gpairs, *pair_start, *spairs, *geo_start, *geo_spheres;
    Py_ssize_t nq, nj, S, G, P, O;
} Model;

static void place(const double *R, const double *p, const double *local, int joint, double *out) {
    const double *Rj = R + 9 * joint, *pj = p + 3 * joint;
    for (int r = 0; r < 3; r++)
        out[r] = pj[r] + Rj[3 * r] * local[0] + Rj[3 * r + 1] * local[1] + Rj[3 * r + 2] * local[2];
}

/* Signed distance from world point x to obstacle o (spheres._signed3). */
static double signed_distance(const double *o, const double *x) {
    const double *T = o + 4;
    double d0 = x[0] - T[3], d1 = x[1] - T[7], d2 = x[2] - T[11];
    double lx = T[0] * d0 + T[4] * d1 + T[8] * d2; /* Rᵀ (x - t) */
    double ly = T[1] * d0 + T[5] * d1 + T[9] * d2;
    double lz = T[2] * d0 + T[6] * d1 + T[10] * d2;
    int shape = (int)o[0];
    if (shape == 0) return sqrt(lx * lx + ly * ly + lz * lz) - o[1];
    if (shape == 1) {
        double qx = fabs(lx) - 0.5 * o[1], qy = fabs(ly) - 0.5 * o[2], qz = fabs(lz) - 0.5 * o[3];
        double ox = fmax(qx, 0.0), oy = fmax(qy, 0.0), oz = fmax(qz, 0.0);
        return sqrt(ox * ox + oy * oy + oz * oz) + fmin(fmax(fmax(qx, qy), qz), 0.0);
    }
    double radial = sqrt(lx * lx + ly * ly) - o[1], axial = fabs(lz) - 0.5 * o[2];
    double ro = fmax(radial, 0.0), ao = fmax(axial, 0.0);
    return sqrt(ro * ro + ao * ao) + fmin(fmax(radial, axial), 0.0);
}

/* Radius of a sphere about the obstacle's origin that holds it. */
static double bounding_radius(const double *o) {
    int shape = (int)o[0];
    if (shape == 0) return o[1];
    if (shape == 1) return 0.5 * sqrt(o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    return sqrt(o[1] * o[1] + 0.25 * o[2] * o[2]);
}

static int touches(const double *a, const double *b, double r) {
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz < r * r;
}

/* Place geometry g's spheres, once per configuration (only those of geometries whose bounding
   sphere reaches something are ever placed). */
static void place_geometry(const Model *m, int g, const double *R, const double *p, double *C, char *placed) {
    if (placed[g]) return;
    placed[g] = 1;
    for (int e = m->geo_start[g]; e < m->geo_start[g + 1]; e++) {
        int s = m->geo_spheres[e];
        place(R, p, m->spheres + 4 * s, m->sjoint[s], C + 3 * s);
    }
}

/* The checked pairs whose spheres at q come closer than `margin` (0: touching). With `out`,
   their codes are written there and counted: k for the k-th geometry pair, P + o G + g for
   geometry g against obstacle o (the scene checker's pair order, model._with_scene). With
   out NULL, 1 at the first such pair, else 0. */
static int uncleared(const Model *m, const double *q, double margin, double *R, double *p, double *C,
                     double *Gc, int *out) {
    char placed[MAX_GEOMETRIES];
    int found = 0;
    memset(placed, 0, (size_t)m->G);
    chain_placements(m->joints, m->jint, m->nj, q, R, p);
    for (Py_ssize_t g = 0; g < m->G; g++) place(R, p, m->coarse + 4 * g, m->cjoint[g], Gc + 3 * g);
    for (Py_ssize_t k = 0; k < m->P; k++) {
        int ga = m->gpairs[2 * k], gb = m->gpairs[2 * k + 1];
        if (!touches(Gc + 3 * ga, Gc + 3 * gb, m->coarse[4 * ga + 3] + m->coarse[4 * gb + 3] + margin)) continue;
        place_geometry(m, ga, R, p, C, placed);
        place_geometry(m, gb, R, p, C, placed);
        for (int e = m->pair_start[k]; e < m->pair_start[k + 1]; e++) {
            int a = m->spairs[2 * e], b = m->spairs[2 * e + 1];
            if (touches(C + 3 * a, C + 3 * b, m->spheres[4 * a + 3] + m->spheres[4 * b + 3] + margin)) {
                if (!out) return 1;
                out[found++] = (int)k;
                break;
            }
        }
    }
    for (Py_ssize_t o = 0; o < m->O; o++) {
        const double *ob = m->obstacles + 20 * o, centre[3] = {ob[7], ob[11], ob[15]};
        for (Py_ssize_t g = 0; g < m->G; g++) {
            double Rg = m->coarse[4 * g + 3] + margin;
            if (!touches(Gc + 3 * g, centre, Rg + m->reach[o])) continue; /* far: no sqrt */
            if (signed_distance(ob, Gc + 3 * g) >= Rg) continue;
            place_geometry(m, (int)g, R, p, C, placed);
            for (int e = m->geo_start[g]; e < m->geo_start[g + 1]; e++) {
                int s = m->geo_spheres[e];
                if (signed_distance(ob, C + 3 * s) < m->spheres[4 * s + 3] + margin) {
                    if (!out) return 1;
                    out[found++] = (int)(m->P + o * m->G + g);
                    break;
                }
            }
        }
    }
    return found;
}

/* 1 if the spheres at q come closer than `margin` to something they are checked against. */
static int candidate(const Model *m, const double *q, double margin, double *R, double *p, double *C,
                     double *Gc) {
    return uncleared(m, q, margin, R, p, C, Gc, NULL);
}

/* ------------------------------------------------------------------ the Checker type */
typedef struct {
    Py_buffer v;
    int held;
} Buf;

#define NBUF 12 /* the model's 11 arrays and the obstacles */

typedef struct {
    PyObject_HEAD
    Buf b[NBUF];
    Model m;
    double *work; /* R, p, C, Gc, reach */
} Checker;

/* A buffer of rows of `width` items (see get_buffer), held in b (released by the caller). */
static int take(PyObject *o, Buf *b, const char *fmt, Py_ssize_t width, Py_ssize_t *rows, const char *what) {
    if (get_buffer(o, &b->v, fmt, 0, what)) return -1;
    b->held = 1;
    Py_ssize_t item = b->v.itemsize;
    if (b->v.len % (item * width)) {
        PyErr_Format(PyExc_ValueError, "%s must be contiguous rows of %zd %s", what, width,
                     item == 8 ? "float64" : "int32");
        return -1;
    }
    *rows = b->v.len / (item * width);
    return 0;
}

static int in_range(const int *x, Py_ssize_t n, Py_ssize_t hi, const char *what) {
    for (Py_ssize_t i = 0; i < n; i++)
        if (x[i] < 0 || x[i] >= hi) {
            PyErr_Format(PyExc_ValueError, "%s holds %d, outside [0, %zd)", what, x[i], hi);
            return -1;
        }
    return 0;
}

static int offsets_ok(const int *start, Py_ssize_t n, Py_ssize_t total, const char *what) {
    if (start[0] != 0 || start[n] != total) goto bad;
    for (Py_ssize_t i = 0; i < n; i++)
        if (start[i + 1] < start[i]) goto bad;
    return 0;
bad:
    PyErr_Format(PyExc_ValueError, "%s must rise from 0 to %zd", what, total);
    return -1;
}

static void checker_dealloc(Checker *c) {
    for (int i = 0; i < NBUF; i++)
        if (c->b[i].held) PyBuffer_Release(&c->b[i].v);
    free(c->work);
    Py_TYPE(c)->tp_free((PyObject *)c);
}

static int checker_init(Checker *c, PyObject *args, PyObject *kw) {
    PyObject *o[NBUF];
    for (int i = 0; i < NBUF; i++)
        if (c->work || c->b[i].held) {
            PyErr_SetString(PyExc_RuntimeError, "a Checker is initialised once");
            return -1;
        }
    if (!PyArg_ParseTuple(args, "OOOOOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8],
                          &o[9], &o[10], &o[11]))
        return -1;
    Buf *b = c->b;
    Model *m = &c->m;
    Py_ssize_t nj, nj2, S, S2, G, G2, P, P1, K, G1, E, O;
    if (take(o[0], &b[0], "d", 15, &nj, "joints") || take(o[1], &b[1], "i", 3, &nj2, "jint") ||
        take(o[2], &b[2], "d", 4, &S, "spheres") || take(o[3], &b[3], "i", 1, &S2, "sjoint") ||
        take(o[4], &b[4], "d", 4, &G, "coarse") || take(o[5], &b[5], "i", 1, &G2, "cjoint") ||
        take(o[6], &b[6], "i", 2, &P, "gpairs") || take(o[7], &b[7], "i", 1, &P1, "pair_start") ||
        take(o[8], &b[8], "i", 2, &K, "spairs") || take(o[9], &b[9], "i", 1, &G1, "geo_start") ||
        take(o[10], &b[10], "i", 1, &E, "geo_spheres") || take(o[11], &b[11], "d", 20, &O, "obstacles"))
        return -1;
    if (nj != nj2 || nj < 1 || nj > MAX_JOINTS || S2 != S || G2 != G || G > MAX_GEOMETRIES || P1 != P + 1 ||
        G1 != G + 1) {
        PyErr_SetString(PyExc_ValueError, "the sphere model's arrays do not fit together");
        return -1;
    }
    m->joints = b[0].v.buf;
    m->jint = b[1].v.buf;
    m->spheres = b[2].v.buf;
    m->sjoint = b[3].v.buf;
    m->coarse = b[4].v.buf;
    m->cjoint = b[5].v.buf;
    m->gpairs = b[6].v.buf;
    m->pair_start = b[7].v.buf;
    m->spairs = b[8].v.buf;
    m->geo_start = b[9].v.buf;
    m->geo_spheres = b[10].v.buf;
    m->obstacles = b[11].v.buf;
    m->nj = nj;
    m->S = S;
    m->G = G;
    m->P = P;
    m->O = O;
    m->nq = 0;
    for (Py_ssize_t j = 1; j < nj; j++) {
        const int *ji = m->jint + 3 * j;
        if (ji[0] < 0 || ji[0] >= j || ji[2] < 0 || ji[1] < 0 || ji[1] > 1) {
            PyErr_SetString(PyExc_ValueError, "jint: every joint's parent must come before it");
            return -1;
        }
        if (ji[2] + 1 > m->nq) m->nq = ji[2] + 1;
    }
    if (in_range(m->sjoint, S, nj, "sjoint") || in_range(m->cjoint, G, nj, "cjoint") ||
        in_range(m->gpairs, 2 * P, G, "gpairs") || in_range(m->spairs, 2 * K, S, "spairs") ||
        in_range(m->geo_spheres, E, S, "geo_spheres") || offsets_ok(m->pair_start, P, K, "pair_start") ||
        offsets_ok(m->geo_start, G, E, "geo_start"))
        return -1;
    c->work = malloc((12 * nj + 3 * S + 3 * G + O + 1) * sizeof(double));
    if (!c->work) {
        PyErr_NoMemory();
        return -1;
    }
    m->reach = c->work + 12 * nj + 3 * S + 3 * G;
    for (Py_ssize_t k = 0; k < O; k++) m->reach[k] = bounding_radius(m->obstacles + 20 * k);
    return 0;
}

static int parse_margin(double margin) {
    if (!(margin >= 0.0 && margin < 1e3)) {
        PyErr_Format(PyExc_ValueError, "margin must be in [0, 1000) m, got %g", margin);
        return -1;
    }
    return 0;
}

#define SCRATCH(c) double *R = (c)->work, *p = R + 9 * (c)->m.nj, *C = p + 3 * (c)->m.nj, *Gc = C + 3 * (c)->m.S

static PyObject *checker_candidates(Checker *c, PyObject *args) {
    PyObject *qo;
    double margin = 0.0;
    if (!PyArg_ParseTuple(args, "O|d", &qo, &margin) || parse_margin(margin)) return NULL;
    Buf q = {{0}};
    Py_ssize_t N;
    if (take(qo, &q, "d", c->m.nq ? c->m.nq : 1, &N, "Q")) {
        if (q.held) PyBuffer_Release(&q.v);
        return NULL;
    }
    PyObject *out = PyByteArray_FromStringAndSize(NULL, N);
    if (out) {
        char *flags = PyByteArray_AS_STRING(out);
        const double *Q = q.v.buf;
        SCRATCH(c);
        for (Py_ssize_t i = 0; i < N; i++) flags[i] = (char)candidate(&c->m, Q + c->m.nq * i, margin, R, p, C, Gc);
    }
    PyBuffer_Release(&q.v);
    return out;
}

static PyObject *checker_clear(Checker *c, PyObject *args) {
    PyObject *qo;
    double margin;
    if (!PyArg_ParseTuple(args, "Od", &qo, &margin) || parse_margin(margin)) return NULL;
    Buf q = {{0}};
    Py_ssize_t N;
    if (take(qo, &q, "d", c->m.nq ? c->m.nq : 1, &N, "q") || N != 1) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "q must be one configuration");
        if (q.held) PyBuffer_Release(&q.v);
        return NULL;
    }
    SCRATCH(c);
    int hit = candidate(&c->m, q.v.buf, margin, R, p, C, Gc);
    PyBuffer_Release(&q.v);
    return PyBool_FromLong(!hit);
}

/* A writable int32 buffer for every pair code (P + O G), held in b. */
static int take_codes(const Checker *c, PyObject *o, Buf *b) {
    Py_ssize_t n;
    if (take(o, b, "i", 1, &n, "pairs")) return -1;
    if (b->v.readonly || n < c->m.P + c->m.O * c->m.G) {
        PyErr_Format(PyExc_ValueError, "pairs must be a writable int32 buffer of at least %zd items",
                     c->m.P + c->m.O * c->m.G);
        return -1;
    }
    return 0;
}

static PyObject *checker_uncleared(Checker *c, PyObject *args) {
    PyObject *qo, *po;
    double margin;
    if (!PyArg_ParseTuple(args, "OdO", &qo, &margin, &po) || parse_margin(margin)) return NULL;
    Buf q = {{0}}, pairs = {{0}};
    Py_ssize_t N;
    PyObject *out = NULL;
    if (take(qo, &q, "d", c->m.nq ? c->m.nq : 1, &N, "q") || take_codes(c, po, &pairs)) goto done;
    if (N != 1) {
        PyErr_SetString(PyExc_ValueError, "q must be one configuration");
        goto done;
    }
    SCRATCH(c);
    out = PyLong_FromLong(uncleared(&c->m, q.v.buf, margin, R, p, C, Gc, pairs.v.buf));
done:
    if (q.held) PyBuffer_Release(&q.v);
    if (pairs.held) PyBuffer_Release(&pairs.v);
    return out;
}

/* motion._Tests.margin: the ladder's rung that certifies `need`, or a halving of the base. */
static double ladder(const double *rungs, Py_ssize_t n_rungs, double need, double min_step) {
    if (need >= rungs[0]) {
        for (Py_ssize_t i = 0; i < n_rungs; i++)
            if (rungs[i] > need) return rungs[i];
        return rungs[n_rungs - 1];
    }
    double margin = rungs[0];
    while (margin * 0.5 > need && margin > min_step) margin *= 0.5;
    return margin;
}

typedef struct {
    double lo, hi, left, right;
} Interval;

/* motion.segment's bisection (breadth first), the spheres first at every state and the
   meshes through `mesh(margin, n) -> (certified margin, checks)`, which reads the state from
   `qbuf` and the codes of the n pairs the spheres do not clear from `pairs` (see uncleared),
   only where there are such pairs. Returns (1, 0, count) when the
   segment is certified free, (0, s, count) for a collision at s, (2, s, count) for a motion
   still grazing below min_step at s. */
static PyObject *checker_segment(Checker *c, PyObject *args) {
    PyObject *ao, *bo, *ro, *qo, *po, *mesh;
    double moved, min_step, left0, right0;
    if (!PyArg_ParseTuple(args, "OOdOdddOOO", &ao, &bo, &moved, &ro, &min_step, &left0, &right0, &qo, &po,
                          &mesh))
        return NULL;
    Buf a = {{0}}, b = {{0}}, r = {{0}}, qb = {{0}}, pairs = {{0}};
    Py_ssize_t na, nb, n_rungs, nq_buf, nq = c->m.nq ? c->m.nq : 1;
    PyObject *out = NULL;
    Interval *queue = NULL;
    if (take(ao, &a, "d", nq, &na, "a") || take(bo, &b, "d", nq, &nb, "b") ||
        take(ro, &r, "d", 1, &n_rungs, "rungs") || take(qo, &qb, "d", nq, &nq_buf, "qbuf") ||
        take_codes(c, po, &pairs))
        goto done;
    if (na != 1 || nb != 1 || nq_buf != 1 || n_rungs < 1 || qb.v.readonly || !PyCallable_Check(mesh) ||
        !(moved >= 0.0) || !(min_step > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "segment: one configuration each, rungs, a writable qbuf, a callable");
        goto done;
    }
    const double *qa = a.v.buf, *qbv = b.v.buf, *rungs = r.v.buf;
    double *q = qb.v.buf, d[MAX_JOINTS];
    for (Py_ssize_t i = 0; i < c->m.nq; i++) d[i] = qbv[i] - qa[i];
    size_t cap = 256, head = 0, n = 1;
    queue = malloc(cap * sizeof(Interval));
    if (!queue) {
        PyErr_NoMemory();
        goto done;
    }
    queue[0] = (Interval){0.0, 1.0, left0, right0};
    long long count = 0;
    SCRATCH(c);
    while (n) {
        Interval iv = queue[head];
        head = (head + 1) % cap;
        n--;
        double m = (iv.hi - iv.lo) * moved;
        if (iv.left + iv.right > m) continue;
        double mid = 0.5 * (iv.lo + iv.hi);
        for (Py_ssize_t i = 0; i < c->m.nq; i++) q[i] = qa[i] + mid * d[i];
        double margin = ladder(rungs, n_rungs, 0.5 * m, min_step), certified;
        long long checks;
        int n_pairs = uncleared(&c->m, q, margin, R, p, C, Gc, pairs.v.buf);
        if (!n_pairs) {
            certified = margin; /* the spheres clear it: so do the meshes */
            checks = 1;
        } else {
            PyObject *res = PyObject_CallFunction(mesh, "di", margin, n_pairs);
            if (!res) goto done;
            int ok = PyArg_ParseTuple(res, "dL", &certified, &checks);
            Py_DECREF(res);
            if (!ok) goto done;
        }
        count += checks;
        if (certified < 0.0) {
            out = Py_BuildValue("(idL)", 0, mid, count);
            goto done;
        }
        if (certified == 0.0 && m < min_step) {
            out = Py_BuildValue("(idL)", 2, mid, count);
            goto done;
        }
        if (n + 2 > cap) { /* grow the ring, unrolled from head */
            Interval *bigger = malloc(2 * cap * sizeof(Interval));
            if (!bigger) {
                PyErr_NoMemory();
                goto done;
            }
            for (size_t k = 0; k < n; k++) bigger[k] = queue[(head + k) % cap];
            free(queue);
            queue = bigger;
            cap *= 2;
            head = 0;
        }
        queue[(head + n) % cap] = (Interval){iv.lo, mid, iv.left, certified};
        n++;
        queue[(head + n) % cap] = (Interval){mid, iv.hi, certified, iv.right};
        n++;
    }
    out = Py_BuildValue("(idL)", 1, 0.0, count);
done:
    free(queue);
    if (a.held) PyBuffer_Release(&a.v);
    if (b.held) PyBuffer_Release(&b.v);
    if (r.held) PyBuffer_Release(&r.v);
    if (qb.held) PyBuffer_Release(&qb.v);
    if (pairs.held) PyBuffer_Release(&pairs.v);
    return out;
}

static PyMethodDef checker_methods[] = {
    {"segment", (PyCFunction)checker_segment, METH_VARARGS,
     "segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh) -> (status, s, checks)"},
    {"uncleared", (PyCFunction)checker_uncleared, METH_VARARGS,
     "uncleared(q, margin, pairs) -> n: the codes of the n pairs closer than margin, into pairs"},
    {"candidates", (PyCFunction)checker_candidates, METH_VARARGS,
     "candidates(Q, margin=0) -> bytearray: 1 where the spheres come closer than margin"},
    {"clear", (PyCFunction)checker_clear, METH_VARARGS,
     "clear(q, margin) -> bool: every checked sphere pair and obstacle at least margin apart"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject CheckerType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "armkit.collision._spheres.Checker",
    .tp_doc = PyDoc_STR("Checker(joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, "
                        "spairs, geo_start, geo_spheres, obstacles): a sphere model with a scene"),
    .tp_basicsize = sizeof(Checker),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)checker_init,
    .tp_dealloc = (destructor)checker_dealloc,
    .tp_methods = checker_methods,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_spheres", "armkit.collision's sphere-model checks in C (optional).", -1, NULL,
};

PyMODINIT_FUNC PyInit__spheres(void) {
    if (PyType_Ready(&CheckerType) < 0) return NULL;
    PyObject *mod = PyModule_Create(&module);
    if (!mod) return NULL;
    Py_INCREF(&CheckerType);
    if (PyModule_AddObject(mod, "Checker", (PyObject *)&CheckerType) < 0) {
        Py_DECREF(&CheckerType);
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
