#pragma once
// The perturbation of the iterated local search: remove a few users (ruin),
// then insert every unassigned user at its best position by objective delta
// (recreate). This recreate scores insertions with segments next to granular
// neighbours, so it is O(k) per user; it is the search's own, objective-driven
// move and not the paper's travel-increase insertion (insert_cheapest), which
// Algorithm 3 and the construction heuristic use.
#include <vector>

#include "core/rng.h"
#include "search/neighbours.h"
#include "search/search_state.h"

namespace nctd::search {

enum class RuinKind { Neighbourhood, Random, Route };

// Removes up to max_users users; returns them. Neighbourhood: a random user
// and its nearest neighbours; Random: random users; Route: a random route.
std::vector<int> ruin(SearchState& s, const Neighbours& nb, RuinKind kind, int max_users, Rng& rng);

// Inserts the unassigned users in the given order (best next to a neighbour,
// else best anywhere, new routes allowed); those that fit nowhere stay
// unassigned. Returns the users inserted.
std::vector<int> recreate(SearchState& s, const Neighbours& nb, std::vector<int> order);

}  // namespace nctd::search
