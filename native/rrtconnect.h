/* RRT-Connect in joint space (Kuffner and LaValle, 2000), as OMPL's RRTConnect runs it.
 *
 * Two trees, one rooted at the start and one at the goals (every goal a root), grown in turn:
 * a uniform sample in the joint box; the tree's nearest node (Euclidean in joint space, as
 * OMPL's RealVectorStateSpace) steps towards it by at most `range` [rad]; a free edge adds the
 * new node. Then the other tree steps from its nearest node towards the new one, again and
 * again, while its edges are free: reaching it joins the trees, and the path runs from the
 * start through the joining node to a goal. The trees then swap roles.
 *
 * The checks are the caller's, so that the algorithm is one thing here and the collision
 * model another (spheres.cpp's Checker binds them):
 *
 *   double clearance(const double *q, double need)   the margin [m] q is certified clear by
 *                                                    (the ladder's rung for `need`, or less),
 *                                                    < 0 when q is in collision
 *   bool motion(const double *a, double left, const double *b, double right)
 *                                                    the straight edge from a to b free, given
 *                                                    that a and b are certified clear by
 *                                                    left and right [m]
 *   double bound(const double *a, const double *b)   how far any point moves from a to b [m]
 *
 * Each node keeps the margin it was certified by, so the edges from it start from that
 * certificate instead of checking it again.
 *
 * Two refinements of the published algorithm, both optional (Settings):
 *   - the dynamic domain (Yershova, Jaillet, Siméon and LaValle, "Dynamic-domain RRTs",
 *     ICRA 2005), with the radius adapted as in Jaillet, Yershova, LaValle and Siméon,
 *     "Adaptive tuning of the sampling domain for dynamic-domain RRTs", IROS 2005: a node
 *     whose extension failed gets a radius (`radius`), and a sample farther than its nearest
 *     node's radius is passed over without a check. The radius grows by the factor 1 + alpha
 *     at each success from the node and shrinks by 1 - alpha, down to `min_radius`, at each
 *     failure. A node at an obstacle, whose extensions keep failing, is then extended only
 *     towards samples near it, not towards far ones across the obstacle.
 *   - balanced trees: the smaller tree keeps growing while it has at most half the other's
 *     nodes, instead of the trees taking turns.
 *
 * The random numbers are xoshiro256** (Blackman and Vigna, 2018) seeded by splitmix64, and
 * uniform doubles are its top 53 bits: the same seed gives the same plan on every platform
 * (std::uniform_real_distribution is implementation-defined).
 */
