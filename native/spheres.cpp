/* The sphere model's checks in C, with GJK on the pairs the spheres do not clear.
 *
 * Optional (see CMakeLists.txt); the NumPy kernel is the reference of the sphere test. The
 * same test in float64 (the NumPy kernel runs in float32 with radii grown by FLOAT32_SLACK to
 * cover its rounding, so it flags a superset of these): per configuration, the joint
 * placements oMj = oMparent · M_j · exp(ξ_j q_j), the sphere centres R_j c + p_j, then each
 * checked geometry pair's bounding spheres first and their spheres only where those touch,
 * then each free obstacle against each geometry's bounding sphere and, where it reaches, its
 * spheres (exact signed distances to spheres, boxes and z-axis cylinders). A configuration is a
 * candidate at its first pair closer than the margin (0: touching). The pairs the spheres do
 * not clear go to GJK on the geometry itself (hulls, boxes, cylinders; see the GJK section),
 * which bounds their distance from both sides; only pairs it leaves undecided go to coal.
 *
 *   Checker(joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, spairs,
 *           geo_start, geo_spheres, shapes, verts, adj_start, adj, obstacles)
 *                                                  the model with one scene's obstacles
 *   .candidates(Q, margin=0) -> bytearray (N)     one byte per configuration, 1: a candidate
 *   .clear(q, margin) -> bool                      q's spheres at least margin from all
 *   .uncleared(q, margin, pairs) -> n              the n checked pairs neither the spheres nor
 *                                                  GJK find at least margin apart, their codes
 *                                                  written into pairs (int32)
 *   .state(q, margin, base, pairs)                 motion._Tests.clearance's ladder where the
 *                                                  spheres and GJK decide it (see decide)
 *   .segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh)
 *                                                  motion.segment's bisection (see below)
 *   .verdict(q, code, margin), .support(q, g, u)   GJK on one pair, one support point (tests)
 *
 *   Q (N, nq) float64; joints (nj, 15) float64: R (9, row-major), t (3), unit axis (3) of
 *   M_j; jint (nj, 3) int32: parent, kind (0 revolute, 1 prismatic; row 0 the universe),
 *   q index; spheres (S, 4) and coarse (G, 4) float64: centre in the joint frame, radius;
 *   sjoint (S,), cjoint (G,) int32: their joints; gpairs (P, 2) int32 geometry pairs;
 *   pair_start (P + 1) int32 offsets into spairs (K, 2) int32, their sphere pairs;
 *   geo_start (G + 1) int32 offsets into geo_spheres, each geometry's spheres; shapes (G, 11)
 *   float64, verts (V, 3) float64, adj_start (V + 1) and adj int32: each geometry for GJK
 *   (spheres._convex_shapes); obstacles (O, 20) float64: shape (0 sphere, 1 box, 2 cylinder,
 *   3 a mesh's bounding box: a box for the spheres, left to coal by GJK), size (radius;
 *   x, y, z; radius, length), T_world_obstacle (16, row-major).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buffer.h"
#include "chain.h"

#define MAX_JOINTS 64
#define MAX_GEOMETRIES 1024

typedef struct {
    const double *joints, *spheres, *coarse, *obstacles, *shapes, *verts;
    double *reach; /* per obstacle, bounding_radius */
    int *warm;     /* per pair and side, its last support vertex (where hill climbing starts) */
    int *axis_start; /* per geometry, its farthest vertex along each of the 6 axis directions */
    const int *jint, *sjoint, *cjoint, *gpairs, *pair_start, *spairs, *geo_start, *geo_spheres, *adj_start, *adj;
    Py_ssize_t nq, nj, S, G, P, O, V;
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
    if (shape == 1 || shape == 3) {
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
    if (shape == 1 || shape == 3) return 0.5 * sqrt(o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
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

/* ------------------------------------------------- GJK on the pairs the spheres leave
 *
 * A convex shape is known by its support point s(u) (the point farthest along u). For the
 * Minkowski difference D = A - B and any direction v, w = s_A(-v) - s_B(v) minimises v·x over
 * D, so dist(A, B) >= v·w / |v| (a lower bound, exact whatever v is); and any convex
 * combination of such points w lies in D, so dist(A, B) <= its norm (an upper bound). GJK
 * (Gilbert, Johnson, Keerthi 1988) moves v to the point of the simplex of those w nearest the
 * origin; here it stops as soon as a bound decides "at least margin apart" or "closer than
 * margin", and leaves the pair to coal when neither does (touching, or within round-off of
 * the margin). Shapes: the vertices of a robot geometry's hull or box, a sphere, a cylinder
 * (robot geometry, in its joint's frame), and a scene's spheres, boxes and z-axis cylinders.
 */
enum { SHAPE_NONE = 0, SHAPE_POINTS = 1, SHAPE_SPHERE = 2, SHAPE_CYLINDER = 3, SHAPE_BOX = 4 };
#define GJK_ITERATIONS 64
#define GJK_TOLERANCE 1e-6 /* [m], as coal's */

typedef struct {
    int kind, n, warm;       /* warm: the last support vertex (hill climbing starts there) */
    const int *axis_start;   /* the farthest vertex along +x, -x, +y, -y, +z, -z (or NULL) */
    const double *pts;       /* SHAPE_POINTS: n points in the shape's frame, the hull's vertices */
    const int *adj_start, *adj; /* their hull's edges: vertex i's neighbours (local indices) */
    const double *R, *t;     /* the frame: world = R x + t */
    double c[3], a[3], r, h; /* centre, axis (unit) or box half sides, radius, half length */
} Shape;

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* The vertex of s's points farthest along l: by hill climbing on the hull's edges from the
   last one (a vertex of a convex polytope with no neighbour farther along l is farthest:
   the simplex method's argument), or by looking at all of a few points. */
static const double *farthest(Shape *s, const double *l) {
    if (s->n <= 16 || !s->adj_start) {
        const double *best = s->pts;
        double top = dot3(best, l);
        for (int i = 1; i < s->n; i++) {
            double d = dot3(s->pts + 3 * i, l);
            if (d > top) top = d, best = s->pts + 3 * i;
        }
        return best;
    }
    int at = s->warm;
    double top = dot3(s->pts + 3 * at, l);
    if (s->axis_start) { /* or start from the farthest vertex along l's largest axis */
        int a = fabs(l[0]) >= fabs(l[1]) ? (fabs(l[0]) >= fabs(l[2]) ? 0 : 2) : (fabs(l[1]) >= fabs(l[2]) ? 1 : 2);
        int v = s->axis_start[2 * a + (l[a] < 0.0)];
        double d = dot3(s->pts + 3 * v, l);
        if (d > top) top = d, at = v;
    }
    for (int from = -1; from != at;) { /* to the best neighbour, until none is better */
        from = at;
        for (int e = s->adj_start[from]; e < s->adj_start[from + 1]; e++) {
            int nb = s->adj[e];
            double d = dot3(s->pts + 3 * nb, l);
            if (d > top) top = d, at = nb;
        }
    }
    s->warm = at;
    return s->pts + 3 * at;
}

/* s(u) in world axes for a world direction u. */
static void support(Shape *s, const double *u, double *out) {
    const double *R = s->R;
    double l[3] = {R[0] * u[0] + R[3] * u[1] + R[6] * u[2], R[1] * u[0] + R[4] * u[1] + R[7] * u[2],
                   R[2] * u[0] + R[5] * u[1] + R[8] * u[2]}; /* Rᵀ u */
    double x[3] = {s->c[0], s->c[1], s->c[2]};
    if (s->kind == SHAPE_POINTS) {
        const double *best = farthest(s, l);
        x[0] = best[0], x[1] = best[1], x[2] = best[2];
    } else if (s->kind == SHAPE_SPHERE) {
        double n = sqrt(dot3(l, l));
        if (n > 0.0)
            for (int k = 0; k < 3; k++) x[k] += s->r * l[k] / n;
    } else if (s->kind == SHAPE_CYLINDER) {
        double along = dot3(l, s->a), radial[3], n;
        for (int k = 0; k < 3; k++) radial[k] = l[k] - along * s->a[k];
        n = sqrt(dot3(radial, radial));
        for (int k = 0; k < 3; k++)
            x[k] += (along > 0.0 ? s->h : along < 0.0 ? -s->h : 0.0) * s->a[k] + (n > 0.0 ? s->r * radial[k] / n : 0.0);
    } else { /* SHAPE_BOX, axes of its frame */
        for (int k = 0; k < 3; k++) x[k] += l[k] > 0.0 ? s->a[k] : l[k] < 0.0 ? -s->a[k] : 0.0;
    }
    for (int k = 0; k < 3; k++) out[k] = s->t[k] + R[3 * k] * x[0] + R[3 * k + 1] * x[1] + R[3 * k + 2] * x[2];
}

/* The point of the affine hull of the m points W[idx] nearest the origin, as barycentric
   weights lam; 0 when the points are degenerate or the point is outside their simplex. */
static int affine_nearest(double W[][3], const int *idx, int m, double *lam) {
    if (m == 1) {
        lam[0] = 1.0;
        return 1;
    }
    const double *e = W[idx[0]];
    double D[3][3], A[3][4];
    int n = m - 1;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) D[i][k] = W[idx[i + 1]][k] - e[k];
    double scale = 0.0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) A[i][j] = dot3(D[i], D[j]);
        A[i][n] = -dot3(D[i], e);
        scale = fmax(scale, A[i][i]);
    }
    for (int col = 0; col < n; col++) { /* Gaussian elimination, partial pivoting */
        int piv = col;
        for (int r = col + 1; r < n; r++)
            if (fabs(A[r][col]) > fabs(A[piv][col])) piv = r;
        if (!(fabs(A[piv][col]) > 1e-14 * scale)) return 0;
        for (int k = 0; k <= n; k++) {
            double tmp = A[col][k];
            A[col][k] = A[piv][k], A[piv][k] = tmp;
        }
        for (int r = 0; r < n; r++) {
            if (r == col) continue;
            double f = A[r][col] / A[col][col];
            for (int k = col; k <= n; k++) A[r][k] -= f * A[col][k];
        }
    }
    double rest = 1.0;
    for (int i = 0; i < n; i++) {
        lam[i + 1] = A[i][n] / A[i][i];
        rest -= lam[i + 1];
    }
    lam[0] = rest;
    for (int i = 0; i < m; i++)
        if (!(lam[i] > -1e-12)) return 0;
    return 1;
}

