/* The restart bank's nearest-seed query (armkit.ik.seeds.SeedBank.nearest) in C, on a grid.
 *
 * Optional (see CMakeLists.txt); the NumPy method, which scans all N positions, is the
 * reference. The same definition: the `m` bank configurations whose frame position is nearest
 * the target's, ranked by |p - p_t|² + w · ½|R - R_t|²_F, the first `k` returned, nearest first.
 * Here the positions are bucketed in a uniform grid (SeedBank builds it: `order` sorts the bank
 * by cell, `start` gives each cell's range), and the query visits the cells ring by ring around
 * the target's, keeping the m nearest so far, until no unvisited cell can hold a nearer point:
 * a few hundred distances instead of N. Distances are summed in float64 from the bank's float32
 * poses (NumPy sums them in float32), and equal distances are ordered by bank index, so the two
 * differ only in the order of seeds equally near to within float32 rounding.
 *
 *   nearest(P, R, order, start, grid, T, k, m, w) -> list of bank indices
 *     P (N, 3), R (N, 9) float32 positions and row-major rotations in cell order; order (N)
 *     int32 bank index of each; start (g³ + 1) int32; grid (7) float64: lower corner (3),
 *     cell size (3), g; T the 4x4 float64 target pose.
 *   bucket(P, R, grid, P_out, R_out, order, start)   builds the grid: the bank (P, R in bank
 *     order) sorted by cell into P_out, R_out, order and start (all written), by counting
 *     cells: the cells and the order of seeds.py's _grid, its reference (a stable argsort).
 *   poses(joints, jint, Q, CQ, SQ, joint, F, R_out, P_out)   the bank's frame poses: for each
 *     row of Q (N, nq) float64, with CQ, SQ its cosines and sines in float32 (NumPy computes those for
 *     the whole bank at once, many times faster than one call per joint here), oMjoint · F
 *     (F: 12 float64, the frame's rotation row-major and translation in that joint) into
 *     R_out (N, 9) and P_out (N, 3) float32, by _chain.h's FK in float64
 *     (kinematics.batch.chain_placements in NumPy is the reference).
 *   uniform(seed, lo, hi, Q_out)   the bank's configurations: Q_out (N, n) float64 row by row,
 *     Q[i, j] = lo[j] + (hi[j] - lo[j]) u_k (k = n i + j), u_k = (z_k >> 11) 2⁻⁵³ for z_k the
 *     k-th (1-based) output of SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom
 *     number generators", OOPSLA 2014) from `seed`; seeds.py's _uniform_numpy is its reference.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "buffer.h"
#include "chain.h"

typedef struct {
    double d;
    int i; /* bank index */
    int j; /* position in cell order */
} Cand;

static int worse(const Cand *a, const Cand *b) { return a->d > b->d || (a->d == b->d && a->i > b->i); }

static void sift_down(Cand *h, int n, int i) {
    Cand x = h[i];
    for (;;) {
        int c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && worse(&h[c + 1], &h[c])) c++;
        if (!worse(&h[c], &x)) break;
        h[i] = h[c];
        i = c;
    }
    h[i] = x;
}

static void sift_up(Cand *h, int i) {
    Cand x = h[i];
    while (i > 0) {
        int p = (i - 1) / 2;
        if (!worse(&x, &h[p])) break;
        h[i] = h[p];
        i = p;
    }
    h[i] = x;
}

