/* The inner loops of armkit.navigation's grid searches: A* and D* Lite.
 *
 * Optional: the build compiles this file when a C compiler is there (see CMakeLists.txt);
 * without it armkit uses the pure-Python loops of astar.py and dstar_lite.py, which are the
 * reference: the same moves, costs, keys and tie-breaking, so both give the same paths (the
 * tests compare them cell by cell on random maps).
 *
 * Cells are flat indices of a grid framed by one occupied cell (navigation.grid.padded_free):
 * cell (x, y) is (y + 1) * W + x + 1 with W the padded row width, its eight neighbours are at
 * fixed offsets, and no neighbour of a free cell lies outside the array. `open_` is one byte per
 * cell, non-zero where free. Moves follow grid.MOVES: four straight steps of cost 1, then four
 * diagonal ones of cost sqrt 2, a diagonal only when both cells beside it are free (no corner
 * cutting). Priority queues are binary heaps of (a, b, u) compared lexicographically, as
 * Python's heapq compares the tuples of the Python loops. The binding (bottom) takes `free` as
 * any buffer of bytes (a bytearray, bytes or uint8 array), holding it while D* Lite reads it.
 */
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

const int MDX[8] = {1, -1, 0, 0, 1, 1, -1, -1};
const int MDY[8] = {0, 0, 1, -1, 1, -1, 1, -1};

/* ------------------------------------------------------------------ binary heap */
struct Entry {
    double a, b;
    ptrdiff_t u;
};

bool entry_less(const Entry &x, const Entry &y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.u < y.u;
}

struct Heap {
    std::vector<Entry> e;
    bool empty() const { return e.empty(); }
    void push(double a, double b, ptrdiff_t u) {
        size_t i = e.size();
        e.push_back({a, b, u});
        Entry x = e[i];
        while (i > 0) {
            size_t p = (i - 1) / 2;
            if (!entry_less(x, e[p])) break;
            e[i] = e[p];
            i = p;
        }
        e[i] = x;
    }
    Entry pop() { /* the smallest entry; not empty */
        Entry top = e[0], x = e.back();
        e.pop_back();
        size_t i = 0, n = e.size();
        for (;;) {
            size_t c = 2 * i + 1;
            if (c >= n) break;
            if (c + 1 < n && entry_less(e[c + 1], e[c])) c++;
            if (!entry_less(e[c], x)) break;
            e[i] = e[c];
            i = c;
        }
        if (n) e[i] = x;
        return top;
    }
};

/* ------------------------------------------------------------------ grid helpers */
struct Moves {
    ptrdiff_t W, off[8];
    double cost[8], r2m1;
    explicit Moves(ptrdiff_t W_ = 0) : W(W_) {
        for (int k = 0; k < 8; k++) {
            off[k] = MDY[k] * W + MDX[k];
            cost[k] = k < 4 ? 1.0 : std::sqrt(2.0); /* math.hypot(1, 1) == math.sqrt(2.0) */
        }
        r2m1 = std::sqrt(2.0) - 1.0;
    }
    /* The move k from u is allowed (v = u + off[k] free, and no occupied corner cut). */
    bool can_move(const unsigned char *open_, ptrdiff_t u, int k) const {
        if (!open_[u + off[k]]) return false;
        return k < 4 || (open_[u + MDX[k]] && open_[u + MDY[k] * W]);
    }
    /* Octile distance between cells a and b. */
    double octile(ptrdiff_t a, ptrdiff_t b) const {
        double dx = (double)std::llabs((long long)(a % W - b % W));
        double dy = (double)std::llabs((long long)(a / W - b / W));
        return dx > dy ? dx + r2m1 * dy : dy + r2m1 * dx;
    }
};

using Free = nb::ndarray<const uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Costs = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

void check_cell(ptrdiff_t u, ptrdiff_t n, ptrdiff_t W, const char *name) {
    if (u < W + 1 || u >= n - W - 1)
        throw nb::value_error((std::string(name) + " index " + std::to_string(u) +
                               " is not an inner cell of the padded grid").c_str());
}

void check_grid(ptrdiff_t n, ptrdiff_t W) {
    if (W < 3 || n < 3 * W || n % W)
        throw nb::value_error(("a padded grid of " + std::to_string(n) + " cells cannot have rows of " +
                               std::to_string(W)).c_str());
}

