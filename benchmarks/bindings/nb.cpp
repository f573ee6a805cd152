// The same kernel with nanobind: the binding checks dtype, shape and layout.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
namespace nb = nanobind;
using Centres = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Radii = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Pairs = nb::ndarray<const int, nb::shape<-1, 2>, nb::c_contig, nb::device::cpu>;
static long overlaps(Centres c, Radii r, Pairs p) {
    const double *C = c.data(), *R = r.data(); const int *P = p.data();
    size_t n = p.shape(0); long hits = 0;
    nb::gil_scoped_release nogil;
    for (size_t k = 0; k < n; k++) {
        int i = P[2*k], j = P[2*k+1];
        double dx = C[3*i]-C[3*j], dy = C[3*i+1]-C[3*j+1], dz = C[3*i+2]-C[3*j+2], s = R[i]+R[j];
        hits += dx*dx+dy*dy+dz*dz < s*s;
    }
    return hits;
}
NB_MODULE(nbk, m) { m.def("overlaps", &overlaps, nb::arg("centres"), nb::arg("radii"), nb::arg("pairs")); m.def("overlaps_strict", &overlaps, nb::arg("centres").noconvert(), nb::arg("radii").noconvert(), nb::arg("pairs").noconvert()); }