#ifndef ARMKIT_RRTCONNECT_H
#define ARMKIT_RRTCONNECT_H

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rrt {

/* xoshiro256**, seeded by splitmix64. */
class Random {
  public:
    explicit Random(uint64_t seed) {
        for (auto &s : s_) {
            seed += 0x9E3779B97F4A7C15ull;
            uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
            z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
            s = z ^ (z >> 31);
        }
    }
    uint64_t next() {
        const uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
        s_[2] ^= s_[0], s_[3] ^= s_[1], s_[1] ^= s_[2], s_[0] ^= s_[3];
        s_[2] ^= t, s_[3] = rotl(s_[3], 45);
        return result;
    }
    double uniform() { return (double)(next() >> 11) * 0x1.0p-53; } /* [0, 1) */

  private:
    static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    uint64_t s_[4];
};

/* The squared Euclidean distance of two configurations of n coordinates. */
inline double squared_distance(const double *a, const double *b, int n) {
    double d = 0.0;
    for (int k = 0; k < n; k++) d += (a[k] - b[k]) * (a[k] - b[k]);
    return d;
}

/* The search's settings: the extension step [rad] and the refinements above (radius 0: no
   dynamic domain). */
struct Settings {
    double range;
    double radius = 0.0, min_radius = 0.0, alpha = 0.0;
    bool balance = false;
};

/* One tree: its nodes' configurations (flat, n each), parents (-1: a root), margins and
   dynamic-domain radii (infinite until an extension from the node fails). */
struct Tree {
    int n;
    std::vector<double> q;
    std::vector<int> parent;
    std::vector<double> margin;
    std::vector<double> radius;

    int size() const { return (int)parent.size(); }
    const double *at(int i) const { return q.data() + (size_t)n * i; }
    int add(const double *x, int from, double certified) {
        q.insert(q.end(), x, x + n);
        parent.push_back(from);
        margin.push_back(certified);
        radius.push_back(INFINITY);
        return size() - 1;
    }
    int nearest(const double *x) const { /* a linear scan: the trees stay small */
        int best = 0;
        double top = INFINITY;
        for (int i = 0; i < size(); i++) {
            double d = squared_distance(x, at(i), n);
            if (d < top) top = d, best = i;
        }
        return best;
    }
};

enum Grown { TRAPPED, ADVANCED, REACHED };

struct Result {
    bool solved = false;
    std::vector<double> path; /* K × n, start first */
    long long iterations = 0;
    int nodes = 0;
};

template <class Clearance, class Motion, class Bound>
class Search {
  public:
    Search(int n, const double *lo, const double *hi, const Settings &settings, Clearance &clearance,
           Motion &motion, Bound &bound)
        : n_(n), lo_(lo), hi_(hi), range_(settings.range), settings_(settings), clearance_(clearance),
          motion_(motion), bound_(bound) {}

    /* Grow the trees until they join or `seconds` pass; `interrupted()` is asked now and then
       (a pending KeyboardInterrupt stops the search). Start and goals must be free, certified
       by the margins given. */
    template <class Interrupted>
    Result run(const double *start, double start_margin, const double *goals, const double *goal_margins,
               int n_goals, uint64_t seed, double seconds, Interrupted interrupted) {
        using clock = std::chrono::steady_clock;
        const auto stop = clock::now() + std::chrono::duration<double>(seconds);
        Random random(seed);
        Tree a{n_, {}, {}, {}}, b{n_, {}, {}, {}};
        a.add(start, -1, start_margin);
        for (int g = 0; g < n_goals; g++) b.add(goals + (size_t)n_ * g, -1, goal_margins[g]);
        std::vector<double> sample(n_);
        Result out;
        Tree *grow = &a, *other = &b;
        for (;; out.iterations++) {
            if ((out.iterations & 63) == 0 && (clock::now() >= stop || interrupted())) break;
            for (int k = 0; k < n_; k++) sample[k] = lo_[k] + random.uniform() * (hi_[k] - lo_[k]);
            int added, met;
            if (explore(*grow, sample.data(), &added) != TRAPPED) {
                std::vector<double> target(grow->at(added), grow->at(added) + n_);
                Grown c;
                do c = extend(*other, target.data(), &met);
                while (c == ADVANCED);
                if (c == REACHED) {
                    out.solved = true;
                    join(a, b, grow == &a ? added : met, grow == &a ? met : added, out.path);
                    break;
                }
            }
            if (!settings_.balance || 2 * grow->size() > other->size()) {
                Tree *t = grow;
                grow = other, other = t;
            }
        }
        out.nodes = a.size() + b.size();
        return out;
    }

  private:
    /* extend() towards a sample, within the dynamic domain: a sample beyond its nearest node's
       radius is passed over (TRAPPED, no check made), and the radius adapts to the outcome. */
    Grown explore(Tree &t, const double *x, int *node) {
        const Settings &s = settings_;
        int near = t.nearest(x);
        if (s.radius > 0.0 && std::sqrt(squared_distance(x, t.at(near), n_)) > t.radius[near]) return TRAPPED;
        Grown g = extend(t, x, node, near);
        if (s.radius > 0.0) {
            double &r = t.radius[near];
            if (g != TRAPPED) {
                if (r < INFINITY) r *= 1.0 + s.alpha;
            } else
                r = r < INFINITY ? std::max(r * (1.0 - s.alpha), s.min_radius) : s.radius;
        }
        return g;
    }

    /* Step from `t`'s nearest node towards x by at most range_; add the node if the edge is
       free. `node`: the node added, or the one at x already. */
    Grown extend(Tree &t, const double *x, int *node, int near = -1) {
        if (near < 0) near = t.nearest(x);
        *node = near;
        const double *y = t.at(near);
        double d = std::sqrt(squared_distance(x, y, n_));
        if (d == 0.0) return REACHED; /* x is in the tree already */
        bool reach = d <= range_;
        std::vector<double> step(x, x + n_);
        if (!reach) {
            double f = range_ / d;
            for (int k = 0; k < n_; k++) step[k] = y[k] + f * (x[k] - y[k]);
        }
        double left = t.margin[near];
        double right = clearance_(step.data(), bound_(y, step.data()) - left);
        if (right < 0.0 || !motion_(y, left, step.data(), right)) return TRAPPED;
        *node = t.add(step.data(), near, right);
        return reach ? REACHED : ADVANCED;
    }

    /* The path from a's root to node ia (= node ib of b) and on to b's root. */
    void join(const Tree &a, const Tree &b, int ia, int ib, std::vector<double> &path) const {
        std::vector<int> up;
        for (int i = ia; i >= 0; i = a.parent[i]) up.push_back(i);
        for (auto it = up.rbegin(); it != up.rend(); ++it) path.insert(path.end(), a.at(*it), a.at(*it) + n_);
        for (int i = b.parent[ib]; i >= 0; i = b.parent[i]) path.insert(path.end(), b.at(i), b.at(i) + n_);
    }

    int n_;
    const double *lo_, *hi_;
    double range_;
    Settings settings_;
    Clearance &clearance_;
    Motion &motion_;
    Bound &bound_;
};

}  // namespace rrt

#endif