/* ------------------------------------------------------------------ A* */
/* astar.py's loop from flat cell s to g: the path (start first) or nothing, and the expansions. */
std::pair<std::optional<std::vector<ptrdiff_t>>, ptrdiff_t> astar(Free free, ptrdiff_t W, ptrdiff_t s, ptrdiff_t g) {
    const unsigned char *open_ = free.data();
    ptrdiff_t n = free.shape(0);
    check_grid(n, W);
    check_cell(s, n, W, "start");
    check_cell(g, n, W, "goal");
    std::vector<double> cost(n, INFINITY);
    std::vector<ptrdiff_t> parent(n);
    std::vector<unsigned char> closed(n, 0);
    Moves m(W);
    Heap heap;
    ptrdiff_t expanded = 0;
    bool found = false;
    {
        nb::gil_scoped_release nogil;
        cost[s] = 0.0;
        parent[s] = -1;
        heap.push(0.0, 0.0, s);
        while (!heap.empty()) {
            Entry e = heap.pop();
            ptrdiff_t u = e.u;
            if (closed[u]) continue;
            if (u == g) {
                found = true;
                break;
            }
            closed[u] = 1;
            expanded++;
            for (int k = 0; k < 8; k++) {
                ptrdiff_t v = u + m.off[k];
                if (closed[v] || !m.can_move(open_, u, k)) continue;
                double nc = e.b + m.cost[k];
                if (nc < cost[v]) {
                    cost[v] = nc;
                    parent[v] = u;
                    heap.push(nc + m.octile(v, g), nc, v);
                }
            }
        }
    }
    if (!found) return {std::nullopt, expanded};
    std::vector<ptrdiff_t> cells;
    for (ptrdiff_t u = g; u != -1; u = parent[u]) cells.push_back(u);
    return {std::vector<ptrdiff_t>(cells.rbegin(), cells.rend()), expanded};
}

/* ------------------------------------------------------------------ D* Lite */
/* dstar_lite.py's _Core: g, rhs, the key of every queued cell (k1 = NaN: not queued) and the
 * queue, which persists between replans. `free` is the planner's bytearray, shared: its
 * set_occupied writes are what the next update_around sees. */
constexpr double KEY_SCALE = 1e8; /* dstar_lite.KEY_DECIMALS = 8 */

double round_key(double x) { return std::isfinite(x) ? std::nearbyint(x * KEY_SCALE) / KEY_SCALE : x; }

class DStarLite {
  public:
    DStarLite(Free free, ptrdiff_t W, Costs g0, ptrdiff_t goal) : free_(free), n_(free.shape(0)), goal_(goal), m_(W) {
        check_grid(n_, W);
        check_cell(goal, n_, W, "goal");
        if ((ptrdiff_t)g0.shape(0) != n_)
            throw nb::value_error(("g must hold " + std::to_string(n_) + " float64 values, got " +
                                   std::to_string(g0.shape(0))).c_str());
        g_.assign(g0.data(), g0.data() + n_);
        rhs_ = g_;
        k1_.assign(n_, NAN);
        k2_.assign(n_, NAN);
    }

    /* UpdateVertex of every changed cell and its eight neighbours. */
    void update_around(nb::iterable cells, ptrdiff_t s, double km) {
        check_cell(s, n_, m_.W, "start");
        for (nb::handle x : cells) {
            ptrdiff_t u = nb::cast<ptrdiff_t>(x);
            check_cell(u, n_, m_.W, "changed cell");
            update(u, s, km);
            for (int k = 0; k < 8; k++) update(u + m_.off[k], s, km);
        }
    }

    /* ComputeShortestPath until the start s is consistent; the number of cells expanded. */
    ptrdiff_t compute(ptrdiff_t s, double km) {
        check_cell(s, n_, m_.W, "start");
        const unsigned char *open_ = free_.data();
        double *g = g_.data(), *rhs = rhs_.data(), *k1 = k1_.data(), *k2 = k2_.data();
        const Moves &m = m_;
        ptrdiff_t expanded = 0, goal = goal_;
        /* no Python object is touched below; DStarLitePlanner serializes its calls per planner */
        nb::gil_scoped_release nogil;
        while (!q_.empty()) {
            Entry top = q_.e[0];
            ptrdiff_t u = top.u;
            if (!(k1[u] == top.a && k2[u] == top.b)) { /* stale: removed or re-keyed since */
                q_.pop();
                continue;
            }
            double ms = g[s] < rhs[s] ? g[s] : rhs[s];
            double ks = round_key(ms + 0.0 + km);
            if ((top.a > ks || (top.a == ks && top.b >= ms)) && rhs[s] == g[s]) break;
            q_.pop();
            k1[u] = NAN;
            expanded++;
            double gu = g[u], ru = rhs[u];
            double mn = gu < ru ? gu : ru;
            double na = round_key(mn + m.octile(s, u) + km);
            if (top.a < na || (top.a == na && top.b < mn)) {
                k1[u] = na;
                k2[u] = mn;
                q_.push(na, mn, u);
                continue;
            }
            if (gu > ru) { /* overconsistent: settle it, and offer it to its neighbours */
                g[u] = ru;
                for (int k = 0; k < 8; k++) {
                    ptrdiff_t v = u + m.off[k];
                    if (v == goal || !m.can_move(open_, u, k)) continue;
                    if (m.cost[k] + ru < rhs[v]) {
                        rhs[v] = m.cost[k] + ru;
                        requeue(v, s, km);
                    }
                }
                continue;
            }
            g[u] = INFINITY; /* underconsistent: raise it; the cells it supported look again */
            requeue(u, s, km);
            for (int k = 0; k < 8; k++) {
                ptrdiff_t v = u + m.off[k];
                if (v != goal && open_[v] && rhs[v] == m.cost[k] + gu) {
                    rhs[v] = rhs_of(v);
                    requeue(v, s, km);
                }
            }
        }
        return expanded;
    }

