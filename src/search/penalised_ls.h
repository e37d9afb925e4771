#pragma once
// The local search of the population search (issue 30): a descent over the
// penalised plans of PenalisedState, after HGS-TW's (Vidal et al. 2013) and
// PyVRP's. A work-list of users (shuffled); for each user u and each of its
// granular neighbours v, the moves below are scored in a fixed order and the
// first improving one is applied (first improvement, as HGS), and the users
// of the routes it changed, and the users that have one of them as a
// neighbour, join the list (all users when the max OT rose; the new max
// route's too when the max moved to another route); then u's relocation onto an unused
// vehicle (one per seat kind of the unused ones). When the list is empty,
// vehicle swaps between a route over its seats and a vehicle of other seats;
// the descent ends when none applies.
//
// Moves of (u, v), u in route A at i, v in route B at j (x follows u, y follows v):
//   A != B: relocate u after v (and before v when v is first); relocate
//           (u, x) after v, as it is and reversed; swap u and v; swap (u, x)
//           and v; swap (u, x) and (v, y); 2-opt* (tails after u and after v
//           exchanged; and u's head joined to v's tail);
//   A == B: relocate u after v; swap u and v.
// Improvement is lexicographic: the penalised cost (exact delta), then sum
// of OT^2 (the same tie-breaker as the trajectory search: it breaks the max
// term's plateaus towards balanced routes).
//
// Skipping (after HGS's whenLastModified): a pair (u, v) is not scored again
// when neither route changed since u's last full test, neither is the max
// OT's route now, and the max OT has not risen since: the delta of such a
// move depends on the two routes and the max of the others alone, which is
// then no higher (the argument of local_search.h).
#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "search/neighbours.h"
#include "search/penalised_state.h"

namespace nctd::search {

class PenalisedLocalSearch {
 public:
  explicit PenalisedLocalSearch(const Neighbours& neighbours) : neighbours_(neighbours) {}

  // Descends from s; returns the number of moves applied. should_stop is
  // polled every few users. The users to test first are `start` (all users
  // when null); the users of every route a move changes join them, and the
  // descent ends when none is left and no vehicle swap applies.
  long run(PenalisedState& s, Rng& rng, const std::function<bool()>& should_stop,
           const std::vector<int>* start = nullptr);

  // Called after every applied move that leaves s breaking no rule (and at
  // the start when s breaks none): the descent passes feasible plans that
  // are not its end, since at low penalties the end is often an infeasible
  // neighbour of a better feasible plan. Empty: not called.
  void set_on_feasible(std::function<void()> f) { on_feasible_ = std::move(f); }

  // The moves of the pair (u, v) as Plans, in scoring order (tests).
  static int pair_moves(const PenalisedState& s, int u, int v, Plan* out);
  static constexpr int kMaxPairMoves = 10;

  // Every applied move lowers the cost or its tie-breaker by more than the
  // rounding; this bounds a run should rounding ever defeat that.
  static constexpr long kMovesPerUser = 1000;

 private:
  int try_empty_routes(PenalisedState& s, int u);  // the slot u moved into, or -1
  bool vehicle_swaps(PenalisedState& s, const std::function<void(int)>& changed);
  void push(int u) {
    if (!queued_[u]) queued_[u] = 1, work_.push_back(u);
  }

  void notify(const PenalisedState& s) const {
    if (on_feasible_ && s.feasible()) on_feasible_();
  }

  const Neighbours& neighbours_;
  std::function<void()> on_feasible_;
  std::vector<int> work_;  // users to test, from head_ on
  size_t head_ = 0;
  std::vector<char> queued_;                    // per user: in work_ past head_
  std::vector<std::vector<int>> neighbour_of_;  // per user: the users whose granular neighbour it is
  struct Test {
    uint64_t at = 0;
    double max_ot = 0;
  };
  std::vector<Test> tested_;
  const PenalisedState* empty_of_ = nullptr;  // the state and its clock when empty_kinds_ was listed
  uint64_t empty_at_ = 0;
  std::vector<int> empty_kinds_;  // the first unused slot of each seat kind
};

// Lexicographic improvement of a penalised move.
inline bool improves(const PenalisedMove& m) {
  const double eps = m.tolerance();
  return m.valid && (m.delta < -eps || (m.delta <= eps && m.balance < -eps * (1 + m.scale)));
}

}  // namespace nctd::search