static int by_distance(const void *a, const void *b) {
    const Cand *x = a, *y = b;
    if (x->d != y->d) return x->d < y->d ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

static PyObject *nearest(PyObject *self, PyObject *args) {
    PyObject *o[6];
    Py_ssize_t k, m;
    double w;
    if (!PyArg_ParseTuple(args, "OOOOOOnnd", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &k, &m, &w)) return NULL;
    static const char *fmt[6] = {"f", "f", "i", "i", "d", "d"};
    static const char *what[6] = {"P", "R", "order", "start", "grid", "T"};
    Py_buffer b[6];
    int held = 0;
    PyObject *out = NULL;
    Cand *heap = NULL;
    for (; held < 6; held++)
        if (get_buffer(o[held], &b[held], fmt[held], 0, what[held])) goto done;
    const float *P = b[0].buf, *R = b[1].buf;
    const int *order = b[2].buf, *start = b[3].buf;
    const double *grid = b[4].buf, *T = b[5].buf;
    Py_ssize_t N = b[0].len / 12;
    int g = b[4].len == 7 * 8 ? (int)grid[6] : 0;
    if (b[1].len != 36 * N || b[2].len != 4 * N || g < 1 || g > 1024 ||
        b[3].len != 4 * ((Py_ssize_t)g * g * g + 1) || b[5].len != 128 || k < 0 || m < 1 ||
        start[0] != 0 || start[(Py_ssize_t)g * g * g] != N) {
        PyErr_SetString(PyExc_ValueError, "nearest: the bank's grid arrays do not fit together");
        goto done;
    }
    if (m > N) m = N;
    heap = malloc((m ? m : 1) * sizeof(Cand));
    if (!heap) {
        PyErr_NoMemory();
        goto done;
    }
    const double p[3] = {T[3], T[7], T[11]}, *lo = grid, *h = grid + 3;
    int pc[3];
    for (int a = 0; a < 3; a++) {
        double c = floor((p[a] - lo[a]) / h[a]);
        pc[a] = c < 0 ? 0 : c > g - 1 ? g - 1 : (int)c;
    }
    int n = 0;
    for (int r = 0; r < g; r++) {
        int a0 = pc[0] - r < 0 ? 0 : pc[0] - r, a1 = pc[0] + r > g - 1 ? g - 1 : pc[0] + r;
        int b0 = pc[1] - r < 0 ? 0 : pc[1] - r, b1 = pc[1] + r > g - 1 ? g - 1 : pc[1] + r;
        int c0 = pc[2] - r < 0 ? 0 : pc[2] - r, c1 = pc[2] + r > g - 1 ? g - 1 : pc[2] + r;
        for (int x = a0; x <= a1; x++)
            for (int y = b0; y <= b1; y++)
                for (int z = c0; z <= c1; z++) {
                    int ring = abs(x - pc[0]);
                    if (abs(y - pc[1]) > ring) ring = abs(y - pc[1]);
                    if (abs(z - pc[2]) > ring) ring = abs(z - pc[2]);
                    if (ring != r) continue; /* an inner ring, visited before */
                    Py_ssize_t cell = ((Py_ssize_t)x * g + y) * g + z;
                    for (int j = start[cell]; j < start[cell + 1]; j++) {
                        double dx = P[3 * j] - p[0], dy = P[3 * j + 1] - p[1], dz = P[3 * j + 2] - p[2];
                        Cand c = {dx * dx + dy * dy + dz * dz, order[j], j};
                        if (n < m) {
                            heap[n] = c;
                            sift_up(heap, n++);
                        } else if (worse(&heap[0], &c)) {
                            heap[0] = c;
                            sift_down(heap, n, 0);
                        }
                    }
                }
        /* every point not yet visited lies beyond a side of the visited box that is not the
           grid's edge: at least that side's distance from p */
        double bound = INFINITY;
        int lows[3] = {a0, b0, c0}, highs[3] = {a1, b1, c1};
        for (int a = 0; a < 3; a++) {
            if (lows[a] > 0) bound = fmin(bound, fmax(p[a] - (lo[a] + lows[a] * h[a]), 0.0));
            if (highs[a] < g - 1) bound = fmin(bound, fmax(lo[a] + (highs[a] + 1) * h[a] - p[a], 0.0));
        }
        if (bound == INFINITY) break; /* the whole grid is visited */
        if (n == m && heap[0].d <= bound * bound) break;
    }
    float Rt[9];
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) Rt[3 * a + c] = (float)T[4 * a + c];
    for (int j = 0; j < n; j++) { /* + w (3 - tr(R_tᵀ R)) = w · ½|R - R_t|²_F */
        const float *Ri = R + 9 * heap[j].j;
        double dot = 0.0;
        for (int e = 0; e < 9; e++) dot += (double)Ri[e] * Rt[e];
        heap[j].d += w * (3.0 - dot);
    }
    qsort(heap, n, sizeof(Cand), by_distance);
    if (k > n) k = n;
    out = PyList_New(k);
    for (Py_ssize_t j = 0; out && j < k; j++) {
        PyObject *x = PyLong_FromLong(heap[j].i);
        if (!x) {
            Py_CLEAR(out);
            break;
        }
        PyList_SET_ITEM(out, j, x);
    }
done:
    free(heap);
    for (int i = 0; i < held; i++) PyBuffer_Release(&b[i]);
    return out;
}


