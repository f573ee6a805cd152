/* The closed forms of armkit.ik.analytic and the nearest 2π copy of armkit.ik.copies.
 *
 * Optional (see CMakeLists.txt): without a C compiler armkit runs the Python functions, which
 * are the reference. Each function here is a line-by-line transcription of one of them, the
 * same operations in the same order, so the two agree to the last bits but for the rounding
 * of the 3x3 products (NumPy's there) and of hypot (Python's own algorithm); the tests compare
 * them on random poses.
 *
 *   ur_rows(c, M)        ThreeParallelSolver.solve_rows: c = ThreeParallelSolver._packed
 *   puma_rows(c, M)      analytic.puma_rows: c = analytic._puma_packed(dh)
 *   nearest_row(R, q, s) copies.nearest_row: s = (lower, upper, turn) per joint, flattened
 *
 * M is a C-contiguous 4x4 float64 pose. Rows are returned as (names, rows), a list of str and
 * a list of float tuples, as the Python functions return them. The binding (bottom) checks the
 * arrays' dtype, shape and layout: anything else is a TypeError, never a silent copy.
 */
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

#define TOL 1e-9 /* analytic._TOL */
#define PI 3.141592653589793
#define TWO_PI 6.283185307179586
#define INV_TWO_PI (1.0 / TWO_PI)

/* Python's float a % b for b > 0 (the sign of the divisor), as analytic._wrap uses it. */
static double py_mod(double a, double b) {
    double m = fmod(a, b);
    if (m) {
        if ((b < 0) != (m < 0)) m += b;
    } else {
        m = copysign(0.0, b);
    }
    return m;
}

static double wrap(double a) { return py_mod(a + PI, 2.0 * PI) - PI; } /* analytic._wrap */

/* analytic._cos_sin: the angles θ with A cos θ + B sin θ = C (0, 1 or 2 of them). */
static int cos_sin(double A, double B, double C, double out[2]) {
    double R = hypot(A, B);
    if (R < 1e-12) return 0;
    double c = C / R;
    if (c > 1.0 + TOL || c < -1.0 - TOL) return 0;
    double phi = atan2(B, A);
    if (c >= 1.0) {
        out[0] = phi;
        return 1;
    }
    if (c <= -1.0) {
        out[0] = phi + PI;
        return 1;
    }
    double a = acos(c);
    out[0] = phi + a;
    out[1] = phi - a;
    return 2;
}

/* The solutions found so far: each a configuration and its name's index. */
struct Rows {
    std::vector<int> name; /* 4 shoulder + 2 elbow + wrist: shoulder right/left, elbow up/down, wrist noflip/flip */
    std::vector<std::array<double, 6>> q;
    void add(int shoulder, int elbow, int wrist, const double v[6]) {
        name.push_back(4 * shoulder + 2 * elbow + wrist);
        q.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
    }
};

/* ------------------------------------------------------------------ UR type */
/* c: Rc (9), K (9), p01 (3), p6T (3), h6 (3), rot5_y (9), rot5_x (9), p12[0], p12[2],
 * p4_6[0], p4_6[2], s3, s4, C5, A5, B5, A3, B3, ab2, ax, az, bx, bz, delta: 62 values. */
#define UR_PACKED 62

