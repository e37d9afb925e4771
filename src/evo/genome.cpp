#include "evo/genome.h"

#include <algorithm>

namespace nctd::evo {

Genome random_genome(const Instance& inst, Rng& rng) {
  Genome g;
  for (int u = 1; u <= inst.num_users(); ++u) g.push_back(u);
  for (int k = 1; k < inst.num_vehicles(); ++k) g.push_back(-k);
  rng.shuffle(g);
  return g;
}

Solution decode_genome(const Genome& genome) {
  Solution plan;
  Route route;
  route.vehicle = 0;
  for (int token : genome) {
    if (token > 0) {
      route.users.push_back(token);
      continue;
    }
    if (!route.users.empty()) plan.routes.push_back(route);
    route.users.clear();
    ++route.vehicle;
  }
  if (!route.users.empty()) plan.routes.push_back(route);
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
