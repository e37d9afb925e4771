// Route elimination: empty u's route by inserting its users, one at a time in
// route order, each at the position next to one of its granular neighbours
// (before or after, in another route) that raises that route's OT least,
// on the vehicle the route already has. The move is the whole sequence; its
// delta is exact over all routes it touches (the max over the others is
// recomputed, O(NV), since a move may touch many routes). Freeing a vehicle
// lowers the mean only through the dropped facility legs, but it also makes
// room for later moves onto free vehicles.
//
// Cost: a trial insertion into a route not changed yet by this move starts
// from the route's stored prefix and merges the rest node by node, which is
// exactly how the whole trial sequence would merge from the left, so the
// figures are the same to the bit; the two new junctions (may_follow), seats
// and pairs are checked without merging. Routes only looked at are not copied.
#include <algorithm>
#include <span>
#include <utility>

#include "core/tolerance.h"
#include "search/operators.h"

namespace nctd::search {

namespace {

class RouteElimination final : public Operator {
 public:
  explicit RouteElimination(const Neighbours& nb) : neighbours_(nb) {}
  const char* name() const override { return "route-elimination"; }
  bool per_route() const override { return true; }

  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override {
    const int u = pair.u;
    ++counters.evaluated;
    Move m;
    const int a = s.slot_of(u);
    if (a < 0 || !simulate(s, a) || !trips_hold(s, a)) return m;
    // In the order the routes were first looked at; a route looked at but not
    // changed would add exactly 0, so it is skipped. The change of the sum
    // comes from the routes touched alone (not through the total, whose
    // rounding would make the score depend on every route: see the skipping
    // of unchanged moves in local_search.h).
    double sum_change = -s.ot(a), max = 0, balance = square_change(s.ot(a), 0);
    for (const Entry& e : looked_at()) {
      if (!e.changed) continue;
      const double was = s.ot(e.slot);
      sum_change += e.ot - was;
      balance += square_change(was, e.ot);
    }
    if (s.model().has_trips()) {  // the max over vehicles, each the sum of its trips
      std::vector<std::pair<int, double>> replaced{{a, 0.0}};
      for (const Entry& e : looked_at())
        if (e.changed) replaced.emplace_back(e.slot, e.ot);
      max = s.max_after(replaced);
    } else {
      for (int k = 0; k < s.num_slots(); ++k) {
        const int e = entry_of_[k];
        max = std::max(max, k == a ? 0.0 : e >= 0 && entries_[e].changed ? entries_[e].ot : s.ot(k));
      }
    }

    m.valid = true;
    m.delta = s.model().objective().delta(0, s.plan_max(), sum_change, max, s.num_slots());
    m.balance = balance;
    m.u = u;
    return m;
  }

  void apply(SearchState& s, const Move& m) override {
    const int a = s.slot_of(m.u);
    if (a < 0 || !simulate(s, a)) return;
    std::vector<std::pair<int, std::vector<int>>> changes;
    for (Entry& e : looked_at())
      if (e.changed) changes.emplace_back(e.slot, e.users);
    changes.emplace_back(a, std::vector<int>{});
    s.set_routes(changes);
    ++counters.applied;
  }

 private:
  // A route the move looks at: unchanged (its figures are the state's), or
  // with the users inserted so far.
  struct Entry {
    int slot = -1;
    bool changed = false;
    std::vector<int> users;  // only when changed
    double ot = 0;
    SeatCount seats;  // only when changed (else the slot's own)
    PairBits pairs;   // only when changed
  };
  std::span<Entry> looked_at() { return {entries_.data(), used_}; }

  // The entries are kept from one simulation to the next (their buffers
  // too): a simulation looks at some tens of routes, and building each
  // afresh cost more than the trial insertions into it.
  Entry& entry(const SearchState& s, int slot) {
    if (entry_of_[slot] >= 0) return entries_[entry_of_[slot]];
    entry_of_[slot] = static_cast<int>(used_);
    if (used_ == entries_.size()) entries_.emplace_back();
    Entry& e = entries_[used_++];
    e.slot = slot;
    e.changed = false;
    e.ot = s.ot(slot);
    return e;
  }
  // Trip slots: each insertion kept its route's bounds, which assume the vehicle's other trips unchanged; when the
  // move changes two trips of one vehicle (or one, and empties the eliminated route of the same vehicle), the
  // whole chain decides.
  bool trips_hold(const SearchState& s, int eliminated) const {
    if (!s.model().has_trips()) return true;
    std::vector<Segment> segments;
    segments.reserve(used_);
    std::vector<std::pair<int, const RouteSegment*>> changed;
    for (size_t i = 0; i < used_; ++i)
      if (entries_[i].changed) segments.push_back(s.model().of(entries_[i].users));
    size_t next = 0;
    for (size_t i = 0; i < used_; ++i)
      if (entries_[i].changed) changed.emplace_back(entries_[i].slot, &segments[next++]);
    static const RouteSegment kEmpty{};
    changed.emplace_back(eliminated, &kEmpty);
    return s.chain_holds(changed);
  }
  static const Segment& whole(const SearchState& s, const Entry& e) { return s.prefix(e.slot, s.size(e.slot) - 1); }