static void ur_solve(const double *c, const double *M, Rows &rows) {
    const double *Rc = c, *K = c + 9;
    double RM[9], R[9];
    for (int i = 0; i < 3; i++) /* Rc @ M[:3, :3] */
        for (int j = 0; j < 3; j++)
            RM[3 * i + j] = Rc[3 * i] * M[j] + Rc[3 * i + 1] * M[4 + j] + Rc[3 * i + 2] * M[8 + j];
    for (int i = 0; i < 3; i++) /* (Rc @ M[:3, :3]) @ K */
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = RM[3 * i] * K[j] + RM[3 * i + 1] * K[3 + j] + RM[3 * i + 2] * K[6 + j];
    double r00 = R[0], r01 = R[1], r02 = R[2], r10 = R[3], r11 = R[4], r12 = R[5];
    double r20 = R[6], r21 = R[7], r22 = R[8];
    double tx = Rc[0] * M[3] + Rc[1] * M[7] + Rc[2] * M[11];
    double ty = Rc[3] * M[3] + Rc[4] * M[7] + Rc[5] * M[11];
    double tz = Rc[6] * M[3] + Rc[7] * M[7] + Rc[8] * M[11];
    const double *p01 = c + 18, *p6T = c + 21, *h6 = c + 24, *ry = c + 27, *rx = c + 36;
    double px = tx - p01[0] - (r00 * p6T[0] + r01 * p6T[1] + r02 * p6T[2]);
    double py = ty - p01[1] - (r10 * p6T[0] + r11 * p6T[1] + r12 * p6T[2]);
    double pz = tz - p01[2] - (r20 * p6T[0] + r21 * p6T[1] + r22 * p6T[2]);
    double k0 = h6[0], k1 = h6[1], k2 = h6[2];
    double h6w0 = r00 * k0 + r01 * k1 + r02 * k2;
    double h6w1 = r10 * k0 + r11 * k1 + r12 * k2;
    double ya0 = ry[0], ya1 = ry[1], ya2 = ry[2], yb0 = ry[3], yb1 = ry[4], yb2 = ry[5];
    double ye0 = ry[6], ye1 = ry[7], ye2 = ry[8];
    double xa0 = rx[0], xa1 = rx[1], xa2 = rx[2], xb0 = rx[3], xb1 = rx[4], xb2 = rx[5];
    double xe0 = rx[6], xe1 = rx[7], xe2 = rx[8];
    double p120 = c[45], p122 = c[46], f0 = c[47], f2 = c[48], s3 = c[49], s4 = c[50];
    double C5 = c[51], A5 = c[52], B5 = c[53], A3 = c[54], B3 = c[55], ab2 = c[56];
    double ax = c[57], az = c[58], bx = c[59], bz = c[60], delta = c[61];
    double Q1[2], Q5[2], T3[2];
    int n1 = cos_sin(py, -px, delta, Q1);
    for (int i1 = 0; i1 < n1; i1++) { /* shoulder right, left */
        double q1 = Q1[i1], c1 = cos(q1), s1 = sin(q1);
        double d5 = -s1 * h6w0 + c1 * h6w1 - C5;
        double u0 = -s1 * r00 + c1 * r10, u1 = -s1 * r01 + c1 * r11, u2 = -s1 * r02 + c1 * r12;
        double p1x = c1 * px + s1 * py - p120;
        double p1z = pz - p122;
        int n5 = cos_sin(A5, B5, d5, Q5);
        for (int i5 = 0; i5 < n5; i5++) { /* wrist noflip, flip */
            double q5 = Q5[i5], c5 = cos(q5), s5 = -sin(q5);
            double v0 = c5 * ya0 + s5 * yb0 + ye0;
            double v1 = c5 * ya1 + s5 * yb1 + ye1;
            double v2 = c5 * ya2 + s5 * yb2 + ye2;
            double ku = k0 * u0 + k1 * u1 + k2 * u2, kv = k0 * v0 + k1 * v1 + k2 * v2;
            double num = k0 * (u1 * v2 - u2 * v1) + k1 * (u2 * v0 - u0 * v2) + k2 * (u0 * v1 - u1 * v0);
            double den = u0 * v0 + u1 * v1 + u2 * v2 - ku * kv;
            double q6 = atan2(num, den);
            double x0 = c5 * xa0 + s5 * xb0 + xe0;
            double x1 = c5 * xa1 + s5 * xb1 + xe1;
            double x2 = c5 * xa2 + s5 * xb2 + xe2;
            double c6 = cos(q6), s6 = -sin(q6);
            double kx = (1.0 - c6) * (k0 * x0 + k1 * x1 + k2 * x2);
            double y0 = c6 * x0 + s6 * (k1 * x2 - k2 * x1) + kx * k0;
            double y1 = c6 * x1 + s6 * (k2 * x0 - k0 * x2) + kx * k1;
            double y2 = c6 * x2 + s6 * (k0 * x1 - k1 * x0) + kx * k2;
            double wx = r00 * y0 + r01 * y1 + r02 * y2;
            double wy = r10 * y0 + r11 * y1 + r12 * y2;
            double wz = r20 * y0 + r21 * y1 + r22 * y2;
            double q234 = atan2(-wz, c1 * wx + s1 * wy);
            double cc = cos(q234), ss = sin(q234);
            double dx = p1x - (cc * f0 + ss * f2);
            double dz = p1z - (-ss * f0 + cc * f2);
            double c3 = 0.5 * (dx * dx + dz * dz - ab2);
            int n3 = cos_sin(A3, B3, c3, T3);
            for (int i3 = 0; i3 < n3; i3++) { /* elbow up, down */
                double t3 = T3[i3], ct = cos(t3), st = sin(t3);
                double t2 = atan2(-dz, dx) - atan2(-(az - st * bx + ct * bz), ax + ct * bx + st * bz);
                double q[6] = {q1, t2, s3 * t3, s4 * (q234 - t2 - t3), q5, q6};
                rows.add(i1, i3, i5, q);
            }
        }
    }
}