/* Reduce the simplex W (k points) to the face nearest the origin; v = that point, a convex
   combination of the kept points (weights clamped to >= 0 and renormalised). Returns the
   number of points kept. Only faces with the newest point W[k - 1] are tried: GJK adds a
   point only when it makes progress, and then the nearest face holds it. */
static int nearest_face(double W[][3], int k, double *v) {
    double best = INFINITY, best_lam[4] = {1.0, 0, 0, 0};
    int best_idx[4] = {0, 0, 0, 0}, best_m = 1;
    for (int mask = 1 << (k - 1); mask < (1 << k); mask++) { /* those with the newest point */
        int idx[4], m = 0;
        double lam[4], x[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < k; i++)
            if (mask & (1 << i)) idx[m++] = i;
        if (!affine_nearest(W, idx, m, lam)) continue;
        for (int i = 0; i < m; i++)
            for (int c = 0; c < 3; c++) x[c] += lam[i] * W[idx[i]][c];
        double nn = dot3(x, x);
        if (nn < best) {
            best = nn, best_m = m;
            memcpy(best_idx, idx, sizeof idx);
            memcpy(best_lam, lam, sizeof lam);
        }
    }
    double kept[4][3], total = 0.0;
    for (int i = 0; i < best_m; i++) {
        best_lam[i] = fmax(best_lam[i], 0.0);
        total += best_lam[i];
        memcpy(kept[i], W[best_idx[i]], sizeof kept[i]);
    }
    v[0] = v[1] = v[2] = 0.0;
    for (int i = 0; i < best_m; i++) {
        memcpy(W[i], kept[i], sizeof kept[i]);
        for (int c = 0; c < 3; c++) v[c] += best_lam[i] / total * W[i][c];
    }
    return best_m;
}

