#include "search/neighbours.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace nctd::search {

namespace {

constexpr double kWaitWeight = 0.2, kTimeWarpWeight = 1.0;  // HGS-TW's weights

// u then v, by the windows: +inf where the visiting restriction forbids the arc.
double window_proximity(const Instance& inst, int u, int v) {
  if (!inst.arc_allowed(u, v)) return std::numeric_limits<double>::infinity();
  const double d = inst.travel(u, v);
  const double wait = std::max(0.0, inst.earliest(v) - (inst.latest(u) + inst.task(u) + d));
  const double warp = std::max(0.0, inst.earliest(u) + inst.task(u) + d - inst.latest(v));
  return d + kWaitWeight * wait + kTimeWarpWeight * warp;
}

}  // namespace

Neighbours::Neighbours(const Instance& inst, int k, Proximity proximity) : lists_(inst.num_nodes()) {
  const int n = inst.num_users();
  std::vector<std::pair<double, int>> cand;
  cand.reserve(n);
  for (int u = 1; u <= n; ++u) {
    cand.clear();
    for (int v = 1; v <= n; ++v) {
      if (v == u || (!inst.arc_allowed(u, v) && !inst.arc_allowed(v, u))) continue;
      const double d =
          proximity == Proximity::TimeWindows
              ? std::min(window_proximity(inst, u, v), window_proximity(inst, v, u))
              : std::min(inst.travel(u, v), inst.travel(v, u)) + std::fabs(inst.requested(u) - inst.requested(v));
      cand.emplace_back(d, v);  // ties by node index: deterministic
    }
    const size_t keep = std::min<size_t>(cand.size(), static_cast<size_t>(std::max(k, 0)));
    std::partial_sort(cand.begin(), cand.begin() + keep, cand.end());
    for (size_t i = 0; i < keep; ++i) lists_[u].push_back(cand[i].second);
  }
}

}  // namespace nctd::search
