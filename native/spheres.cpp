/* The sphere model's checks in C, with GJK on the pairs the spheres do not clear.
 *
 * Optional (see CMakeLists.txt); the NumPy kernel is the reference of the sphere test. The
 * same test in float64 (the NumPy kernel runs in float32 with radii grown by FLOAT32_SLACK to
 * cover its rounding, so it flags a superset of these): per configuration, the joint
 * placements oMj = oMparent · M_j · exp(ξ_j q_j), the sphere centres R_j c + p_j, then each
 * checked geometry pair's bounding spheres first and their spheres only where those touch,
 * then each free obstacle against each geometry's bounding sphere and, where it reaches, its
 * spheres (exact signed distances to spheres, boxes and z-axis cylinders). An obstacle whose
 * world box is at least the margin from the box of all the bounding spheres is passed over
 * whole, and a bounding sphere is tested against the obstacle's box before its shape: two
 * tests that only ever skip what the exact ones would clear. A configuration is a
 * candidate at its first pair closer than the margin (0: touching). The pairs the spheres do
 * not clear go to GJK on the geometry itself (hulls, boxes, cylinders; see the GJK section),
 * which bounds their distance from both sides; only pairs it leaves undecided go to coal. In
 * the bisection, a hull vertex (a vertex of the mesh) inside a primitive obstacle decides a
 * collision without coal (vertex_inside).
 *
 *   Checker(joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, spairs,
 *           geo_start, geo_spheres, shapes, verts, adj_start, adj, obstacles)
 *                                                  the model with one scene's obstacles
 *   .candidates(Q, margin=0) -> (N,) bool          per configuration, True: a candidate
 *   .clear(q, margin) -> bool                      q's spheres at least margin from all
 *   .uncleared(q, margin, pairs) -> n              the n checked pairs neither the spheres nor
 *                                                  GJK find at least margin apart, their codes
 *                                                  written into pairs (int32)
 *   .state(q, margin, base, pairs)                 motion._Tests.clearance's ladder where the
 *                                                  spheres and GJK decide it (see decide)
 *   .segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh)
 *                                                  motion.segment's bisection (see below)
 *   .polyline(Q, weights, rungs, min_step, qbuf, pairs, mesh)
 *                                                  motion.polyline (see there)
 *   .shortcut(path, weights, seed, attempts, seconds, rungs, min_step, qbuf, pairs, mesh)
 *                                                  planning.shortcut's two passes (shortcut.h)
 *   .rrtconnect(start, goals, lo, hi, weights, step, seed, seconds, rungs, min_step, qbuf,
 *               pairs, mesh, domain=(0, 0, 0), balance=False) -> (solved, path, checks, nodes)
 *                                                  RRT-Connect (rrtconnect.h) on these checks,
 *                                                  with its dynamic domain (radius, min_radius,
 *                                                  alpha; radius 0: off) and balanced trees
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
 *
 * The binding (bottom) checks each array's dtype, shape, layout and (outputs) writability: a
 * TypeError otherwise, never a silent copy. The code checks that their sizes and indices fit
 * together (a ValueError).
 */
#include <Python.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <vector>

#include "chain.h"
#include "rrtconnect.h"
#include "shortcut.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

#define MAX_JOINTS 64
#define MAX_GEOMETRIES 1024

typedef struct {
    const double *joints, *spheres, *coarse, *obstacles, *shapes, *verts;
    double *reach; /* per obstacle, bounding_radius */
    double *box;   /* per obstacle, its axis-aligned bounding box in world axes: lo (3), hi (3) */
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

/* Signed distance from world point x to obstacle o (spheres._signed3). (std::max and std::min,
   not fmax and fmin, here and in the loops below: they inline, and every input is finite.) */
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
        double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0), oz = std::max(qz, 0.0);
        return sqrt(ox * ox + oy * oy + oz * oz) + std::min(std::max(std::max(qx, qy), qz), 0.0);
    }
    double radial = sqrt(lx * lx + ly * ly) - o[1], axial = fabs(lz) - 0.5 * o[2];
    double ro = std::max(radial, 0.0), ao = std::max(axial, 0.0);
    return sqrt(ro * ro + ao * ao) + std::min(std::max(radial, axial), 0.0);
}

