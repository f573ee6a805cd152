/* Forward kinematics of a chain (a tree) of 1-DoF joints, shared by armkit's C kernels.
 *
 * Pinocchio's recursion oMj = oMparent(j) · M_j · exp(ξ_j q_j) with M_j the joint placement in
 * its parent and the joint axis a in the joint frame (armkit.kinematics.batch reads them off the
 * model): a revolute joint turns by Rodrigues' R(q) = I + sin q [a]x + (1 - cos q) [a]x², a
 * prismatic one moves by q a. Joints are numbered parents first (row 0 the universe).
 *
 *   joints (nj, 15) float64: R (9, row-major), t (3), unit axis (3) of M_j
 *   jint   (nj, 3)  int32:   parent, kind (0 revolute, 1 prismatic), q index
 */
#ifndef ARMKIT_CHAIN_H
#define ARMKIT_CHAIN_H

#include <Python.h>
#include <math.h>
#include <string.h>

/* The coordinates a chain reads (1 + its largest q index), or -1 with a ValueError when jint
   does not number every joint after its parent, or holds a kind other than 0 and 1. */
static inline Py_ssize_t chain_nq(const int *jint, Py_ssize_t nj) {
    Py_ssize_t nq = 0;
    for (Py_ssize_t j = 1; j < nj; j++) {
        const int *ji = jint + 3 * j;
        if (ji[0] < 0 || ji[0] >= j || ji[1] < 0 || ji[1] > 1 || ji[2] < 0) {
            PyErr_SetString(PyExc_ValueError, "jint: every joint's parent must come before it");
            return -1;
        }
        if (ji[2] + 1 > nq) nq = ji[2] + 1;
    }
    return nq;
}

/* World placements of every joint at q: R (nj, 9), p (nj, 3); with cq and sq (cos q and sin q
   in float32, by q index, e.g. computed by NumPy for a whole batch at once) instead of
   computing them, else NULL. */
static void chain_placements_trig(const double *joints, const int *jint, Py_ssize_t nj, const double *q,
                                  const float *cq, const float *sq, double *R, double *p) {
    static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(R, I, sizeof I);
    p[0] = p[1] = p[2] = 0.0;
    for (Py_ssize_t j = 1; j < nj; j++) {
        const double *J = joints + 15 * j, *MR = J, *Mt = J + 9, *a = J + 12;
        const int *ji = jint + 3 * j;
        const double *Rp = R + 9 * ji[0], *pp = p + 3 * ji[0];
        double *Rj = R + 9 * j, *pj = p + 3 * j, T[9];
        for (int r = 0; r < 3; r++) {
            pj[r] = pp[r] + Rp[3 * r] * Mt[0] + Rp[3 * r + 1] * Mt[1] + Rp[3 * r + 2] * Mt[2];
            for (int c = 0; c < 3; c++)
                T[3 * r + c] = Rp[3 * r] * MR[c] + Rp[3 * r + 1] * MR[3 + c] + Rp[3 * r + 2] * MR[6 + c];
        }
        double qj = q[ji[2]];
        if (ji[1] == 1) { /* prismatic: translate by q along the axis */
            memcpy(Rj, T, sizeof T);
            for (int r = 0; r < 3; r++) pj[r] += qj * (T[3 * r] * a[0] + T[3 * r + 1] * a[1] + T[3 * r + 2] * a[2]);
            continue;
        }
        /* revolute: T · Rot(a, q), Rot = I + s [a]x + (1 - c) [a]x² (Rodrigues) */
        double s = sq ? sq[ji[2]] : sin(qj), c = cq ? cq[ji[2]] : cos(qj), v = 1.0 - c;
        if (a[0] == 0.0 && a[1] == 0.0 && a[2] == 1.0) { /* about z (most arms' joints): Rot = Rz(q) */
            for (int r = 0; r < 3; r++) {
                const double *Tr = T + 3 * r;
                Rj[3 * r] = c * Tr[0] + s * Tr[1];
                Rj[3 * r + 1] = c * Tr[1] - s * Tr[0];
                Rj[3 * r + 2] = Tr[2];
            }
            continue;
        }
        double E[9] = {c + v * a[0] * a[0],        v * a[0] * a[1] - s * a[2], v * a[0] * a[2] + s * a[1],
                       v * a[1] * a[0] + s * a[2], c + v * a[1] * a[1],        v * a[1] * a[2] - s * a[0],
                       v * a[2] * a[0] - s * a[1], v * a[2] * a[1] + s * a[0], c + v * a[2] * a[2]};
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++)
                Rj[3 * r + k] = T[3 * r] * E[k] + T[3 * r + 1] * E[3 + k] + T[3 * r + 2] * E[6 + k];
    }
}

/* World placements of every joint at q: R (nj, 9), p (nj, 3). */
static inline void chain_placements(const double *joints, const int *jint, Py_ssize_t nj, const double *q, double *R,
                                    double *p) {
    chain_placements_trig(joints, jint, nj, q, NULL, NULL, R, p);
}

#endif
