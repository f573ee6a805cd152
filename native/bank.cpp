/* The restart bank's nearest-seed query (armkit.ik.seeds.SeedBank.nearest), on a grid.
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
 *   poses(joints, jint, Q, CQ, SQ, joint, F, R_out, P_out)   the bank's frame poses: for each
 *     row of Q (N, nq) float64, with CQ, SQ its cosines and sines in float32 (NumPy computes those for
 *     the whole bank at once, many times faster than one call per joint here), oMjoint · F
 *     (F: 12 float64, the frame's rotation row-major and translation in that joint) into
 *     R_out (N, 9) and P_out (N, 3) float32, by chain.h's FK in float64
 *     (kinematics.batch.chain_placements in NumPy is the reference).
 *
 * The binding (bottom) checks each array's dtype, shape and layout (a TypeError otherwise, never a
 * silent copy); the code checks that their sizes fit together (a ValueError).
 */
#include <Python.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "chain.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

struct Cand {
    double d;
    int i; /* bank index */
    int j; /* position in cell order */
};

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
    const Cand *x = static_cast<const Cand *>(a), *y = static_cast<const Cand *>(b);
    if (x->d != y->d) return x->d < y->d ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

template <typename T, typename Shape>
using In = nb::ndarray<const T, Shape, nb::c_contig, nb::device::cpu>;
template <typename T, typename Shape>
using Out = nb::ndarray<T, Shape, nb::c_contig, nb::device::cpu>;

/* SeedBank.nearest: the k bank indices nearest T among the m nearest by position. */
std::vector<int> nearest(In<float, nb::shape<-1, 3>> Pa, In<float, nb::shape<-1, 9>> Ra, In<int, nb::ndim<1>> ordera,
                         In<int, nb::ndim<1>> starta, In<double, nb::shape<7>> grida, In<double, nb::shape<4, 4>> Ta,
                         ptrdiff_t k, ptrdiff_t m, double w) {
    const float *P = Pa.data(), *R = Ra.data();
    const int *order = ordera.data(), *start = starta.data();
    const double *grid = grida.data(), *T = Ta.data();
    ptrdiff_t N = Pa.shape(0);
    int g = (int)grid[6];
    if ((ptrdiff_t)Ra.shape(0) != N || (ptrdiff_t)ordera.shape(0) != N || g < 1 || g > 1024 ||
        (ptrdiff_t)starta.shape(0) != (ptrdiff_t)g * g * g + 1 || k < 0 || m < 1 || start[0] != 0 ||
        start[(ptrdiff_t)g * g * g] != N)
        throw nb::value_error("nearest: the bank's grid arrays do not fit together");
    if (m > N) m = N;
    std::vector<Cand> storage(m ? m : 1);
    Cand *heap = storage.data();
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
                    ptrdiff_t cell = ((Py_ssize_t)x * g + y) * g + z;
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
    std::qsort(heap, n, sizeof(Cand), by_distance);
    if (k > n) k = n;
    std::vector<int> out(k);
    for (ptrdiff_t j = 0; j < k; j++) out[j] = heap[j].i;
    return out;
}

/* The bank's frame poses (see the top): R_out (N, 9) and P_out (N, 3) written. */
void poses(In<double, nb::shape<-1, 15>> joints_a, In<int, nb::shape<-1, 3>> jint_a, In<double, nb::ndim<2>> Qa,
           In<float, nb::ndim<2>> CQa, In<float, nb::ndim<2>> SQa, int joint, In<double, nb::shape<12>> Fa,
           Out<float, nb::shape<-1, 9>> Ra, Out<float, nb::shape<-1, 3>> Pa) {
    ptrdiff_t nj = joints_a.shape(0), N = Qa.shape(0);
    const int *jint = jint_a.data();
    if ((ptrdiff_t)jint_a.shape(0) != nj || nj < 1 || joint < 0 || joint >= nj)
        throw nb::value_error("poses: joints (nj, 15), jint (nj, 3), a joint in range");
    ptrdiff_t nq = chain_nq(jint, nj);
    if (nq < 0) throw nb::python_error();
    if (!nq || (ptrdiff_t)Qa.shape(1) != nq || CQa.shape(0) != Qa.shape(0) || CQa.shape(1) != Qa.shape(1) ||
        SQa.shape(0) != Qa.shape(0) || SQa.shape(1) != Qa.shape(1) || (ptrdiff_t)Ra.shape(0) != N ||
        (ptrdiff_t)Pa.shape(0) != N)
        throw nb::value_error("poses: Q, CQ, SQ (N, nq), R_out (N, 9), P_out (N, 3)");
    std::vector<double> work((size_t)nj * 12);
    const double *joints = joints_a.data(), *Q = Qa.data(), *F = Fa.data();
    const float *CQ = CQa.data(), *SQ = SQa.data();
    float *Ro = Ra.data(), *Po = Pa.data();
    double *R = work.data(), *p = work.data() + 9 * nj;
    nb::gil_scoped_release nogil; /* only the arrays held above are read and written */
    for (ptrdiff_t i = 0; i < N; i++) {
        /* joints come parents first: those after `joint` do not move it */
        chain_placements_trig(joints, jint, joint + 1, Q + nq * i, CQ + nq * i, SQ + nq * i, R, p);
        const double *Rj = R + 9 * joint, *pj = p + 3 * joint;
        for (int r = 0; r < 3; r++) {
            Po[3 * i + r] = (float)(pj[r] + Rj[3 * r] * F[9] + Rj[3 * r + 1] * F[10] + Rj[3 * r + 2] * F[11]);
            for (int c = 0; c < 3; c++)
                Ro[9 * i + 3 * r + c] = (float)(Rj[3 * r] * F[c] + Rj[3 * r + 1] * F[3 + c] + Rj[3 * r + 2] * F[6 + c]);
        }
    }
}

}  // namespace

void bind_bank(nb::module_ m) {
    m.doc() = "The IK restart bank: its frame poses, and the nearest seeds on a grid.";
    m.def("nearest", &nearest, "P"_a.noconvert(), "R"_a.noconvert(), "order"_a.noconvert(), "start"_a.noconvert(),
          "grid"_a.noconvert(), "T"_a.noconvert(), "k"_a, "m"_a, "w"_a,
          "nearest(P, R, order, start, grid, T, k, m, w) -> bank indices, nearest first");
    m.def("poses", &poses, "joints"_a.noconvert(), "jint"_a.noconvert(), "Q"_a.noconvert(), "CQ"_a.noconvert(),
          "SQ"_a.noconvert(), "joint"_a, "F"_a.noconvert(), "R_out"_a.noconvert(), "P_out"_a.noconvert(),
          "poses(joints, jint, Q, CQ, SQ, joint, F, R_out, P_out): the frame's poses, written");
}