/* Bounds lb <= dist(A, B) <= ub, refined until they decide both margins hi >= lo of a
   ladder (each either at most lb or above ub, and lo's hit decided free at 0 too), or are
   within GJK_TOLERANCE, or the origin is in D (ub = 0: touching). `u`: a first direction
   (from B towards A: the difference of their centres). */
static void gjk_bounds(Shape *A, Shape *B, double hi, double lo, const double *u, double *lb, double *ub) {
    double W[4][3], v[3], w[3], sa[3], sb[3], neg[3] = {-u[0], -u[1], -u[2]};
    if (!(dot3(u, u) > 0.0)) neg[0] = -1.0, neg[1] = neg[2] = 0.0;
    for (int c = 0; c < 3; c++) v[c] = -neg[c];
    support(A, neg, sa);
    support(B, v, sb);
    for (int c = 0; c < 3; c++) v[c] = W[0][c] = sa[c] - sb[c];
    int k = 1;
    *lb = -INFINITY;
    for (int it = 0; it < GJK_ITERATIONS; it++) {
        double vv = dot3(v, v);
        *ub = sqrt(vv); /* v is in D */
        if (!(vv > 1e-30)) {
            *ub = 0.0;
            return;
        }
        for (int c = 0; c < 3; c++) neg[c] = -v[c];
        support(A, neg, sa);
        support(B, v, sb);
        for (int c = 0; c < 3; c++) w[c] = sa[c] - sb[c];
        *lb = fmax(*lb, dot3(v, w) / *ub);
        double l = *lb, h = *ub;
        if ((l >= hi && l > 0.0) || h - l <= GJK_TOLERANCE) return;
        if (!((l < hi && hi <= h) || (l < lo && lo <= h) || (l <= 0.0 && h < lo))) return; /* decided */
        for (int i = 0; i < k; i++)
            if (W[i][0] == w[0] && W[i][1] == w[1] && W[i][2] == w[2]) return; /* no progress */
        memcpy(W[k++], w, sizeof w);
        k = nearest_face(W, k, v);
        if (k == 4) { /* the origin is (numerically) inside the tetrahedron */
            *ub = sqrt(dot3(v, v));
            return;
        }
    }
    *ub = sqrt(dot3(v, v));
}