/* Radius of a sphere about the obstacle's origin that holds it. */
static double bounding_radius(const double *o) {
    int shape = (int)o[0];
    if (shape == 0) return o[1];
    if (shape == 1 || shape == 3) return 0.5 * sqrt(o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    return sqrt(o[1] * o[1] + 0.25 * o[2] * o[2]);
}

/* The world axis-aligned box holding obstacle o: its centre +- |R| times its local half sides
   (a sphere's radius each way; a cylinder's radius, radius and half length). */
static void bounding_box(const double *o, double *lo, double *hi) {
    const double *T = o + 4;
    int shape = (int)o[0];
    double h[3];
    if (shape == 0) h[0] = h[1] = h[2] = o[1];
    else if (shape == 1 || shape == 3) h[0] = 0.5 * o[1], h[1] = 0.5 * o[2], h[2] = 0.5 * o[3];
    else h[0] = h[1] = o[1], h[2] = 0.5 * o[2];
    for (int r = 0; r < 3; r++) {
        double e = shape == 0 ? h[r] : fabs(T[4 * r]) * h[0] + fabs(T[4 * r + 1]) * h[1] + fabs(T[4 * r + 2]) * h[2];
        lo[r] = T[4 * r + 3] - e, hi[r] = T[4 * r + 3] + e;
    }
}

/* Is the point x within r of the box [lo, hi]? */
static int near_box(const double *x, const double *lo, const double *hi, double r) {
    double d2 = 0.0;
    for (int k = 0; k < 3; k++) {
        double e = x[k] < lo[k] ? lo[k] - x[k] : x[k] > hi[k] ? x[k] - hi[k] : 0.0;
        d2 += e * e;
    }
    return d2 < r * r;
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
        *lb = std::max(*lb, dot3(v, w) / *ub);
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

/* A collision on the meshes that needs no mesh check: a vertex of robot geometry g's hull
   inside obstacle o (a sphere, box or cylinder) by more than GJK_TOLERANCE. The hull's
   vertices are vertices of the mesh (qhull keeps extreme input points), so a point of the
   mesh's surface is inside the solid obstacle: the surface meets it, as coal finds. R, p: the
   joint placements at the state (uncleared computed them). */
static int vertex_inside(const Model *m, int g, const double *ob, const double *R, const double *p) {
    const double *row = m->shapes + 11 * g;
    if ((int)row[0] != SHAPE_POINTS || (int)ob[0] == 3) return 0;
    const double *pts = m->verts + 3 * (Py_ssize_t)row[1];
    int j = m->cjoint[g];
    double x[3];
    for (int i = 0; i < (int)row[2]; i++) {
        place(R, p, pts + 3 * i, j, x);
        if (signed_distance(ob, x) < -GJK_TOLERANCE) return 1;
    }
    return 0;
}

/* The checked pairs whose spheres at q come closer than `margin` (0: touching). With `out`,
   their codes are written there and counted: k for the k-th geometry pair, P + o G + g for
   geometry g against obstacle o (the scene checker's pair order, model._with_scene). With
   out NULL, 1 at the first such pair, else 0. With `lb` and `ub` as well, GJK bounds the
   distance of these pairs (gjk_bounds): those at least margin apart are left out, the others
   listed with their bounds (-inf, inf for shapes GJK does not model). With `stop` too, -1 as
   soon as a robot geometry's hull touches an obstacle with a vertex inside it (vertex_inside):
   q is in collision. */
static int uncleared(const Model *m, const double *q, double margin, double base, double *R, double *p, double *C,
                     double *Gc, int *out, double *lb, double *ub, int stop = 0) {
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
    double rlo[3] = {INFINITY, INFINITY, INFINITY}, rhi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (Py_ssize_t g = 0; m->O && g < m->G; g++) /* the box holding every geometry's bounding sphere */
        for (int k = 0; k < 3; k++) {
            double c = Gc[3 * g + k], r = m->coarse[4 * g + 3];
            rlo[k] = std::min(rlo[k], c - r), rhi[k] = std::max(rhi[k], c + r);
        }
    for (Py_ssize_t o = 0; o < m->O; o++) {
        const double *ob = m->obstacles + 20 * o, centre[3] = {ob[7], ob[11], ob[15]};
        const double *lo = m->box + 6 * o, *hi = lo + 3;
        int apart = 0;
        for (int k = 0; k < 3; k++) apart |= rlo[k] - margin >= hi[k] || rhi[k] + margin <= lo[k];
        if (apart) continue; /* the robot's box and the obstacle's, at least margin apart */
        for (Py_ssize_t g = 0; g < m->G; g++) {
            double Rg = m->coarse[4 * g + 3] + margin;
            if (!near_box(Gc + 3 * g, lo, hi, Rg) || !touches(Gc + 3 * g, centre, Rg + m->reach[o]))
                continue; /* far: no sqrt */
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
                        if (stop && high <= GJK_TOLERANCE && vertex_inside(m, (int)g, ob, R, p)) return -1;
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
   with the margin q is certified clear by (margin, else base, else 0; -1 for a hull vertex
   inside an obstacle, a collision) and the checks that took (as coal's ladder counts them);
   0 when coal must decide, with the codes of the n pairs
   left at `margin` in out. One pass of the spheres and GJK, at `margin`: its pairs' bounds
   decide the smaller margins too (a pair not listed is clear at `margin`, so at them). */
static int decide(const Model *m, const double *q, double margin, double base, double *R, double *p, double *C,
                  double *Gc, int *out, double *lb, double *ub, double *certified, long long *checks, int *n) {
    *n = uncleared(m, q, margin, base, R, p, C, Gc, out, lb, ub, 1);
    if (*n < 0) { /* in collision on the meshes: what coal's ladder would have found, and its count */
        *n = 0, *certified = -1.0, *checks = margin > base ? 3 : 2;
        return 1;
    }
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

/* ------------------------------------------------------------------ the binding */
template <typename T, typename Shape>
using In = nb::ndarray<const T, Shape, nb::c_contig, nb::device::cpu>;
template <typename T, typename Shape>
using Out = nb::ndarray<T, Shape, nb::c_contig, nb::device::cpu>;
using Rows = In<double, nb::ndim<2>>;
using Vec = In<double, nb::ndim<1>>;
using Ints = In<int, nb::ndim<1>>;
using Codes = Out<int, nb::ndim<1>>;

static void in_range(const int *x, size_t n, Py_ssize_t hi, const char *what) {
    for (size_t i = 0; i < n; i++)
        if (x[i] < 0 || x[i] >= hi)
            throw nb::value_error(("Checker: " + std::string(what) + " holds " + std::to_string(x[i]) +
                                   ", outside [0, " + std::to_string(hi) + ")").c_str());
}

static void offsets_ok(const int *start, size_t n, Py_ssize_t total, const char *what) {
    bool ok = start[0] == 0 && start[n] == total;
    for (size_t i = 0; ok && i < n; i++) ok = start[i + 1] >= start[i];
    if (!ok)
        throw nb::value_error(
            ("Checker: " + std::string(what) + " must rise from 0 to " + std::to_string(total)).c_str());
}

static void check_margin(double margin) {
    if (!(margin >= 0.0 && margin < 1e3))
        throw nb::value_error(("margin must be in [0, 1000) m, got " + std::to_string(margin)).c_str());
}

/* The ladder one motion check climbs, and where the meshes come in: `mesh(margin, n) ->
   (certified margin, checks)` reads the state from `q` and the codes of the n pairs left from
   `codes` (motion._Tests.meshes). */
struct Ladder {
    const double *rungs;
    size_t n_rungs;
    double min_step;
    double *q;
    int *codes;
    nb::callable *mesh;
};

/* One scene's checker: the sphere model's arrays (held, so they outlive it), the obstacles,
   and its scratch space. A Checker serves one thread at a time (armkit keeps one per thread). */
class Checker {
  public:
    Checker(In<double, nb::shape<-1, 15>> joints, In<int, nb::shape<-1, 3>> jint, In<double, nb::shape<-1, 4>> spheres,
            Ints sjoint, In<double, nb::shape<-1, 4>> coarse, Ints cjoint, In<int, nb::shape<-1, 2>> gpairs,
            Ints pair_start, In<int, nb::shape<-1, 2>> spairs, Ints geo_start, Ints geo_spheres,
            In<double, nb::shape<-1, 11>> shapes, In<double, nb::shape<-1, 3>> verts, Ints adj_start, Ints adj,
            In<double, nb::shape<-1, 20>> obstacles)
        : joints_(joints), jint_(jint), spheres_(spheres), sjoint_(sjoint), coarse_(coarse), cjoint_(cjoint),
          gpairs_(gpairs), pair_start_(pair_start), spairs_(spairs), geo_start_(geo_start),
          geo_spheres_(geo_spheres), shapes_(shapes), verts_(verts), adj_start_(adj_start), adj_(adj),
          obstacles_(obstacles) {
        Py_ssize_t nj = joints.shape(0), S = spheres.shape(0), G = coarse.shape(0), P = gpairs.shape(0),
                   K = spairs.shape(0), E = geo_spheres.shape(0), V = verts.shape(0), A = adj.shape(0),
                   O = obstacles.shape(0);
        if ((Py_ssize_t)jint.shape(0) != nj || nj < 1 || nj > MAX_JOINTS || (Py_ssize_t)sjoint.shape(0) != S ||
            (Py_ssize_t)cjoint.shape(0) != G || G > MAX_GEOMETRIES || (Py_ssize_t)pair_start.shape(0) != P + 1 ||
            (Py_ssize_t)geo_start.shape(0) != G + 1 || (Py_ssize_t)shapes.shape(0) != G ||
            (Py_ssize_t)adj_start.shape(0) != V + 1)
            throw nb::value_error("Checker: the sphere model's arrays do not fit together");
        Model *m = &m_;
        m->joints = joints.data(), m->jint = jint.data(), m->spheres = spheres.data();
        m->sjoint = sjoint.data(), m->coarse = coarse.data(), m->cjoint = cjoint.data();
        m->gpairs = gpairs.data(), m->pair_start = pair_start.data(), m->spairs = spairs.data();
        m->geo_start = geo_start.data(), m->geo_spheres = geo_spheres.data(), m->shapes = shapes.data();
        m->verts = verts.data(), m->adj_start = adj_start.data(), m->adj = adj.data();
        m->obstacles = obstacles.data();
        m->nj = nj, m->S = S, m->G = G, m->P = P, m->O = O, m->V = V;
        m->nq = chain_nq(m->jint, nj);
        if (m->nq < 0) throw nb::python_error();
        in_range(m->sjoint, S, nj, "sjoint");
        in_range(m->cjoint, G, nj, "cjoint");
        in_range(m->gpairs, 2 * P, G, "gpairs");
        in_range(m->spairs, 2 * K, S, "spairs");
        in_range(m->geo_spheres, E, S, "geo_spheres");
        offsets_ok(m->pair_start, P, K, "pair_start");
        offsets_ok(m->geo_start, G, E, "geo_start");
        offsets_ok(m->adj_start, V, A, "adj_start");
        for (Py_ssize_t g = 0; g < G; g++) check_shape(g);
        codes_ = P + O * G;
        work_.assign((size_t)(12 * nj + 3 * S + 3 * G + O + 1 + 2 * (codes_ + 1) + 6 * O), 0.0);
        warm_.assign((size_t)(2 * codes_ + 1), 0); /* per pair, per side */
        axis_start_.assign((size_t)(6 * G + 1), 0);
        m->warm = warm_.data();
        m->axis_start = axis_start_.data();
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
        R_ = work_.data(), p_ = R_ + 9 * nj, C_ = p_ + 3 * nj, Gc_ = C_ + 3 * S;
        m->reach = Gc_ + 3 * G;
        lb_ = m->reach + O + 1;
        ub_ = lb_ + codes_ + 1;
        m->box = ub_ + codes_ + 1;
        for (Py_ssize_t k = 0; k < O; k++) {
            m->reach[k] = bounding_radius(m->obstacles + 20 * k);
            bounding_box(m->obstacles + 20 * k, m->box + 6 * k, m->box + 6 * k + 3);
        }
    }

    /* (N,) bool, a row of Q (N, nq) each: true where the spheres come closer than margin. */
    nb::ndarray<nb::numpy, bool, nb::ndim<1>> candidates(Rows Q, double margin) {
        check_margin(margin);
        need_q(Q.shape(1), "Q must be (N, nq)");
        size_t N = Q.shape(0);
        bool *flags = new bool[N ? N : 1];
        nb::capsule owner(flags, [](void *p) noexcept { delete[] static_cast<bool *>(p); });
        const double *q = Q.data();
        {
            nb::gil_scoped_release nogil; /* reads Q (held by the caller) and this Checker's scratch */
            for (size_t i = 0; i < N; i++) flags[i] = candidate(&m_, q + m_.nq * i, margin, R_, p_, C_, Gc_) != 0;
        }
        return nb::ndarray<nb::numpy, bool, nb::ndim<1>>(flags, {N}, owner);
    }

    bool clear(Vec q, double margin) {
        check_margin(margin);
        return !candidate(&m_, one(q), margin, R_, p_, C_, Gc_);
    }

    int uncleared(Vec q, double margin, Codes pairs) {
        check_margin(margin);
        return ::uncleared(&m_, one(q), margin, margin, R_, p_, C_, Gc_, codes(pairs), lb_, ub_);
    }

    nb::tuple state(Vec q, double margin, double base, Codes pairs) {
        check_margin(margin);
        check_margin(base);
        double certified;
        long long checks;
        int n;
        if (decide(&m_, one(q), margin, base, R_, p_, C_, Gc_, codes(pairs), lb_, ub_, &certified, &checks, &n))
            return nb::make_tuple(true, certified, checks);
        return nb::make_tuple(false, 0.0, (long long)n);
    }

    int verdict(Vec q, int code, double margin) {
        check_margin(margin);
        const Model *m = &m_;
        if (code < 0 || code >= codes_)
            throw nb::value_error(("code must be in [0, " + std::to_string(codes_) + ")").c_str());
        chain_placements(m->joints, m->jint, m->nj, one(q), R_, p_);
        Shape sa, sb;
        double frame[12];
        int ok;
        if (code < m->P)
            ok = robot_shape(m, m->gpairs[2 * code], R_, p_, &sa) &&
                 robot_shape(m, m->gpairs[2 * code + 1], R_, p_, &sb);
        else
            ok = robot_shape(m, (int)((code - m->P) % m->G), R_, p_, &sa) &&
                 obstacle_shape(m->obstacles + 20 * ((code - m->P) / m->G), frame, &sb);
        if (!ok) return 0;
        double u[3] = {sa.t[0] - sb.t[0], sa.t[1] - sb.t[1], sa.t[2] - sb.t[2]}, low, high;
        gjk_bounds(&sa, &sb, margin, margin, u, &low, &high);
        return verdict_at(low, high, margin);
    }

    nb::object support(Vec q, int g, std::array<double, 3> u) {
        if (g < 0 || g >= m_.G)
            throw nb::value_error(("geometry must be in [0, " + std::to_string(m_.G) + ")").c_str());
        chain_placements(m_.joints, m_.jint, m_.nj, one(q), R_, p_);
        Shape s;
        if (!robot_shape(&m_, g, R_, p_, &s)) return nb::none();
        double x[3];
        ::support(&s, u.data(), x);
        return nb::make_tuple(x[0], x[1], x[2]);
    }

    nb::tuple segment(Vec a, Vec b, double moved, Vec rungs, double min_step, double left, double right,
                      Out<double, nb::ndim<1>> qbuf, Codes pairs, nb::callable mesh);
    nb::tuple polyline(Rows Q, Vec weights, Vec rungs, double min_step, Out<double, nb::ndim<1>> qbuf, Codes pairs,
                       nb::callable mesh);
    nb::tuple shortcut(Rows path, Vec weights, uint64_t seed, int attempts, double seconds, Vec rungs, double min_step,
                       Out<double, nb::ndim<1>> qbuf, Codes pairs, nb::callable mesh);
    nb::tuple rrtconnect(Vec start, Rows goals, Vec lo, Vec hi, Vec weights, double step, uint64_t seed,
                         double seconds, Vec rungs, double min_step, Out<double, nb::ndim<1>> qbuf, Codes pairs,
                         nb::callable mesh, std::array<double, 3> domain, bool balance);

  private:
    double certify(const Ladder &L, double need, long long *count);
    int bisect(const Ladder &L, const double *qa, const double *qb, double moved, double left0, double right0,
               double *s, long long *count);
    Ladder ladder_of(Vec &rungs, double min_step, Out<double, nb::ndim<1>> &qbuf, Codes &pairs,
                            nb::callable &mesh);

    void check_shape(Py_ssize_t g) const { /* kind, first vertex, count, ... */
        const Model *m = &m_;
        const double *row = m->shapes + 11 * g;
        int kind = (int)row[0];
        if (row[0] != kind || kind < SHAPE_NONE || kind > SHAPE_CYLINDER ||
            (kind == SHAPE_POINTS && !(row[1] >= 0 && row[2] >= 1 && row[1] + row[2] <= m->V &&
                                       row[1] == (int)row[1] && row[2] == (int)row[2])))
            throw nb::value_error(("Checker: shapes row " + std::to_string(g) +
                                   ": a kind in [0, 3] and its vertices in verts").c_str());
        if (kind != SHAPE_POINTS) return;
        int first = (int)row[1], count = (int)row[2];
        for (int e = m->adj_start[first]; e < m->adj_start[first + count]; e++)
            if (m->adj[e] < 0 || m->adj[e] >= count)
                throw nb::value_error(("Checker: adj: shape " + std::to_string(g) +
                                       "'s neighbours must be among its vertices").c_str());
        for (int i = first; count > 16 && i < first + count; i++) /* hill climbing needs its edges */
            if (m->adj_start[i + 1] - m->adj_start[i] < 3)
                throw nb::value_error(("Checker: adj: every vertex of shape " + std::to_string(g) +
                                       " needs its hull edges").c_str());
    }

    void need_q(size_t n, const char *what) const {
        if ((Py_ssize_t)n != m_.nq) throw nb::value_error((std::string(what) + ", nq = " + std::to_string(m_.nq)).c_str());
    }

    const double *one(const Vec &q) const {
        need_q(q.shape(0), "q must be one configuration (nq,)");
        return q.data();
    }

    int *codes(Codes &pairs) const {
        if ((Py_ssize_t)pairs.shape(0) < codes_)
            throw nb::value_error(
                ("pairs must be a writable int32 array of at least " + std::to_string(codes_) + " items").c_str());
        return pairs.data();
    }

    Model m_{};
    /* the arrays the model points into, held */
    In<double, nb::shape<-1, 15>> joints_;
    In<int, nb::shape<-1, 3>> jint_;
    In<double, nb::shape<-1, 4>> spheres_;
    Ints sjoint_;
    In<double, nb::shape<-1, 4>> coarse_;
    Ints cjoint_;
    In<int, nb::shape<-1, 2>> gpairs_;
    Ints pair_start_;
    In<int, nb::shape<-1, 2>> spairs_;
    Ints geo_start_, geo_spheres_;
    In<double, nb::shape<-1, 11>> shapes_;
    In<double, nb::shape<-1, 3>> verts_;
    Ints adj_start_, adj_;
    In<double, nb::shape<-1, 20>> obstacles_;
    Py_ssize_t codes_ = 0; /* P + O G: a code per checked pair */
    std::vector<double> work_; /* R, p, C, Gc, reach, lb, ub */
    std::vector<int> warm_, axis_start_;
    double *R_ = nullptr, *p_ = nullptr, *C_ = nullptr, *Gc_ = nullptr, *lb_ = nullptr, *ub_ = nullptr;
};

/* motion._Tests.margin: the ladder's rung that certifies `need`, or a halving of the base. */
static double ladder(const double *rungs, size_t n_rungs, double need, double min_step) {
    if (need >= rungs[0]) {
        for (size_t i = 0; i < n_rungs; i++)
            if (rungs[i] > need) return rungs[i];
        return rungs[n_rungs - 1];
    }
    double margin = rungs[0];
    while (margin * 0.5 > need && margin > min_step) margin *= 0.5;
    return margin;
}

struct Interval {
    double lo, hi, left, right;
};

/* The margin state L.q is certified clear by, at the rung for `need` (motion._Tests.clearance):
   the spheres and GJK, and coal on the pairs they leave. Adds the checks made to `count`. */
double Checker::certify(const Ladder &L, double need, long long *count) {
    double margin = ladder(L.rungs, L.n_rungs, need, L.min_step), certified;
    long long checks;
    int n_pairs;
    if (!decide(&m_, L.q, margin, L.rungs[0], R_, p_, C_, Gc_, L.codes, lb_, ub_, &certified, &checks, &n_pairs)) {
        nb::tuple res = nb::cast<nb::tuple>((*L.mesh)(margin, n_pairs));
        certified = nb::cast<double>(res[0]);
        checks = nb::cast<long long>(res[1]);
    }
    *count += checks;
    return certified;
}

/* motion.segment's bisection (breadth first) from qa to qb, whose ends are certified clear by
   left0 and right0; `moved` bounds the motion of any point over it [m]. Returns 1 when the
   segment is certified free, 0 for a collision at *s, 2 for a motion still grazing below
   min_step at *s. */
int Checker::bisect(const Ladder &L, const double *qa, const double *qb, double moved, double left0, double right0,
                    double *s, long long *count) {
    double d[MAX_JOINTS];
    for (Py_ssize_t i = 0; i < m_.nq; i++) d[i] = qb[i] - qa[i];
    std::deque<Interval> queue{{0.0, 1.0, left0, right0}};
    while (!queue.empty()) {
        Interval iv = queue.front();
        queue.pop_front();
        double m = (iv.hi - iv.lo) * moved;
        if (iv.left + iv.right > m) continue;
        double mid = 0.5 * (iv.lo + iv.hi);
        for (Py_ssize_t i = 0; i < m_.nq; i++) L.q[i] = qa[i] + mid * d[i];
        double certified = certify(L, 0.5 * m, count);
        *s = mid;
        if (certified < 0.0) return 0;
        if (certified == 0.0 && m < L.min_step) return 2;
        queue.push_back({iv.lo, mid, iv.left, certified});
        queue.push_back({mid, iv.hi, certified, iv.right});
    }
    return 1;
}

Ladder Checker::ladder_of(Vec &rungs, double min_step, Out<double, nb::ndim<1>> &qbuf, Codes &pairs,
                          nb::callable &mesh) {
    need_q(qbuf.shape(0), "qbuf must be one configuration (nq,)");
    if (rungs.shape(0) < 1 || !(min_step > 0.0)) throw nb::value_error("at least one rung, and min_step > 0");
    return Ladder{rungs.data(), rungs.shape(0), min_step, qbuf.data(), codes(pairs), &mesh};
}

/* motion.segment's bisection, the spheres and GJK first at every state and the meshes only
   where those do not decide. Returns (1, 0, count) when the segment is certified free, (0, s,
   count) for a collision at s, (2, s, count) for a motion still grazing below min_step at s. */
nb::tuple Checker::segment(Vec a, Vec b, double moved, Vec rungs, double min_step, double left, double right,
                           Out<double, nb::ndim<1>> qbuf, Codes pairs, nb::callable mesh) {
    const double *qa = one(a), *qb = one(b);
    if (!(moved >= 0.0)) throw nb::value_error("segment: moved must be >= 0");
    Ladder L = ladder_of(rungs, min_step, qbuf, pairs, mesh);
    double s = 0.0;
    long long count = 0;
    int status = bisect(L, qa, qb, moved, left, right, &s, &count);
    return nb::make_tuple(status, status == 1 ? 0.0 : s, count);
}

/* How far any point moves from a to b [m]: weights · |b - a| (motion.py's bound). */
static double motion_bound(const double *w, const double *a, const double *b, int n) {
    double m = 0.0;
    for (int k = 0; k < n; k++) m += w[k] * std::fabs(b[k] - a[k]);
    return m;
}

/* A (K, n) NumPy array owning a copy of the K n values of `rows`. */
static nb::ndarray<nb::numpy, double, nb::ndim<2>> owned_rows(const std::vector<double> &rows, int n) {
    size_t K = rows.size() / n;
    double *out = new double[K * n + 1];
    std::copy(rows.begin(), rows.end(), out);
    nb::capsule owner(out, [](void *p) noexcept { delete[] static_cast<double *>(p); });
    return nb::ndarray<nb::numpy, double, nb::ndim<2>>(out, {K, (size_t)n}, owner);
}

/* motion.polyline: is the polyline through the states Q (K, nq) free? Each state is checked
   at the ladder's rung for half the motion bound of its longer neighbouring segment (what
   certifies both), and only the segments whose end margins do not certify them are bisected.
   Returns (free, checks). */
nb::tuple Checker::polyline(Rows Q, Vec weights, Vec rungs, double min_step, Out<double, nb::ndim<1>> qbuf,
                            Codes pairs, nb::callable mesh) {
    need_q(Q.shape(1), "Q must be (K, nq)");
    need_q(weights.shape(0), "weights must be (nq,)");
    Ladder L = ladder_of(rungs, min_step, qbuf, pairs, mesh);
    const int n = (int)m_.nq;
    const double *w = weights.data(), *X = Q.data();
    size_t K = Q.shape(0);
    long long count = 0;
    std::vector<double> cleared(K), moved(K ? K - 1 : 0);
    for (size_t k = 0; k + 1 < K; k++) moved[k] = motion_bound(w, X + n * k, X + n * (k + 1), n);
    for (size_t k = 0; k < K; k++) {
        double need = 0.5 * std::max(k ? moved[k - 1] : 0.0, k + 1 < K ? moved[k] : 0.0);
        std::memcpy(L.q, X + n * k, sizeof(double) * n);
        cleared[k] = certify(L, need, &count);
        if (cleared[k] < 0.0) return nb::make_tuple(false, count);
    }
    for (size_t k = 0; k + 1 < K; k++) {
        const double *a = X + n * k, *b = X + n * (k + 1);
        double s;
        if (cleared[k] + cleared[k + 1] > moved[k]) continue;
        if (bisect(L, a, b, moved[k], cleared[k], cleared[k + 1], &s, &count) != 1)
            return nb::make_tuple(false, count);
    }
    return nb::make_tuple(true, count);
}

/* planning.shortcut on this checker (shortcut.h): greedy string pulling, then `attempts`
   random shortcuts drawn from `seed`, every new edge certified by the bisection from
   uncertified ends, as motion.segment(ends=False) does. No new edge is tried after `seconds`
   (each counts as blocked). Returns (path (K', nq), checks). */
nb::tuple Checker::shortcut(Rows path, Vec weights, uint64_t seed, int attempts, double seconds, Vec rungs,
                            double min_step, Out<double, nb::ndim<1>> qbuf, Codes pairs, nb::callable mesh) {
    need_q(path.shape(1), "path must be (K, nq)");
    need_q(weights.shape(0), "weights must be (nq,)");
    if (path.shape(0) < 1 || attempts < 0) throw nb::value_error("shortcut: at least one waypoint, attempts >= 0");
    Ladder L = ladder_of(rungs, min_step, qbuf, pairs, mesh);
    const int n = (int)m_.nq;
    const double *w = weights.data();
    using clock = std::chrono::steady_clock;
    const auto stop = clock::now() + std::chrono::duration<double>(seconds);
    long long count = 0;
    auto free = [&](const double *a, const double *b) {
        if (clock::now() > stop) return false;
        double s;
        return bisect(L, a, b, motion_bound(w, a, b, n), 0.0, 0.0, &s, &count) == 1;
    };
    std::vector<double> way(path.data(), path.data() + path.shape(0) * n);
    way = shortcut::greedy(way, n, free);
    rrt::Random random(seed);
    shortcut::shortcuts(way, n, free, random, attempts, [&] { return clock::now() > stop; });
    return nb::make_tuple(owned_rows(way, n), count);
}

/* RRT-Connect (rrtconnect.h) on this checker: the states and edges checked as motion.segment
   checks them, with the same ladder. `weights` (nq,): the motion bound is weights · |Δq|;
   `lo`, `hi`: the joint box sampled; `step`: the extension step [rad]. Start and goals must
   be free (the caller checks them). Returns (solved, path (K, nq), checks, nodes). */
nb::tuple Checker::rrtconnect(Vec start, Rows goals, Vec lo, Vec hi, Vec weights, double step, uint64_t seed,
                              double seconds, Vec rungs, double min_step, Out<double, nb::ndim<1>> qbuf, Codes pairs,
                              nb::callable mesh, std::array<double, 3> domain, bool balance) {
    const double *qs = one(start);
    need_q(goals.shape(1), "goals must be (G, nq)");
    need_q(lo.shape(0), "lo must be (nq,)");
    need_q(hi.shape(0), "hi must be (nq,)");
    need_q(weights.shape(0), "weights must be (nq,)");
    if (goals.shape(0) < 1 || !(step > 0.0) || !(seconds >= 0.0))
        throw nb::value_error("rrtconnect: at least one goal, step > 0 and seconds >= 0");
    rrt::Settings settings{step, domain[0], domain[1], domain[2], balance};
    if (!(settings.radius >= 0.0 && settings.min_radius >= 0.0 && settings.alpha >= 0.0 && settings.alpha < 1.0))
        throw nb::value_error("rrtconnect: domain (radius, min_radius, alpha) >= 0, alpha < 1");
    Ladder L = ladder_of(rungs, min_step, qbuf, pairs, mesh);
    const int n = (int)m_.nq;
    const double *w = weights.data();
    long long count = 0;
    auto bound = [&](const double *x, const double *y) { return motion_bound(w, x, y, n); };
    auto clearance = [&](const double *x, double need) {
        if (x != L.q) std::memcpy(L.q, x, sizeof(double) * n);
        return certify(L, need, &count);
    };
    auto motion = [&](const double *x, double left, const double *y, double right) {
        double s;
        return bisect(L, x, y, bound(x, y), left, right, &s, &count) == 1;
    };
    /* the ends' certified margins, at the largest rung they clear */
    double start_margin = clearance(qs, INFINITY);
    size_t G = goals.shape(0);
    std::vector<double> goal_margins(G);
    for (size_t g = 0; g < G; g++) goal_margins[g] = clearance(goals.data() + n * g, INFINITY);
    if (start_margin < 0.0) throw nb::value_error("rrtconnect: the start is in collision");
    for (double gm : goal_margins)
        if (gm < 0.0) throw nb::value_error("rrtconnect: a goal is in collision");
    rrt::Search<decltype(clearance), decltype(motion), decltype(bound)> search(n, lo.data(), hi.data(), settings,
                                                                               clearance, motion, bound);
    auto interrupted = [] { return PyErr_CheckSignals() != 0; };
    rrt::Result r = search.run(qs, start_margin, goals.data(), goal_margins.data(), (int)G, seed, seconds,
                               interrupted);
    if (PyErr_Occurred()) throw nb::python_error();
    return nb::make_tuple(r.solved, owned_rows(r.path, n), count, r.nodes);
}

}  // namespace

void bind_spheres(nb::module_ m) {
    m.doc() = "The sphere-model collision checks, with GJK on the pairs the spheres do not clear.";
    nb::class_<Checker>(m, "Checker",
                        "Checker(joints, jint, spheres, sjoint, coarse, cjoint, gpairs, pair_start, spairs, "
                        "geo_start, geo_spheres, shapes, verts, adj_start, adj, obstacles): a sphere model with "
                        "one scene's obstacles")
        .def(nb::init<In<double, nb::shape<-1, 15>>, In<int, nb::shape<-1, 3>>, In<double, nb::shape<-1, 4>>, Ints,
                      In<double, nb::shape<-1, 4>>, Ints, In<int, nb::shape<-1, 2>>, Ints, In<int, nb::shape<-1, 2>>,
                      Ints, Ints, In<double, nb::shape<-1, 11>>, In<double, nb::shape<-1, 3>>, Ints, Ints,
                      In<double, nb::shape<-1, 20>>>(),
             "joints"_a.noconvert(), "jint"_a.noconvert(), "spheres"_a.noconvert(), "sjoint"_a.noconvert(),
             "coarse"_a.noconvert(), "cjoint"_a.noconvert(), "gpairs"_a.noconvert(), "pair_start"_a.noconvert(),
             "spairs"_a.noconvert(), "geo_start"_a.noconvert(), "geo_spheres"_a.noconvert(), "shapes"_a.noconvert(),
             "verts"_a.noconvert(), "adj_start"_a.noconvert(), "adj"_a.noconvert(), "obstacles"_a.noconvert())
        .def("candidates", &Checker::candidates, "Q"_a.noconvert(), "margin"_a = 0.0,
             "candidates(Q, margin=0) -> (N,) bool: True where the spheres come closer than margin")
        .def("clear", &Checker::clear, "q"_a.noconvert(), "margin"_a,
             "clear(q, margin) -> bool: every checked sphere pair and obstacle at least margin apart")
        .def("uncleared", &Checker::uncleared, "q"_a.noconvert(), "margin"_a, "pairs"_a.noconvert(),
             "uncleared(q, margin, pairs) -> n: the codes of the n pairs the spheres and GJK leave, into pairs")
        .def("state", &Checker::state, "q"_a.noconvert(), "margin"_a, "base"_a, "pairs"_a.noconvert(),
             "state(q, margin, base, pairs) -> (True, certified, checks), or (False, 0, n) for coal")
        .def("verdict", &Checker::verdict, "q"_a.noconvert(), "code"_a, "margin"_a,
             "verdict(q, code, margin) -> GJK's 1 (apart), -1 (closer) or 0 (undecided) on one pair")
        .def("support", &Checker::support, "q"_a.noconvert(), "g"_a, "u"_a,
             "support(q, g, u) -> the point of robot geometry g farthest along u at q (None: not modelled)")
        .def("segment", &Checker::segment, "a"_a.noconvert(), "b"_a.noconvert(), "moved"_a, "rungs"_a.noconvert(),
             "min_step"_a, "left"_a, "right"_a, "qbuf"_a.noconvert(), "pairs"_a.noconvert(), "mesh"_a,
             "segment(a, b, moved, rungs, min_step, left, right, qbuf, pairs, mesh) -> (status, s, checks)")
        .def("polyline", &Checker::polyline, "Q"_a.noconvert(), "weights"_a.noconvert(), "rungs"_a.noconvert(),
             "min_step"_a, "qbuf"_a.noconvert(), "pairs"_a.noconvert(), "mesh"_a,
             "polyline(Q, weights, rungs, min_step, qbuf, pairs, mesh) -> (free, checks)")
        .def("shortcut", &Checker::shortcut, "path"_a.noconvert(), "weights"_a.noconvert(), "seed"_a, "attempts"_a,
             "seconds"_a, "rungs"_a.noconvert(), "min_step"_a, "qbuf"_a.noconvert(), "pairs"_a.noconvert(), "mesh"_a,
             "shortcut(path, weights, seed, attempts, seconds, rungs, min_step, qbuf, pairs, mesh) -> (path, checks)")
        .def("rrtconnect", &Checker::rrtconnect, "start"_a.noconvert(), "goals"_a.noconvert(), "lo"_a.noconvert(),
             "hi"_a.noconvert(), "weights"_a.noconvert(), "step"_a, "seed"_a, "seconds"_a, "rungs"_a.noconvert(),
             "min_step"_a, "qbuf"_a.noconvert(), "pairs"_a.noconvert(), "mesh"_a,
             "domain"_a = std::array<double, 3>{0.0, 0.0, 0.0}, "balance"_a = false,
             "rrtconnect(start, goals, lo, hi, weights, step, seed, seconds, rungs, min_step, qbuf, pairs, mesh, "
             "domain=(0, 0, 0), balance=False) -> (solved, path (K, nq), checks, nodes)");
}
