#include "evo/genome.h"

#include <algorithm>
#include <limits>

#include "core/pairs.h"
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

// Lexicographic split cost: users left out first, then total OT.
struct Cost {
  int extra = std::numeric_limits<int>::max();
  double ot = 0;
  bool reached() const { return extra != std::numeric_limits<int>::max(); }
  bool operator<(const Cost& o) const { return extra != o.extra ? extra < o.extra : ot < o.ot; }
};

// How the DP reached a state (vehicle layer k, tour position i).
struct Step {
  int layer = -1;  // the state it came from: (layer, start)
  int start = -1;
  bool with_vehicle =
      false;  // the piece start..i-1 drives vehicle k - 1; else no piece (a skipped vehicle or a user left out)
};

}  // namespace

Solution decode_genome(const Instance& inst, const Objective& objective, const Genome& tour) {
  const int n = static_cast<int>(tour.size()), nv = inst.num_vehicles();
  SeatCount most;  // the fleet's largest seat counts: no piece beyond them fits any vehicle
  for (int v = 0; v < nv; ++v) {
    most.wheelchair = std::max(most.wheelchair, capacity_of(inst, v).wheelchair);
    most.normal = std::max(most.normal, capacity_of(inst, v).normal);
  }
  // The route-feasible pieces (window, arrival, visiting, pairs; seats of the largest vehicles) starting at each
  // position, grown one user at a time until the first break: appending a user never repairs a broken rule when
  // travel times keep the triangle inequality (geodesic and planar ones do).
  struct Piece {
    double ot;
    SeatCount seats;
  };
  std::vector<std::vector<Piece>> pieces(n);  // pieces[j][len - 1]: the piece tour[j .. j+len-1]
  PairBoard on_board(inst);
  for (int j = 0; j < n; ++j) {
    RouteSegment seg;
    on_board.clear();
    for (int i = j; i < n; ++i) {
      const int u = tour[i];
      if (on_board.blocked(u)) break;
      on_board.add(u);
      append_user(inst, seg, u);
      if (!seats_fit(seg.seats, most)) break;
      const RouteFigures f = route_timing(inst, seg);
      if (!f.timing_feasible) break;
      const double ot = route_cost(inst, objective, std::span<const int>(tour.data() + j, i - j + 1), f);
      pieces[j].push_back({ot, seg.seats});
    }
  }
  // split(cap): the best split whose pieces all cost at most cap, by DP. best[k][i]: the best split of the first i
  // users with vehicles 0..k-1 considered (each used at most once, in tour order) and any users left out.
  std::vector<std::vector<Cost>> best(nv + 1, std::vector<Cost>(n + 1));
  std::vector<std::vector<Step>> how(nv + 1, std::vector<Step>(n + 1));
  struct Split {
    Cost cost;
    double max_ot = 0;
    Solution plan;
  };
  auto split = [&](double cap) {
    for (std::vector<Cost>& row : best) std::fill(row.begin(), row.end(), Cost{});
    best[0][0] = {0, 0};
    auto relax = [&](int k, int i, Cost c, Step s) {
      if (c < best[k][i]) {
        best[k][i] = c;
        how[k][i] = s;
      }
    };
    for (int k = 0; k <= nv; ++k) {
      if (k > 0) {
        const int vehicle = k - 1;
        for (int i = 0; i <= n; ++i)
          if (best[k - 1][i].reached()) relax(k, i, best[k - 1][i], {k - 1, i, false});  // vehicle unused
        for (int j = 0; j < n; ++j) {
          if (!best[k - 1][j].reached()) continue;
          for (size_t len = 1; len <= pieces[j].size(); ++len) {
            const Piece& p = pieces[j][len - 1];
            if (p.ot > cap || !seats_fit(inst, p.seats, vehicle)) continue;
            relax(k, j + static_cast<int>(len), {best[k - 1][j].extra, best[k - 1][j].ot + p.ot}, {k - 1, j, true});
          }
        }
      }
      // A user left out (one cover violation each), forward within the layer.
      for (int j = 0; j < n; ++j)
        if (best[k][j].reached()) relax(k, j + 1, {best[k][j].extra + 1, best[k][j].ot}, {k, j, false});
    }
    Split out;
    out.cost = best[nv][n];
    for (int k = nv, i = n; i > 0;) {
      const Step s = how[k][i];
      if (s.with_vehicle) {
        out.plan.routes.push_back({k - 1, std::vector<int>(tour.begin() + s.start, tour.begin() + i)});
        out.max_ot = std::max(out.max_ot, pieces[s.start][i - s.start - 1].ot);
      }
      k = s.layer;
      i = s.start;
    }
    std::reverse(out.plan.routes.begin(), out.plan.routes.end());
    return out;
  };
  // The SPEC objective w_mean sum / NV + w_max max does not add up over pieces, so the DP is run with caps on the
  // pieces' OT, lowered while a lower objective is still possible: below the last split's max m and its sum S,
  // a split with max m' < m has sum >= S (it was allowed), so only m' < (f_best - w_mean S / NV) / w_max can win.
  Split chosen = split(std::numeric_limits<double>::infinity());
  double chosen_f = objective.plan_cost(chosen.cost.ot, chosen.max_ot, nv);
  if (objective.max_weight() > 0) {
    std::vector<double> costs;  // every piece's OT, the caps worth trying
    for (const std::vector<Piece>& from : pieces)
      for (const Piece& p : from) costs.push_back(p.ot);
    std::sort(costs.begin(), costs.end());
    double last_max = chosen.max_ot, last_sum = chosen.cost.ot;
    for (;;) {
      const double limit =
          std::min(last_max, (chosen_f - objective.sum_weight(nv) * last_sum) / objective.max_weight());
      auto below = std::lower_bound(costs.begin(), costs.end(), limit - Objective::kCostEps);
      if (below == costs.begin()) break;
      Split s = split(*std::prev(below));
      if (s.cost.extra != chosen.cost.extra) break;  // fewer users served: never better
      const double f = objective.plan_cost(s.cost.ot, s.max_ot, nv);
      if (f < chosen_f - Objective::kCostEps) {
        chosen_f = f;
        chosen = s;
      }
      last_max = s.max_ot;
      last_sum = s.cost.ot;
    }
  }
  return std::move(chosen.plan);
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
  switch (rng.below(3)) {
    case 0:
      std::swap(g[i], g[j]);
      break;
    case 1:
      if (i > j) std::swap(i, j);
      std::reverse(g.begin() + static_cast<std::ptrdiff_t>(i), g.begin() + static_cast<std::ptrdiff_t>(j) + 1);
      break;
    default: {  // move the user at i to position j
      const int token = g[i];
      g.erase(g.begin() + static_cast<std::ptrdiff_t>(i));
      g.insert(g.begin() + static_cast<std::ptrdiff_t>(j), token);
    }
  }
}

}  // namespace nctd::evo
