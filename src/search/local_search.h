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
//
// Skipping moves that cannot have become improving (after HGS-CVRP's
// whenLastModified / whenLastTestedRI; stamps and marks live in the state,
// SearchState::now()). When all of u's node moves are found non-improving,
// u is marked tested, with the max OT M_t and its slot S_t at that time.
// Later, while u's slot has not changed, is neither the max OT's slot now
// (S) nor S_t, M <= M_t, and the free seat kinds have not changed
// (moves_unchanged), u's moves are scored only with the partners v whose
// slot changed or is S or S_t (partner_unchanged); the move onto a free
// vehicle (v = 0) not at all. Why a skipped move cannot be improving:
// SearchState::score of (u, v) reads
//   - the contents of slot(u) and slot(v): unchanged, each change stamps the
//     slot (set_slot, load, rollback). v in an unchanged slot was in it at the
//     test (moving in stamps it); v in no slot gives no valid move;
//   - the vehicles of the slots and the weights, NV, instance: fixed;
//   - the free vehicles, only through whether one (or two) of a seat kind is
//     free (OT does not depend on which vehicle): free_kinds_changed_since;
//   - the max term through max_excluding(slot(u), slot(v)): M itself, as
//     neither slot is S (nor was S_t). So the delta is
//       w_mean * sum_change / NV + w_max * (max(M, new_a, new_b) - M),
//     with sum_change from the two slots alone (not from the total), and a
//     lower M can only raise it (rounding is monotone), with the balance
//     unchanged: a move not improving at M_t is not improving at M <= M_t;
//   - nothing else (it does not read the total of OT).
// At the test each move was scored (not improving), or skipped by the same
// rule against an earlier test, whose conditions the later ones imply (the
// max only fell, the slots did not change): by induction none is improving
// now. Route elimination of slot k is skipped the same way
// (SearchState::route_unchanged): it reads slot k, the slots of the granular
// neighbours of k's users (all routed: an unrouted one may have left a slot
// it read), and M through the max over the others (k and those slots are not
// S or S_t, so that max is M), no free vehicle.
// What skipping can change: an operator applies the best of its scored
// moves when that is improving; a skipped non-improving move could have
// compared better only within kCostEps of its delta (see better()), so the
// plans stay the same but for such near-ties.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "search/neighbours.h"
#include "search/operator.h"
#include "search/search_state.h"

namespace nctd::search {

class LocalSearch {
 public:
  explicit LocalSearch(const Neighbours& neighbours);

  // Improves s until no operator finds an improving move or should_stop()
  // says so (checked every few users). `start` seeds the work-list (all
  // assigned users when empty). Deterministic given s and start.
  void run(SearchState& s, const std::vector<int>& start, const std::function<bool()>& should_stop);

  const std::vector<std::unique_ptr<Operator>>& operators() const { return ops_; }
  long skipped() const { return skipped_; }  // (u, v) evaluations skipped as unchanged

  // A backstop against cycles: one run applies at most this many moves
  // (default kMovesPerUser per user; a descent needs a few per user). Every
  // applied move improves the objective or its tie-breaker by more than the
  // costs' rounding, so a descent cannot cycle; this bounds the run should
  // rounding ever defeat that (a cost per vehicle once did).
  static constexpr long kMovesPerUser = 1000;
  void set_move_budget(long moves) { move_budget_ = moves; }

 private:
  bool node_phase(SearchState& s, std::vector<int>& work, const std::function<bool()>& should_stop);
  bool route_phase(SearchState& s, std::vector<int>& work);

  const Neighbours& neighbours_;
  std::vector<std::unique_ptr<Operator>> ops_;
  std::vector<char> queued_;
  std::vector<int> partners_;    // the neighbours of the user at hand whose moves are scored
  std::vector<PairView> pairs_;  // where the user and each of those partners are
  uint64_t id_;                  // owner of the tested marks in the states it runs on
  long skipped_ = 0;
  long move_budget_ = -1;  // -1: kMovesPerUser per user
  long moves_left_ = 0;    // in the current run
};

}  // namespace nctd::search
