/* Path shortcutting, as armkit/planning/shortcut.py does it (that module says why these two).
 *
 *   greedy     string pulling: from the first waypoint, jump to the farthest later waypoint
 *              the straight edge reaches, and repeat from there;
 *   shortcuts  `attempts` random shortcuts (Geraerts and Overmars, 2007): two points drawn
 *              uniformly by arc length, joined by a straight edge where it is free and shorter.
 *
 * A path is K waypoints of n coordinates, flat. `free(a, b)` is the caller's edge check.
 * The random numbers are rrt::Random's (rrtconnect.h), so the same seed gives the same path.
 */
#ifndef ARMKIT_SHORTCUT_H
#define ARMKIT_SHORTCUT_H

#include <algorithm>
#include <cmath>
#include <vector>

#include "rrtconnect.h"

namespace shortcut {

inline double distance(const double *a, const double *b, int n) { return std::sqrt(rrt::squared_distance(a, b, n)); }

/* The waypoints string pulling keeps (the first and last always). */
template <class Free>
std::vector<double> greedy(const std::vector<double> &path, int n, Free &free) {
    int last = (int)(path.size() / n) - 1;
    std::vector<double> out(path.begin(), path.begin() + n);
    for (int i = 0; i < last;) {
        int j = last;
        while (j > i + 1 && !free(&path[(size_t)n * i], &path[(size_t)n * j])) j--;
        out.insert(out.end(), path.begin() + (size_t)n * j, path.begin() + (size_t)n * (j + 1));
        i = j;
    }
    return out;
}

/* Drop waypoints equal (within tol) to the one before them. */
inline void dedupe(std::vector<double> &path, int n, double tol = 1e-9) {
    std::vector<double> out(path.begin(), path.begin() + n);
    for (size_t k = 1; k < path.size() / n; k++)
        if (distance(&path[n * k], &out[out.size() - n], n) > tol)
            out.insert(out.end(), path.begin() + n * k, path.begin() + n * (k + 1));
    path.swap(out);
}

/* `attempts` random shortcuts; each draw takes two numbers from `random`. `stop()` ends them
   early (the path keeps the edges it has). */
template <class Free, class Stop>
void shortcuts(std::vector<double> &path, int n, Free &free, rrt::Random &random, int attempts, Stop stop) {
    std::vector<double> arc, a(n), b(n);
    for (int attempt = 0; attempt < attempts && path.size() / n >= 3 && !stop(); attempt++) {
        size_t K = path.size() / n;
        arc.assign(1, 0.0);
        for (size_t k = 0; k + 1 < K; k++) arc.push_back(arc.back() + distance(&path[n * k], &path[n * (k + 1)], n));
        double t0 = random.uniform() * arc.back(), t1 = random.uniform() * arc.back();
        if (t1 < t0) std::swap(t0, t1);
        /* the segment each lies on: the last arc length at or below it */
        size_t i = std::upper_bound(arc.begin(), arc.end(), t0) - arc.begin() - 1;
        size_t j = std::upper_bound(arc.begin(), arc.end(), t1) - arc.begin() - 1;
        i = std::min(i, K - 2), j = std::min(j, K - 2); /* t at the very end rounds onto it */
        if (j <= i) continue; /* both on one segment: nothing to gain */
        for (int side = 0; side < 2; side++) {
            size_t s = side ? j : i;
            double t = side ? t1 : t0, span = arc[s + 1] - arc[s], u = span > 0.0 ? (t - arc[s]) / span : 0.0;
            double *x = side ? b.data() : a.data();
            for (int k = 0; k < n; k++) x[k] = path[n * s + k] + u * (path[n * (s + 1) + k] - path[n * s + k]);
        }
        if (distance(a.data(), b.data(), n) >= t1 - t0 - 1e-9 || !free(a.data(), b.data())) continue;
        std::vector<double> out(path.begin(), path.begin() + n * (i + 1));
        out.insert(out.end(), a.begin(), a.end());
        out.insert(out.end(), b.begin(), b.end());
        out.insert(out.end(), path.begin() + n * (j + 1), path.end());
        path.swap(out);
        dedupe(path, n);
    }
}

}  // namespace shortcut

#endif
