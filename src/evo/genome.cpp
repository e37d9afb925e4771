#include "evo/genome.h"

#include <algorithm>
#include <limits>

#include "core/route_rules.h"
#include "core/route_segment.h"

namespace nctd::evo {

Genome random_genome(const Instance& inst, Rng& rng) {
  Genome g;
  for (int u = 1; u <= inst.num_users(); ++u) g.push_back(u);
  rng.shuffle(g);
  return g;
}

namespace {

// Lexicographic split cost: infeasible routes first, then total OT.
struct Cost {
  int broken = std::numeric_limits<int>::max();
  double ot = 0;
  bool operator<(const Cost& o) const { return broken != o.broken ? broken < o.broken : ot < o.ot; }
};

}  // namespace

Solution decode_genome(const Instance& inst, const Objective& objective, const Genome& tour) {
  const int n = static_cast<int>(tour.size()), nv = inst.num_vehicles();
  // best[k][i]: the best split of the first i users over vehicles 0..k-1; from[k][i]: where vehicle k-1's piece starts.
  std::vector<std::vector<Cost>> best(nv + 1, std::vector<Cost>(n + 1));
  std::vector<std::vector<int>> from(nv + 1, std::vector<int>(n + 1, -1));
  best[0][0] = {0, 0};
  std::vector<char> on_board(inst.num_nodes(), 0);
  for (int k = 1; k <= nv; ++k) {
    const int vehicle = k - 1;
    for (int i = 0; i <= n; ++i) {  // vehicle unused
      best[k][i] = best[k - 1][i];
      from[k][i] = i;
    }
    for (int j = 0; j < n; ++j) {
      if (best[k - 1][j].broken == std::numeric_limits<int>::max()) continue;
      // Pieces j..i-1, grown one user at a time while feasible (every rule only gets worse as users are added).
      RouteSegment seg;
      std::fill(on_board.begin(), on_board.end(), 0);
      bool feasible = true;
      for (int i = j + 1; i <= n; ++i) {
        const int u = tour[i - 1];
        Cost c = best[k - 1][j];
        if (feasible) {
          append_user(inst, seg, u);
          for (int other : inst.incompatible_with(u)) feasible = feasible && !on_board[other];
          on_board[u] = 1;
          feasible = feasible && seats_fit(inst, seg.seats, vehicle);
          RouteFigures f;
          if (feasible) {
            f = route_figures(inst, objective, seg);
            feasible = f.timing_feasible;
          }
          if (feasible) c.ot += f.ot;
        }
        if (!feasible) ++c.broken;
        if (c < best[k][i]) {
          best[k][i] = c;
          from[k][i] = j;
        }
      }
    }
  }
  Solution plan;
  for (int k = nv, i = n; k > 0; --k) {
    const int j = from[k][i];
    if (j < i) plan.routes.push_back({k - 1, std::vector<int>(tour.begin() + j, tour.begin() + i)});
    i = j;
  }
  std::reverse(plan.routes.begin(), plan.routes.end());
  return plan;
}

Genome order_crossover(const Genome& a, const Genome& b, Rng& rng) {
  const size_t n = a.size();
  if (n < 2) return a;
  size_t lo = rng.below(n), hi = rng.below(n);
  if (lo > hi) std::swap(lo, hi);
  Genome child(n);
  std::vector<int> kept;  // tokens of the slice
  for (size_t i = lo; i <= hi; ++i) {
    child[i] = a[i];
    kept.push_back(a[i]);
  }
  std::sort(kept.begin(), kept.end());
  size_t pos = (hi + 1) % n;
  for (size_t k = 0; k < n; ++k) {
    const int token = b[(hi + 1 + k) % n];
    if (std::binary_search(kept.begin(), kept.end(), token)) continue;
    child[pos] = token;
    pos = (pos + 1) % n;
  }
  return child;
}

void mutate(Genome& g, Rng& rng) {
  const size_t n = g.size();
  if (n < 2) return;
  size_t i = rng.below(n), j = rng.below(n);
  if (rng.bernoulli(0.5)) {
    std::swap(g[i], g[j]);
  } else {
    if (i > j) std::swap(i, j);
    std::reverse(g.begin() + static_cast<std::ptrdiff_t>(i), g.begin() + static_cast<std::ptrdiff_t>(j) + 1);
  }
}

}  // namespace nctd::evo