/* The cell of a float32 position, as seeds._grid computes it: clip(floor((p - lo) / h), 0, g-1). */
static Py_ssize_t cell_of(const float *x, const double *lo, const double *h, int g) {
    Py_ssize_t c[3];
    for (int a = 0; a < 3; a++) {
        double f = floor(((double)x[a] - lo[a]) / h[a]);
        c[a] = f < 0.0 ? 0 : f > g - 1 ? g - 1 : (Py_ssize_t)f;
    }
    return (c[0] * g + c[1]) * g + c[2];
}

static PyObject *bucket(PyObject *self, PyObject *args) {
    PyObject *o[7];
    if (!PyArg_ParseTuple(args, "OOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6])) return NULL;
    static const char *fmt[7] = {"f", "f", "d", "f", "f", "i", "i"};
    static const char *what[7] = {"P", "R", "grid", "P_out", "R_out", "order", "start"};
    Py_buffer b[7];
    int held = 0;
    PyObject *out = NULL;
    int *count = NULL;
    for (; held < 7; held++)
        if (get_buffer(o[held], &b[held], fmt[held], held >= 3, what[held])) goto done;
    Py_ssize_t N = b[0].len / 12;
    const double *grid = b[2].buf;
    double gd = b[2].len == 7 * 8 ? grid[6] : 0.0;
    int g = (int)gd;
    Py_ssize_t cells = (Py_ssize_t)g * g * g;
    if (b[0].len != 12 * N || b[1].len != 36 * N || b[2].len != 7 * 8 || !(gd >= 1.0 && gd <= 1024.0 && gd == g) ||
        b[3].len != b[0].len || b[4].len != b[1].len || b[5].len != 4 * N || b[6].len != 4 * (cells + 1)) {
        PyErr_SetString(PyExc_ValueError, "bucket: P (N, 3), R (N, 9), grid (7: lo, h, g), outputs to match");
        goto done;
    }
    const float *P = b[0].buf, *R = b[1].buf;
    float *Po = b[3].buf, *Ro = b[4].buf;
    int *order = b[5].buf, *start = b[6].buf;
    count = calloc((size_t)cells + 1, sizeof(int));
    if (!count) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t i = 0; i < N; i++) count[cell_of(P + 3 * i, grid, grid + 3, g) + 1]++;
    for (Py_ssize_t c = 0; c < cells; c++) count[c + 1] += count[c];
    memcpy(start, count, (size_t)(cells + 1) * sizeof(int));
    for (Py_ssize_t i = 0; i < N; i++) { /* in bank order within each cell: stable */
        Py_ssize_t j = count[cell_of(P + 3 * i, grid, grid + 3, g)]++;
        memcpy(Po + 3 * j, P + 3 * i, 3 * sizeof(float));
        memcpy(Ro + 9 * j, R + 9 * i, 9 * sizeof(float));
        order[j] = (int)i;
    }
    out = Py_NewRef(Py_None);
done:
    free(count);
    for (int i = 0; i < held; i++) PyBuffer_Release(&b[i]);
    return out;
}

static PyObject *poses(PyObject *self, PyObject *args) {
    PyObject *o[8];
    int joint;
    if (!PyArg_ParseTuple(args, "OOOOOiOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &joint, &o[5], &o[6], &o[7]))
        return NULL;
    static const char *fmt[8] = {"d", "i", "d", "f", "f", "d", "f", "f"};
    static const char *what[8] = {"joints", "jint", "Q", "CQ", "SQ", "F", "R_out", "P_out"};
    Py_buffer b[8];
    int held = 0;
    PyObject *out = NULL;
    double *work = NULL;
    for (; held < 8; held++)
        if (get_buffer(o[held], &b[held], fmt[held], held >= 6, what[held])) goto done;
    Py_ssize_t nj = b[0].len / (15 * 8);
    const int *jint = b[1].buf;
    if (b[0].len != nj * 15 * 8 || b[1].len != nj * 3 * 4 || nj < 1 || joint < 0 || joint >= nj || b[5].len != 12 * 8) {
        PyErr_SetString(PyExc_ValueError, "poses: joints (nj, 15), jint (nj, 3), a joint in range, F (12)");
        goto done;
    }
    Py_ssize_t nq = chain_nq(jint, nj);
    if (nq < 0) goto done;
    Py_ssize_t N = nq ? b[2].len / (8 * nq) : 0;
    if (!nq || b[2].len != N * nq * 8 || b[3].len != N * nq * 4 || b[4].len != b[3].len || b[6].len != N * 9 * 4 ||
        b[7].len != N * 3 * 4) {
        PyErr_SetString(PyExc_ValueError, "poses: Q, CQ, SQ (N, nq), R_out (N, 9), P_out (N, 3)");
        goto done;
    }
    work = malloc((size_t)nj * 12 * sizeof(double));
    if (!work) {
        PyErr_NoMemory();
        goto done;
    }
    const double *Q = b[2].buf, *F = b[5].buf;
    const float *CQ = b[3].buf, *SQ = b[4].buf;
    float *Ro = b[6].buf, *Po = b[7].buf;
    double *R = work, *p = work + 9 * nj;
    Py_BEGIN_ALLOW_THREADS; /* only the buffers held above are read and written */
    for (Py_ssize_t i = 0; i < N; i++) {
        /* joints come parents first: those after `joint` do not move it */
        chain_placements_trig(b[0].buf, jint, joint + 1, Q + nq * i, CQ + nq * i, SQ + nq * i, R, p);
        const double *Rj = R + 9 * joint, *pj = p + 3 * joint;
        for (int r = 0; r < 3; r++) {
            Po[3 * i + r] = (float)(pj[r] + Rj[3 * r] * F[9] + Rj[3 * r + 1] * F[10] + Rj[3 * r + 2] * F[11]);
            for (int c = 0; c < 3; c++)
                Ro[9 * i + 3 * r + c] = (float)(Rj[3 * r] * F[c] + Rj[3 * r + 1] * F[3 + c] + Rj[3 * r + 2] * F[6 + c]);
        }
    }
    Py_END_ALLOW_THREADS;
    out = Py_NewRef(Py_None);
done:
    free(work);
    for (int i = 0; i < held; i++) PyBuffer_Release(&b[i]);
    return out;
}

static uint64_t splitmix64(uint64_t seed, uint64_t k) {
    uint64_t z = seed + k * UINT64_C(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static PyObject *uniform(PyObject *self, PyObject *args) {
    unsigned long long seed;
    PyObject *o[3];
    if (!PyArg_ParseTuple(args, "KOOO", &seed, &o[0], &o[1], &o[2])) return NULL;
    static const char *what[3] = {"lo", "hi", "Q_out"};
    Py_buffer b[3];
    int held = 0;
    PyObject *out = NULL;
    for (; held < 3; held++)
        if (get_buffer(o[held], &b[held], "d", held == 2, what[held])) goto done;
    Py_ssize_t n = b[0].len / 8;
    if (!n || b[1].len != b[0].len || b[2].len % b[0].len) {
        PyErr_SetString(PyExc_ValueError, "uniform: lo, hi (n), Q_out (N, n)");
        goto done;
    }
    const double *lo = b[0].buf, *hi = b[1].buf;
    double *Q = b[2].buf;
    Py_ssize_t total = b[2].len / 8;
    for (Py_ssize_t k = 0; k < total; k++) {
        double u = (double)(splitmix64(seed, (uint64_t)k + 1) >> 11) * 0x1.0p-53;
        double range = hi[k % n] - lo[k % n], step = range * u; /* two roundings, as NumPy's */
        Q[k] = lo[k % n] + step;
    }
    out = Py_NewRef(Py_None);
done:
    for (int i = 0; i < held; i++) PyBuffer_Release(&b[i]);
    return out;
}

static PyMethodDef methods[] = {
    {"uniform", uniform, METH_VARARGS, "uniform(seed, lo, hi, Q_out): SplitMix64 uniforms in [lo, hi)"},
    {"nearest", nearest, METH_VARARGS, "nearest(P, R, order, start, grid, T, k, m, w) -> indices"},
    {"bucket", bucket, METH_VARARGS, "bucket(P, R, grid, P_out, R_out, order, start): the grid, by cell"},
    {"poses", poses, METH_VARARGS, "poses(joints, jint, Q, CQ, SQ, joint, F, R_out, P_out): the frame's poses"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_bank", "armkit.ik's restart-bank query in C (optional).", -1, methods,
};

PyObject *armkit_init_bank(void) { return PyModule_Create(&module); }
