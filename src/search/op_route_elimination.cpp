// Route elimination: empty u's route by inserting its users, one at a time in
// route order, each at the position next to one of its granular neighbours
// (before or after, in another route) that raises that route's OT least,
// on the vehicle the route already has. The move is the whole sequence; its
// delta is exact over all routes it touches (the max over the others is
// recomputed, O(NV), since a move may touch many routes). Freeing a vehicle
// lowers the mean only through the dropped facility legs, but it also makes
// room for later moves onto free vehicles.
#include <algorithm>
#include <utility>

#include "search/operators.h"

namespace nctd {

namespace {

class RouteElimination final : public Operator {
 public:
  explicit RouteElimination(const Neighbours& nb) : neighbours_(nb) {}
  const char* name() const override { return "route-elimination"; }
  bool per_route() const override { return true; }

  Move evaluate(const SearchState& s, int u, int) override {
    ++counters.evaluated;
    Move m;
    Changes changes;
    const int a = s.slot_of(u);
    if (a < 0 || !simulate(s, a, changes)) return m;
    double sum = s.sum_ot() - s.ot(a), max = 0, balance = -s.ot(a) * s.ot(a);
    std::vector<double> ot(s.num_slots());
    for (int k = 0; k < s.num_slots(); ++k) ot[k] = k == a ? 0 : s.ot(k);
    for (const auto& [slot, users] : changes) {
      const double now = s.model().figures(s.model().of(users)).ot;
      sum += now - ot[slot];
      balance += now * now - ot[slot] * ot[slot];
      ot[slot] = now;
    }
    for (double x : ot) max = std::max(max, x);
    m.valid = true;
    m.delta = s.model().objective().delta(s.sum_ot(), s.max_ot(), sum, max, s.num_slots());
    m.balance = balance;
    m.u = u;
    return m;
  }

  void apply(SearchState& s, const Move& m) override {
    Changes changes;
    const int a = s.slot_of(m.u);
    if (a < 0 || !simulate(s, a, changes)) return;
    changes.emplace_back(a, std::vector<int>{});
    s.set_routes(changes);
    ++counters.applied;
  }

 private:
  using Changes = std::vector<std::pair<int, std::vector<int>>>;

  // Plans the insertions into `changes` (slot -> new users); false when some
  // user has no feasible position.
  bool simulate(const SearchState& s, int a, Changes& changes) const {
    const SegmentModel& model = s.model();
    auto route_of = [&](int slot) -> std::vector<int>& {
      for (auto& [k, users] : changes)
        if (k == slot) return users;
      changes.emplace_back(slot, s.users(slot));
      return changes.back().second;
    };
    std::vector<int> trial;
    for (int x : s.users(a)) {
      int best_slot = -1, best_pos = 0;
      double best_increase = 0;
      for (int w : neighbours_.of(x)) {
        const int slot = s.slot_of(w);
        if (slot < 0 || slot == a) continue;
        const std::vector<int>& users = route_of(slot);
        const int at = static_cast<int>(std::find(users.begin(), users.end(), w) - users.begin());
        const double before = model.figures(model.of(users)).ot;
        for (int pos : {at, at + 1}) {
          trial = users;
          trial.insert(trial.begin() + pos, x);
          const Segment seg = model.of(trial);
          const RouteFigures f = model.figures(seg);
          if (!f.feasible || !model.fits(seg, slot)) continue;
          if (best_slot < 0 || f.ot - before < best_increase - Objective::kCostEps) {
            best_slot = slot;
            best_pos = pos;
            best_increase = f.ot - before;
          }
        }
      }
      if (best_slot < 0) return false;
      std::vector<int>& users = route_of(best_slot);
      users.insert(users.begin() + best_pos, x);
    }
    return true;
  }

  const Neighbours& neighbours_;
};

}  // namespace

std::unique_ptr<Operator> make_route_elimination(const Neighbours& neighbours) {
  return std::make_unique<RouteElimination>(neighbours);
}

}  // namespace nctd