/* At least `margin` apart (1), closer than it (-1, margin > 0 only), or undecided (0). */
static int verdict_at(double lb, double ub, double margin) {
    if (lb >= margin && lb > 0.0) return 1;
    return margin > 0.0 && ub < margin ? -1 : 0;
}

/* Robot geometry g placed by its joint (R, p) as a Shape; 0 if it has none. */
static int robot_shape(const Model *m, int g, const double *R, const double *p, Shape *s) {
    const double *row = m->shapes + 11 * g;
    int j = m->cjoint[g], first = (int)row[1];
    s->kind = (int)row[0];
    s->pts = m->verts + 3 * (Py_ssize_t)first;
    s->n = (int)row[2];
    s->warm = 0;
    s->axis_start = m->axis_start + 6 * g;
    s->adj_start = m->adj_start + first; /* into adj, which holds local indices */
    s->adj = m->adj;
    s->r = row[3], s->h = row[4];
    for (int k = 0; k < 3; k++) s->c[k] = row[5 + k], s->a[k] = row[8 + k];
    s->R = R + 9 * j, s->t = p + 3 * j;
    return s->kind != SHAPE_NONE;
}

/* Obstacle o as a Shape in its own frame (R, t: the rows of T_world_obstacle, copied into
   `frame`); 0 for a mesh (code 3: its spheres see its bounding box, coal the mesh). */
static int obstacle_shape(const double *ob, double *frame, Shape *s) {
    const double *T = ob + 4;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) frame[3 * r + c] = T[4 * r + c];
        frame[9 + r] = T[4 * r + 3];
    }
    s->R = frame, s->t = frame + 9;
    s->n = s->warm = 0, s->pts = NULL, s->adj_start = s->adj = s->axis_start = NULL;
    s->c[0] = s->c[1] = s->c[2] = 0.0;
    s->a[0] = s->a[1] = 0.0, s->a[2] = 1.0;
    int shape = (int)ob[0];
    if (shape == 0) s->kind = SHAPE_SPHERE, s->r = ob[1];
    else if (shape == 1) s->kind = SHAPE_BOX, s->a[0] = 0.5 * ob[1], s->a[1] = 0.5 * ob[2], s->a[2] = 0.5 * ob[3];
    else if (shape == 2) s->kind = SHAPE_CYLINDER, s->r = ob[1], s->h = 0.5 * ob[2];
    else return 0;
    return 1;
}

/* The checked pairs whose spheres at q come closer than `margin` (0: touching). With `out`,
   their codes are written there and counted: k for the k-th geometry pair, P + o G + g for
   geometry g against obstacle o (the scene checker's pair order, model._with_scene). With
   out NULL, 1 at the first such pair, else 0. With `lb` and `ub` as well, GJK bounds the
   distance of these pairs (gjk_bounds): those at least margin apart are left out, the others
   listed with their bounds (-inf, inf for shapes GJK does not model). */
