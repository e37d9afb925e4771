#pragma once
// Local search over granular neighbourhoods: a work-list of users; for each,
// every node operator tries the user's k nearest neighbours (and a free
// vehicle where the operator can open routes) and the best improving move of
// each operator is applied at once (first improvement across operators, best
// within one). Users of the routes a move changed go back on the list. When
// the list is empty, route elimination is tried on every route, smallest
// first; if it removes one, the node phase starts again. Improvement is
// lexicographic: objective first (exact delta), then sum of OT^2, which
// breaks the plateaus of the max term in favour of balanced routes.
#include <functional>
#include <memory>
#include <vector>

#include "search/neighbours.h"
#include "search/operator.h"
#include "search/search_state.h"

namespace nctd {

class LocalSearch {
 public:
  explicit LocalSearch(const Neighbours& neighbours);

  // Improves s until no operator finds an improving move or should_stop()
  // says so (checked every few users). `start` seeds the work-list (all
  // assigned users when empty). Deterministic given s and start.
  void run(SearchState& s, const std::vector<int>& start, const std::function<bool()>& should_stop);

  const std::vector<std::unique_ptr<Operator>>& operators() const { return ops_; }

 private:
  bool node_phase(SearchState& s, std::vector<int>& work, const std::function<bool()>& should_stop);
  bool route_phase(SearchState& s, std::vector<int>& work);

  const Neighbours& neighbours_;
  std::vector<std::unique_ptr<Operator>> ops_;
  std::vector<char> queued_;
};

}  // namespace nctd
