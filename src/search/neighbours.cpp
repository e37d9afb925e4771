#include "search/neighbours.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace nctd::search {

Neighbours::Neighbours(const Instance& inst, int k) : lists_(inst.num_nodes()) {
  const int n = inst.num_users();
  std::vector<std::pair<double, int>> cand;
  cand.reserve(n);
  for (int u = 1; u <= n; ++u) {
    cand.clear();
    for (int v = 1; v <= n; ++v) {
      if (v == u || (!inst.arc_allowed(u, v) && !inst.arc_allowed(v, u))) continue;
      const double d =
          std::min(inst.travel(u, v), inst.travel(v, u)) + std::fabs(inst.requested(u) - inst.requested(v));
      cand.emplace_back(d, v);  // ties by node index: deterministic
    }
    const size_t keep = std::min<size_t>(cand.size(), static_cast<size_t>(std::max(k, 0)));
    std::partial_sort(cand.begin(), cand.begin() + keep, cand.end());
    for (size_t i = 0; i < keep; ++i) lists_[u].push_back(cand[i].second);
  }
}

}  // namespace nctd::search