static int uncleared(const Model *m, const double *q, double margin, double base, double *R, double *p, double *C,
                     double *Gc, int *out, double *lb, double *ub) {
    char placed[MAX_GEOMETRIES];
    int found = 0;
    Shape sa, sb;
    double frame[12];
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
                double low = -INFINITY, high = INFINITY;
                if (lb && robot_shape(m, ga, R, p, &sa) && robot_shape(m, gb, R, p, &sb)) {
                    double u[3] = {Gc[3 * ga] - Gc[3 * gb], Gc[3 * ga + 1] - Gc[3 * gb + 1], Gc[3 * ga + 2] - Gc[3 * gb + 2]};
                    sa.warm = m->warm[2 * k], sb.warm = m->warm[2 * k + 1];
                    gjk_bounds(&sa, &sb, margin, base, u, &low, &high);
                    m->warm[2 * k] = sa.warm, m->warm[2 * k + 1] = sb.warm;
                    if (verdict_at(low, high, margin) == 1) break;
                }
                if (lb) lb[found] = low, ub[found] = high;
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
                    double low = -INFINITY, high = INFINITY;
                    if (lb && robot_shape(m, (int)g, R, p, &sa) && obstacle_shape(ob, frame, &sb)) {
                        const double *x = Gc + 3 * g;
                        double u[3] = {x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
                        Py_ssize_t slot = 2 * (m->P + o * m->G + g);
                        sa.warm = m->warm[slot];
                        gjk_bounds(&sa, &sb, margin, base, u, &low, &high);
                        m->warm[slot] = sa.warm;
                        if (verdict_at(low, high, margin) == 1) break;
                    }
                    if (lb) lb[found] = low, ub[found] = high;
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
    return uncleared(m, q, margin, margin, R, p, C, Gc, NULL, NULL, NULL);
}

/* ------------------------------------------------------------------ the Checker type */
typedef struct {
    Py_buffer v;
    int held;
} Buf;

#define NBUF 16 /* the model's 15 arrays and the obstacles */

typedef struct {
    PyObject_HEAD
    Buf b[NBUF];
    Model m;
    double *work;   /* R, p, C, Gc, reach */
    double *lb, *ub; /* the listed pairs' distance bounds (uncleared) */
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
    free(c->m.warm);
    free(c->m.axis_start);
    Py_TYPE(c)->tp_free((PyObject *)c);
}

static int checker_init(Checker *c, PyObject *args, PyObject *kw) {
    PyObject *o[NBUF];
    for (int i = 0; i < NBUF; i++)
        if (c->work || c->b[i].held) {
            PyErr_SetString(PyExc_RuntimeError, "a Checker is initialised once");
            return -1;
        }
    if (!PyArg_ParseTuple(args, "OOOOOOOOOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8],
                          &o[9], &o[10], &o[11], &o[12], &o[13], &o[14], &o[15]))
        return -1;
    Buf *b = c->b;
    Model *m = &c->m;
    Py_ssize_t nj, nj2, S, S2, G, G2, P, P1, K, G1, E, G3, V, V1, A, O;
    if (take(o[0], &b[0], "d", 15, &nj, "joints") || take(o[1], &b[1], "i", 3, &nj2, "jint") ||
        take(o[2], &b[2], "d", 4, &S, "spheres") || take(o[3], &b[3], "i", 1, &S2, "sjoint") ||
        take(o[4], &b[4], "d", 4, &G, "coarse") || take(o[5], &b[5], "i", 1, &G2, "cjoint") ||
        take(o[6], &b[6], "i", 2, &P, "gpairs") || take(o[7], &b[7], "i", 1, &P1, "pair_start") ||
        take(o[8], &b[8], "i", 2, &K, "spairs") || take(o[9], &b[9], "i", 1, &G1, "geo_start") ||
        take(o[10], &b[10], "i", 1, &E, "geo_spheres") || take(o[11], &b[11], "d", 11, &G3, "shapes") ||
        take(o[12], &b[12], "d", 3, &V, "verts") || take(o[13], &b[13], "i", 1, &V1, "adj_start") ||
        take(o[14], &b[14], "i", 1, &A, "adj") || take(o[15], &b[15], "d", 20, &O, "obstacles"))
        return -1;
    if (nj != nj2 || nj < 1 || nj > MAX_JOINTS || S2 != S || G2 != G || G > MAX_GEOMETRIES || P1 != P + 1 ||
        G1 != G + 1 || G3 != G || V1 != V + 1) {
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
    m->shapes = b[11].v.buf;
    m->verts = b[12].v.buf;
    m->adj_start = b[13].v.buf;
    m->adj = b[14].v.buf;
    m->obstacles = b[15].v.buf;
    m->V = V;
    m->nj = nj;
    m->S = S;
    m->G = G;
    m->P = P;
    m->O = O;
    m->nq = chain_nq(m->jint, nj);
    if (m->nq < 0) return -1;
    if (in_range(m->sjoint, S, nj, "sjoint") || in_range(m->cjoint, G, nj, "cjoint") ||
        in_range(m->gpairs, 2 * P, G, "gpairs") || in_range(m->spairs, 2 * K, S, "spairs") ||
        in_range(m->geo_spheres, E, S, "geo_spheres") || offsets_ok(m->pair_start, P, K, "pair_start") ||
        offsets_ok(m->geo_start, G, E, "geo_start") || offsets_ok(m->adj_start, V, A, "adj_start"))
        return -1;
    for (Py_ssize_t g = 0; g < G; g++) { /* kind, first vertex, count, ... */
        const double *row = m->shapes + 11 * g;
        int kind = (int)row[0];
        if (row[0] != kind || kind < SHAPE_NONE || kind > SHAPE_CYLINDER ||
            (kind == SHAPE_POINTS && !(row[1] >= 0 && row[2] >= 1 && row[1] + row[2] <= V &&
                                       row[1] == (int)row[1] && row[2] == (int)row[2]))) {
            PyErr_Format(PyExc_ValueError, "shapes row %zd: a kind in [0, 3] and its vertices in verts", g);
            return -1;
        }
        if (kind != SHAPE_POINTS) continue;
        int first = (int)row[1], count = (int)row[2];
        for (int e = m->adj_start[first]; e < m->adj_start[first + count]; e++)
            if (m->adj[e] < 0 || m->adj[e] >= count) {
                PyErr_Format(PyExc_ValueError, "adj: shape %zd's neighbours must be among its vertices", g);
                return -1;
            }
        for (int i = first; count > 16 && i < first + count; i++) /* hill climbing needs its edges */
            if (m->adj_start[i + 1] - m->adj_start[i] < 3) {
                PyErr_Format(PyExc_ValueError, "adj: every vertex of shape %zd needs its hull edges", g);
                return -1;
            }
    }
    Py_ssize_t codes = P + O * G + 1;
    c->work = malloc((12 * nj + 3 * S + 3 * G + O + 1 + 2 * codes) * sizeof(double));
    if (!c->work) {
        PyErr_NoMemory();
        return -1;
    }
    m->warm = calloc((size_t)(2 * (P + O * G) + 1), sizeof(int)); /* per pair, per side */
    m->axis_start = calloc((size_t)(6 * G + 1), sizeof(int));
    if (!m->warm || !m->axis_start) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t g = 0; g < G; g++) { /* each shape's farthest vertices along the axes */
        const double *row = m->shapes + 11 * g;
        if ((int)row[0] != SHAPE_POINTS) continue;
        const double *pts = m->verts + 3 * (Py_ssize_t)row[1];
        for (int d = 0; d < 6; d++) {
            int axis = d / 2, best = 0;
            double sign = d % 2 ? -1.0 : 1.0;
            for (int i = 1; i < (int)row[2]; i++)
                if (sign * pts[3 * i + axis] > sign * pts[3 * best + axis]) best = i;
            m->axis_start[6 * g + d] = best;
        }
    }
    m->reach = c->work + 12 * nj + 3 * S + 3 * G;
    c->lb = m->reach + O + 1;
    c->ub = c->lb + codes;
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
        Py_BEGIN_ALLOW_THREADS; /* the buffers are this Checker's; a Checker serves one thread */
        for (Py_ssize_t i = 0; i < N; i++) flags[i] = (char)candidate(&c->m, Q + c->m.nq * i, margin, R, p, C, Gc);
        Py_END_ALLOW_THREADS;
    }
    PyBuffer_Release(&q.v);
    return out;
}

