#include "search/ruin_recreate.h"

#include <algorithm>

namespace nctd::search {

std::vector<int> ruin(SearchState& s, const Neighbours& nb, RuinKind kind, int max_users, Rng& rng) {
  const int n = s.instance().num_users();
  std::vector<int> assigned;
  for (int u = 1; u <= n; ++u)
    if (s.slot_of(u) >= 0) assigned.push_back(u);
  std::vector<int> removed;
  if (assigned.empty() || max_users <= 0) return removed;
  const int seed = assigned[rng.below(assigned.size())];
  auto take = [&](int u) {
    if (s.slot_of(u) < 0 || static_cast<int>(removed.size()) >= max_users) return;
    const size_t before = s.unassigned().size();
    s.unassign(u);  // may take the whole route out (see SearchState::unassign)
    removed.insert(removed.end(), s.unassigned().begin() + static_cast<std::ptrdiff_t>(before), s.unassigned().end());
  };
  switch (kind) {
    case RuinKind::Neighbourhood:
      take(seed);
      for (int v : nb.of(seed)) take(v);
      break;
    case RuinKind::Random:
      rng.shuffle(assigned);
      for (int u : assigned) take(u);
      break;
    case RuinKind::Route: {
      const std::vector<int> route = s.users(s.slot_of(seed));
      max_users = std::max(max_users, static_cast<int>(route.size()));
      for (int u : route) take(u);
      break;
    }
  }
  return removed;
}

std::vector<int> recreate(SearchState& s, const Neighbours& nb, std::vector<int> order) {
  std::vector<int> inserted;
  for (int u : order) {
    if (s.slot_of(u) >= 0) continue;
    Move m = s.best_insertion(u, nb.of(u), true);
    if (!m.valid) m = s.best_insertion_anywhere(u, true);
    if (!m.valid) continue;
    s.insert(m);
    inserted.push_back(u);
  }
  return inserted;
}

}  // namespace nctd::search
