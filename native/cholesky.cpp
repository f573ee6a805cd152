/* The Cholesky solve of an IK step (armkit.ik.qp.cholesky).
 *
 * Optional (see CMakeLists.txt); without it armkit uses Eigen's LLT through eigenpy. Kept
 * because a robot's IK iterates with one such solve per step: against eigenpy's, this one
 * makes a Panda's IK request 10-20 % faster and its first request 7 ms sooner (eigenpy's
 * import); docs/design/native.md has the measurements. A damped Gauss-Newton step solves
 * H x = g with H = AᵀA + λD symmetric positive definite and n the number of joints: H = L Lᵀ
 * by rows (Cholesky-Banachiewicz), then two triangular solves. A pivot that is not positive
 * (H not positive definite to round-off) gives NaN for x, a step whose cost every caller
 * rejects.
 *
 *   solve_into(H, g, out) -> bool    H (n, n), g (n,), out (n,) C-contiguous float64:
 *                                    out = H⁻¹ g (False, and out NaN, when H is not SPD)
 */
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cmath>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

/* x = H⁻¹ g for SPD H (n x n), L (n x n) scratch; false (x all NaN) when a pivot is not positive. */
bool cholesky_solve(const double *H, const double *g, double *x, size_t n, double *L) {
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j <= i; j++) {
            double s = H[i * n + j];
            for (size_t k = 0; k < j; k++) s -= L[i * n + k] * L[j * n + k];
            if (i == j) {
                if (!(s > 0.0)) {
                    for (size_t r = 0; r < n; r++) x[r] = NAN;
                    return false;
                }
                L[i * n + i] = std::sqrt(s);
            } else {
                L[i * n + j] = s / L[j * n + j];
            }
        }
    }
    for (size_t i = 0; i < n; i++) { /* L y = g */
        double s = g[i];
        for (size_t k = 0; k < i; k++) s -= L[i * n + k] * x[k];
        x[i] = s / L[i * n + i];
    }
    for (size_t i = n; i-- > 0;) { /* Lᵀ x = y */
        double s = x[i];
        for (size_t k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
    return true;
}

using Matrix = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Vector = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Output = nb::ndarray<double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

bool solve_into(Matrix H, Vector g, Output out) {
    size_t n = g.shape(0);
    if (n < 1 || H.shape(0) != n || H.shape(1) != n || out.shape(0) != n)
        throw nb::value_error("solve_into needs H (n, n), g (n,) and out (n,) with n >= 1");
    constexpr size_t SMALL = 16;  // up to 16 joints: no allocation
    double stack[SMALL * SMALL];
    std::vector<double> heap(n > SMALL ? n * n : 0);
    return cholesky_solve(H.data(), g.data(), out.data(), n, n > SMALL ? heap.data() : stack);
}

}  // namespace

void bind_cholesky(nb::module_ m) {
    m.doc() = "The Cholesky solve of an IK step (armkit.ik.qp.cholesky).";
    m.def("solve_into", &solve_into, "H"_a.noconvert(), "g"_a.noconvert(), "out"_a.noconvert(),
          "solve_into(H, g, out) -> bool: out = H⁻¹ g by Cholesky (False and NaN: H not positive definite)");
}