    /* g of cell u (its distance to the goal; inf if none). */
    double cost(ptrdiff_t u) const {
        check_cell(u, n_, m_.W, "cell");
        return g_[u];
    }

    /* From s, to the neighbour minimising step + g, to the goal. */
    std::vector<ptrdiff_t> descend(ptrdiff_t s) const {
        check_cell(s, n_, m_.W, "start");
        const unsigned char *open_ = free_.data();
        std::vector<ptrdiff_t> out;
        ptrdiff_t u = s;
        for (ptrdiff_t i = 0; i < n_; i++) {
            out.push_back(u);
            if (u == goal_) return out;
            double best = INFINITY;
            ptrdiff_t next = -1;
            for (int k = 0; k < 8; k++) {
                if (!m_.can_move(open_, u, k)) continue;
                double t = m_.cost[k] + g_[u + m_.off[k]];
                if (t < best) {
                    best = t;
                    next = u + m_.off[k];
                }
            }
            if (next < 0) break;
            u = next;
        }
        throw std::runtime_error("descent did not reach the goal");
    }

  private:
    double rhs_of(ptrdiff_t u) const {
        const unsigned char *open_ = free_.data();
        if (!open_[u]) return INFINITY;
        double best = INFINITY;
        for (int k = 0; k < 8; k++) {
            if (!m_.can_move(open_, u, k)) continue;
            double t = m_.cost[k] + g_[u + m_.off[k]];
            if (t < best) best = t;
        }
        return best;
    }

    /* UpdateVertex once rhs[u] is set: (re)key u if inconsistent, else take it off the queue. */
    void requeue(ptrdiff_t u, ptrdiff_t s, double km) {
        double g = g_[u], rhs = rhs_[u];
        if (g == rhs) {
            k1_[u] = NAN;
            return;
        }
        double mn = g < rhs ? g : rhs;
        double a = round_key(mn + m_.octile(s, u) + km);
        if (k1_[u] == a && k2_[u] == mn) return;
        k1_[u] = a;
        k2_[u] = mn;
        q_.push(a, mn, u);
    }

    void update(ptrdiff_t u, ptrdiff_t s, double km) {
        if (u != goal_) rhs_[u] = rhs_of(u);
        k1_[u] = NAN;
        requeue(u, s, km);
    }

    Free free_; /* holds the planner's buffer (and its export, so it cannot be resized) */
    ptrdiff_t n_, goal_;
    Moves m_;
    std::vector<double> g_, rhs_, k1_, k2_;
    Heap q_;
};

}  // namespace

void bind_gridsearch(nb::module_ m) {
    m.doc() = "armkit.navigation's grid searches: A* and D* Lite on padded occupancy grids.";
    m.def("astar", &astar, "free"_a, "W"_a, "s"_a, "g"_a,
          "astar(free, W, s, g) -> (cells or None, expanded): A* from flat cell s to g (astar.py's loop).");
    nb::class_<DStarLite>(m, "DStarLite", "DStarLite(free, W, g, goal): D* Lite's state (dstar_lite._Core).")
        .def(nb::init<Free, ptrdiff_t, Costs, ptrdiff_t>(), "free"_a, "W"_a, "g"_a.noconvert(), "goal"_a)
        .def("update_around", &DStarLite::update_around, "cells"_a, "s"_a, "km"_a,
             "UpdateVertex of every changed cell and its eight neighbours.")
        .def("compute", &DStarLite::compute, "s"_a, "km"_a, "ComputeShortestPath until the start s is consistent.")
        .def("cost", &DStarLite::cost, "u"_a, "g of cell u (its distance to the goal; inf if none).")
        .def("descend", &DStarLite::descend, "s"_a, "From s, to the neighbour minimising step + g, to the goal.");
}