  // OT of e's route with x inserted before position pos; false when that is
  // infeasible on the route's vehicle.
  bool try_insert(const SearchState& s, const Entry& e, int pos, int x, double& ot) const {
    const SegmentModel& model = s.model();
    const Instance& inst = s.instance();
    const std::vector<int>& users = e.changed ? e.users : s.users(e.slot);
    const Segment& node = s.node(x);
    // Seats first: most routes are full, and their counts are at hand.
    if (!seats_fit(inst, (e.changed ? e.seats : whole(s, e).seats) + node.seats, e.slot) ||
        (model.has_pairs() && (e.changed ? e.pairs : whole(s, e).pairs).any_cross(node.pairs)))
      return false;
    if ((pos > 0 && !model.may_follow(users[pos - 1], x)) ||
        (pos < static_cast<int>(users.size()) && !model.may_follow(x, users[pos])))
      return false;
    // Every arc merged over is allowed (the route is feasible, the two new
    // ones passed may_follow), so append(..., true) gives merge_core's bits; the
    // travel between users already adjacent is stored with the slot.
    auto edge = [&](size_t q) {
      return e.changed ? inst.travel(users[q - 1], users[q]) : s.edge(e.slot, static_cast<int>(q) - 1);
    };
    RouteSegment acc;
    if (!e.changed && pos > 0) {
      acc = s.prefix(e.slot, pos - 1);
    } else {
      for (int q = 0; q < pos; ++q) acc.append(s.node(users[q]), q > 0 ? edge(q) : 0, true);
    }
    acc.append(node, pos > 0 ? inst.travel(users[pos - 1], x) : 0, true);
    for (size_t q = pos; q < users.size(); ++q) {
      if (acc.time_warp > kTimeEps) return false;  // only grows: stop early
      acc.append(s.node(users[q]), q == static_cast<size_t>(pos) ? inst.travel(x, users[q]) : edge(q), true);
    }
    const RouteFigures f = s.slot_timing(acc, e.slot);
    if (!f.timing_feasible) return false;
    if (model.prices_deviation()) {
      std::vector<int> with_x = users;
      with_x.insert(with_x.begin() + pos, x);
      ot = model.cost(f, with_x, e.slot);
    } else {
      ot = model.cost(f, {});
    }
    return true;
  }

  // Plans the insertions into entries_; false when some user has no
  // feasible position.
  bool simulate(const SearchState& s, int a) {
    for (const Entry& e : looked_at()) entry_of_[e.slot] = -1;
    entry_of_.resize(s.num_slots(), -1);
    used_ = 0;
    for (int x : s.users(a)) {
      int best_entry = -1, best_pos = 0;
      double best_increase = 0;
      for (int w : neighbours_.of(x)) {
        const int slot = s.slot_of(w);
        if (slot < 0 || slot == a) continue;
        const int index = static_cast<int>(&entry(s, slot) - entries_.data());
        const Entry& e = entries_[index];
        const int at =
            e.changed ? static_cast<int>(std::find(e.users.begin(), e.users.end(), w) - e.users.begin()) : s.pos_of(w);
        for (int pos : {at, at + 1}) {
          double ot = 0;
          if (!try_insert(s, e, pos, x, ot)) continue;
          if (best_entry < 0 || ot - e.ot < best_increase - Objective::kCostEps) {
            best_entry = index;
            best_pos = pos;
            best_increase = ot - e.ot;
          }
        }
      }
      if (best_entry < 0) return false;
      Entry& e = entries_[best_entry];
      if (!e.changed) {
        e.users = s.users(e.slot);
        e.seats = whole(s, e).seats;
        e.pairs = whole(s, e).pairs;
      }
      e.changed = true;
      e.users.insert(e.users.begin() + best_pos, x);
      e.ot = s.model().figures(s.model().of(e.users), e.users, e.slot).ot;
      e.seats += s.node(x).seats;
      e.pairs.add(s.node(x).pairs);
    }
    return true;
  }

  const Neighbours& neighbours_;
  std::vector<Entry> entries_;  // [0, used_): in the order first looked at
  size_t used_ = 0;
  std::vector<int> entry_of_;  // per slot: index into entries_, -1 if not looked at
};

}  // namespace

std::unique_ptr<Operator> make_route_elimination(const Neighbours& neighbours) {
  return std::make_unique<RouteElimination>(neighbours);
}

}  // namespace nctd::search