/* ------------------------------------------------------------------ Puma type */
/* c: d1, d3, d4, d6, a2, a3, has_base, has_tool, base⁻¹ (16), tool⁻¹ (16): 40 values. */
#define PUMA_PACKED 40

static void mul44(const double *A, const double *B, double *out) {
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            out[4 * i + j] = A[4 * i] * B[j] + A[4 * i + 1] * B[4 + j] + A[4 * i + 2] * B[8 + j] +
                             A[4 * i + 3] * B[12 + j];
}

/* analytic._two_link: (wrapped q1, q2) per elbow; returns the count (0, 1, 2). */
static int two_link(double x, double y, double a1, double a2, double q1[2], double q2[2]) {
    double c2 = (x * x + y * y - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
    if (c2 > 1.0 + TOL || c2 < -1.0 - TOL) return 0;
    c2 = fmin(1.0, fmax(-1.0, c2));
    double s2 = sqrt(1.0 - c2 * c2), sv[2] = {s2, -s2};
    for (int k = 0; k < 2; k++) {
        q2[k] = atan2(sv[k], c2);
        q1[k] = wrap(atan2(y, x) - atan2(a2 * sv[k], a1 + a2 * c2));
    }
    return s2 == 0.0 ? 1 : 2;
}

static void puma_solve(const double *c, const double *T, Rows &rows) {
    double d1 = c[0], d3 = c[1], d4 = c[2], d6 = c[3], a2 = c[4], a3 = c[5];
    double M[16], tmp[16];
    memcpy(M, T, sizeof M);
    if (c[6] != 0.0) {
        mul44(c + 8, M, tmp);
        memcpy(M, tmp, sizeof M);
    }
    if (c[7] != 0.0) {
        mul44(M, c + 24, tmp);
        memcpy(M, tmp, sizeof M);
    }
    double r00 = M[0], r01 = M[1], r02 = M[2], px = M[3];
    double r10 = M[4], r11 = M[5], r12 = M[6], py = M[7];
    double r20 = M[8], r21 = M[9], r22 = M[10], pz = M[11];
    px -= d6 * r02;
    py -= d6 * r12;
    pz -= d6 * r22;
    double r2 = px * px + py * py - d3 * d3;
    if (r2 < -TOL) return;
    double X0 = sqrt(fmax(r2, 0.0)), Y = pz - d1, Lw = hypot(a3, d4), gamma = atan2(d4, a3);
    for (int is = 0; is < 2; is++) { /* shoulder right (X0), left (-X0) */
        double X = is == 0 ? X0 : -X0;
        double q1 = atan2(py, px) - atan2(-d3, X), c1 = cos(q1), s1 = sin(q1);
        double m00 = c1 * r00 + s1 * r10, m01 = c1 * r01 + s1 * r11, m02 = c1 * r02 + s1 * r12;
        double m10 = -s1 * r00 + c1 * r10, m12 = -s1 * r02 + c1 * r12;
        double Q2[2], PHI3[2];
        int ne = two_link(X, Y, a2, Lw, Q2, PHI3);
        for (int k = 0; k < ne; k++) {
            double q2 = Q2[k], q3 = wrap(PHI3[k] - gamma);
            double ex = a2 * cos(q2), ey = a2 * sin(q2);
            int up = (X * ey - Y * ex) * (X >= 0 ? 1.0 : -1.0) > 0;
            int elbow = (up || ne == 1) ? 0 : 1;
            double q23 = q2 + q3, c23 = cos(q23), s23 = sin(q23);
            double R02 = c23 * m02 + s23 * r22, R12 = m12, R22 = -s23 * m02 + c23 * r22;
            double st = hypot(R02, R12), theta = atan2(st, R22), phi, psi;
            if (st > 1e-12) {
                phi = atan2(R12, R02);
                psi = atan2(-s23 * m01 + c23 * r21, s23 * m00 - c23 * r20);
            } else { /* wrist singular: only phi + psi is defined */
                phi = 0.0;
                double R00 = c23 * m00 + s23 * r20, R10 = m10;
                psi = R22 > 0 ? atan2(R10, R00) : atan2(-R10, -R00);
            }
            double q1w = wrap(q1), q2w = wrap(q2);
            double a[6] = {q1w, q2w, q3, wrap(phi), -theta, wrap(psi)};
            double b[6] = {q1w, q2w, q3, wrap(phi + PI), theta, wrap(psi + PI)};
            rows.add(is, elbow, 0, a);
            rows.add(is, elbow, 1, b);
        }
    }
}

/* ------------------------------------------------------------------ nearest copy */
/* copies.nearest_row: the row whose nearest in-limit 2π copy is nearest ref, that copy. */
std::optional<std::vector<double>> nearest_row(const std::vector<std::vector<double>> &rows, const double *ref,
                                               const double *spec, size_t nq) {
    std::vector<double> best(nq), out(nq);
    double best_d = INFINITY;
    bool found = false;
    for (const auto &row : rows) {
        if (row.size() != nq) throw nb::value_error(("a row must hold " + std::to_string(nq) + " joint values").c_str());
        double d = 0.0;
        bool inside = true;
        for (size_t j = 0; j < nq; j++) {
            double v = row[j];
            if (!(-1e300 < v && v < 1e300)) { /* NaN or infinite: no copy of this row */
                inside = false;
                break;
            }
            double lo = spec[3 * j], hi = spec[3 * j + 1], turn = spec[3 * j + 2], x = ref[j];
            double cj = turn != 0.0 ? v + turn * std::nearbyint((x - v) * INV_TWO_PI) : v;
            if (cj < lo)
                cj += turn;
            else if (cj > hi)
                cj -= turn;
            if (!(lo <= cj && cj <= hi)) { /* also for NaN */
                inside = false;
                break;
            }
            out[j] = cj;
            double e = cj - x;
            d += e * e;
        }
        if (inside && d < best_d) {
            best_d = d;
            best = out;
            found = true;
        }
    }
    if (!found) return std::nullopt;
    return best;
}

template <size_t N> using Consts = nb::ndarray<const double, nb::shape<N>, nb::c_contig, nb::device::cpu>;
using Pose = nb::ndarray<const double, nb::shape<4, 4>, nb::c_contig, nb::device::cpu>;
using Vector = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Spec = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;

/* (names, rows) as the Python functions return them. */
nb::tuple as_python(const Rows &rows) {
    static const char *NAMES[8] = {"right-up-noflip", "right-up-flip", "right-down-noflip", "right-down-flip",
                                   "left-up-noflip",  "left-up-flip",  "left-down-noflip",  "left-down-flip"};
    nb::list names, qs;
    for (size_t r = 0; r < rows.q.size(); r++) {
        const auto &q = rows.q[r];
        names.append(nb::str(NAMES[rows.name[r]]));
        qs.append(nb::make_tuple(q[0], q[1], q[2], q[3], q[4], q[5]));
    }
    return nb::make_tuple(names, qs);
}

/* (names, rows) of one closed form on its constants c and the pose M. */
template <size_t N, void (*solve)(const double *, const double *, Rows &)>
nb::tuple solve_rows(Consts<N> c, Pose M) {
    Rows rows;
    solve(c.data(), M.data(), rows);
    return as_python(rows);
}

}  // namespace

void bind_closedform(nb::module_ m) {
    m.doc() = "The closed-form IK of armkit.ik.analytic and the nearest copy of armkit.ik.copies.";
    m.def("ur_rows", &solve_rows<UR_PACKED, ur_solve>, "c"_a.noconvert(), "M"_a.noconvert(),
          "ThreeParallelSolver.solve_rows: c = ThreeParallelSolver._packed (62).");
    m.def("puma_rows", &solve_rows<PUMA_PACKED, puma_solve>, "c"_a.noconvert(), "M"_a.noconvert(),
          "analytic.puma_rows: c = analytic._puma_packed(dh) (40).");
    m.def(
        "nearest_row",
        [](const std::vector<std::vector<double>> &rows, Vector ref, Spec spec) {
            if (spec.shape(0) != ref.shape(0) || ref.shape(0) > 64)
                throw nb::value_error("ref must have nq <= 64 values and spec (nq, 3) rows (lower, upper, turn)");
            return nearest_row(rows, ref.data(), spec.data(), ref.shape(0));
        },
        "rows"_a, "ref"_a.noconvert(), "spec"_a.noconvert(), "copies.nearest_row: the nearest in-limit copy, or None.");
}