/* One configuration q (a buffer of nq float64), held in b (released by the caller). */
static int take_q(const Checker *c, PyObject *o, Buf *b) {
    Py_ssize_t N;
    if (take(o, b, "d", c->m.nq ? c->m.nq : 1, &N, "q")) return -1;
    if (N != 1) {
        PyErr_SetString(PyExc_ValueError, "q must be one configuration");
        return -1;
    }
    return 0;
}

static PyObject *checker_clear(Checker *c, PyObject *args) {
    PyObject *qo;
    double margin;
    if (!PyArg_ParseTuple(args, "Od", &qo, &margin) || parse_margin(margin)) return NULL;
    Buf q = {{0}};
    if (take_q(c, qo, &q)) {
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
    PyObject *out = NULL;
    if (take_q(c, qo, &q) || take_codes(c, po, &pairs)) goto done;
    SCRATCH(c);
    out = PyLong_FromLong(uncleared(&c->m, q.v.buf, margin, margin, R, p, C, Gc, pairs.v.buf, c->lb, c->ub));
done:
    if (q.held) PyBuffer_Release(&q.v);
    if (pairs.held) PyBuffer_Release(&pairs.v);
    return out;
}

/* The verdict at `margin` on the n listed pairs' bounds: 1 all apart, -1 one closer, 0 neither. */
static int level(const double *lb, const double *ub, int n, double margin) {
    int all = 1;
    for (int i = 0; i < n; i++) {
        int v = verdict_at(lb[i], ub[i], margin);
        if (v == -1) return -1;
        all &= v == 1;
    }
    return all;
}

/* motion._Tests.clearance's ladder at state q where the spheres and GJK decide it: returns 1
   with the margin q is certified clear by (margin, else base, else 0) and the checks that
   took (as coal's ladder counts them); 0 when coal must decide, with the codes of the n pairs
   left at `margin` in out. One pass of the spheres and GJK, at `margin`: its pairs' bounds
   decide the smaller margins too (a pair not listed is clear at `margin`, so at them). */
static int decide(const Model *m, const double *q, double margin, double base, double *R, double *p, double *C,
                  double *Gc, int *out, double *lb, double *ub, double *certified, long long *checks, int *n) {
    *n = uncleared(m, q, margin, base, R, p, C, Gc, out, lb, ub);
    int v = level(lb, ub, *n, margin);
    long long count = 1;
    if (v == 1) {
        *certified = margin, *checks = 1;
        return 1;
    }
    if (v == 0) return 0;
    if (margin > base) {
        count++;
        v = level(lb, ub, *n, base);
        if (v == 1) {
            *certified = base, *checks = count;
            return 1;
        }
        if (v == 0) return 0;
    }
    count++;
    if (level(lb, ub, *n, 0.0) == 1) {
        *certified = 0.0, *checks = count;
        return 1;
    }
    return 0; /* touching on the checking geometry: coal decides (on the meshes) */
}

static PyObject *checker_state(Checker *c, PyObject *args) {
    PyObject *qo, *po;
    double margin, base;
    if (!PyArg_ParseTuple(args, "OddO", &qo, &margin, &base, &po) || parse_margin(margin) || parse_margin(base))
        return NULL;
    Buf q = {{0}}, pairs = {{0}};
    PyObject *out = NULL;
    if (take_q(c, qo, &q) || take_codes(c, po, &pairs)) goto done;
    SCRATCH(c);
    double certified;
    long long checks;
    int n;
    if (decide(&c->m, q.v.buf, margin, base, R, p, C, Gc, pairs.v.buf, c->lb, c->ub, &certified, &checks, &n))
        out = Py_BuildValue("(OdL)", Py_True, certified, checks);
    else
        out = Py_BuildValue("(OdL)", Py_False, 0.0, (long long)n);
done:
    if (q.held) PyBuffer_Release(&q.v);
    if (pairs.held) PyBuffer_Release(&pairs.v);
    return out;
}

/* GJK's verdict on one checked pair (by code) at q: 1 at least margin apart, -1 closer, 0
   undecided (or a shape GJK does not model). For tests. */
static PyObject *checker_verdict(Checker *c, PyObject *args) {
    PyObject *qo;
    int code;
    double margin;
    if (!PyArg_ParseTuple(args, "Oid", &qo, &code, &margin) || parse_margin(margin)) return NULL;
    const Model *m = &c->m;
    if (code < 0 || code >= m->P + m->O * m->G) {
        PyErr_Format(PyExc_ValueError, "code must be in [0, %zd)", m->P + m->O * m->G);
        return NULL;
    }
    Buf q = {{0}};
    if (take_q(c, qo, &q)) {
        if (q.held) PyBuffer_Release(&q.v);
        return NULL;
    }
    double *R = c->work, *p = R + 9 * m->nj;
    chain_placements(m->joints, m->jint, m->nj, q.v.buf, R, p);
    PyBuffer_Release(&q.v);
    Shape sa, sb;
    double frame[12];
    int ok, verdict = 0;
    if (code < m->P)
        ok = robot_shape(m, m->gpairs[2 * code], R, p, &sa) && robot_shape(m, m->gpairs[2 * code + 1], R, p, &sb);
    else
        ok = robot_shape(m, (int)((code - m->P) % m->G), R, p, &sa) &&
             obstacle_shape(m->obstacles + 20 * ((code - m->P) / m->G), frame, &sb);
    if (ok) {
        double u[3] = {sa.t[0] - sb.t[0], sa.t[1] - sb.t[1], sa.t[2] - sb.t[2]}, low, high;
        gjk_bounds(&sa, &sb, margin, margin, u, &low, &high);
        verdict = verdict_at(low, high, margin);
    }
    return PyLong_FromLong(verdict);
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

/* motion.segment's bisection (breadth first), the spheres and GJK first at every state
   (decide) and the meshes through `mesh(margin, n) -> (certified margin, checks)`, which
   reads the state from `qbuf` and the codes of the n pairs left from `pairs`, only where
   those do not decide. Returns (1, 0, count) when the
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
        int n_pairs;
        if (!decide(&c->m, q, margin, rungs[0], R, p, C, Gc, pairs.v.buf, c->lb, c->ub, &certified, &checks,
                    &n_pairs)) {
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

/* The support point of robot geometry g at q along world direction u (for tests). */
static PyObject *checker_support(Checker *c, PyObject *args) {
    PyObject *qo;
    int g;
    double u[3];
    if (!PyArg_ParseTuple(args, "Oi(ddd)", &qo, &g, &u[0], &u[1], &u[2])) return NULL;
    const Model *m = &c->m;
    if (g < 0 || g >= m->G) {
        PyErr_Format(PyExc_ValueError, "geometry must be in [0, %zd)", m->G);
        return NULL;
    }
    Buf q = {{0}};
    if (take_q(c, qo, &q)) {
        if (q.held) PyBuffer_Release(&q.v);
        return NULL;
    }
    double *R = c->work, *p = R + 9 * m->nj, x[3];
    chain_placements(m->joints, m->jint, m->nj, q.v.buf, R, p);
    PyBuffer_Release(&q.v);
    Shape s;
    if (!robot_shape(m, g, R, p, &s)) Py_RETURN_NONE;
    support(&s, u, x);
    return Py_BuildValue("(ddd)", x[0], x[1], x[2]);
}

static PyMethodDef checker_methods[] = {
    {"support", (PyCFunction)checker_support, METH_VARARGS,
     "support(q, g, u) -> the point of robot geometry g farthest along u at q (None: not modelled)"},
    {"segment", (PyCFunction)checker_segment, METH_VARARGS,
     "segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh) -> (status, s, checks)"},
    {"state", (PyCFunction)checker_state, METH_VARARGS,
     "state(q, margin, base, pairs) -> (True, certified, checks), or (False, 0, n) for coal"},
    {"verdict", (PyCFunction)checker_verdict, METH_VARARGS,
     "verdict(q, code, margin) -> GJK's 1 (apart), -1 (closer) or 0 (undecided) on one pair"},
    {"uncleared", (PyCFunction)checker_uncleared, METH_VARARGS,
     "uncleared(q, margin, pairs) -> n: the codes of the n pairs the spheres and GJK leave, into pairs"},
    {"candidates", (PyCFunction)checker_candidates, METH_VARARGS,
     "candidates(Q, margin=0) -> bytearray: 1 where the spheres come closer than margin"},
    {"clear", (PyCFunction)checker_clear, METH_VARARGS,
     "clear(q, margin) -> bool: every checked sphere pair and obstacle at least margin apart"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject CheckerType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "armkit._core.spheres.Checker",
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

PyObject *armkit_init_spheres(void) {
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
