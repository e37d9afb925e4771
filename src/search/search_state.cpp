#include "search/search_state.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/limits.h"

namespace nctd::search {

SearchState::SearchState(const SegmentModel& model)
    : model_(&model),
      slots_(model.instance().num_vehicles()),
      slot_of_(model.instance().num_nodes(), -1),
      pos_of_(model.instance().num_nodes(), -1),
      saved_(model.instance().num_vehicles(), 0),
      slot_changed_(model.instance().num_vehicles(), 0),
      tested_(model.instance().num_nodes()),
      route_tested_(model.instance().num_vehicles()) {
  const Instance& inst = instance();
  const int nv = inst.num_vehicles();
  capacity_.resize(nv);
  is_free_.assign(nv, 0);
  for (int k = 0; k < nv; ++k) capacity_[k] = capacity_of(inst, k);
  capacity_kinds_.resize(nv);
  for (int k = 0; k < nv; ++k) capacity_kinds_[k] = SeatKinds::of(capacity_[k]);
  filter_capacity_kinds_ = capacity_kinds_;
  user_kinds_.resize(inst.num_nodes());
  for (int u = 1; u <= inst.num_users(); ++u) user_kinds_[u] = SeatKinds::of(seats_of(inst, u));
  pins_ = inst.has_fixed_vehicles();
  prune_weight_ = model.objective().sum_weight(nv) + model.objective().max_weight();
  kind_of_slot_.resize(nv);
  std::vector<SeatCount> kinds;
  for (int k = 0; k < nv; ++k) {
    const auto it = std::find(kinds.begin(), kinds.end(), capacity_[k]);
    kind_of_slot_[k] = static_cast<int>(it - kinds.begin());
    if (it == kinds.end()) kinds.push_back(capacity_[k]);
  }
  free_kinds_.assign(kinds.size(), 0);
  // The rule depends on the load only through "some wheelchair seat
  // needed?": one representative load per case gives its whole order.
  const SeatCount needs[2] = {{0, 1}, {1, 0}};
  for (int c = 0; c < 2; ++c) {
    std::vector<int> order(nv);
    for (int k = 0; k < nv; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return free_vehicle_preference(inst, needs[c], x) < free_vehicle_preference(inst, needs[c], y);
    });
    free_rank_[c].resize(nv);
    for (int r = 0; r < nv; ++r) free_rank_[c][order[r]] = r;
  }
  load({});
}

void SearchState::load(const std::vector<Route>& routes) {
  end_trial();
  const Instance& inst = instance();
  for (Slot& s : slots_) s = Slot{};
  free_known_ = false;  // the slots were emptied without set_slot
  std::fill(slot_of_.begin(), slot_of_.end(), -1);
  std::fill(pos_of_.begin(), pos_of_.end(), -1);
  if (model_->has_trips()) {
    bounds_.assign(slots_.size(), VehicleShift{});
    for (int k = 0; k < model_->trips().num_vehicles(); ++k) refresh_bounds(k);
  }
  for (const Route& r : routes) {
    if (r.vehicle < 0 || r.vehicle >= inst.num_vehicles() || r.users.empty() || !slots_[r.vehicle].users.empty())
      continue;
    bool fresh = true;  // no user twice, none already routed
    for (size_t p = 0; p < r.users.size() && fresh; ++p) {
      const int u = r.users[p];
      fresh = u >= 1 && u <= inst.num_users() && slot_of_[u] < 0 && std::count(r.users.begin(), r.users.end(), u) == 1;
    }
    if (!fresh) continue;
    const Segment seg = model_->of(r.users);
    if (!slot_feasible(seg, r.vehicle) || !model_->fits(seg, r.vehicle)) continue;
    set_slot(r.vehicle, r.users);
  }
  unassigned_.clear();
  for (int u = 1; u <= inst.num_users(); ++u)
    if (slot_of_[u] < 0) unassigned_.push_back(u);
  refresh_totals();
  for (int k = 0; k < num_slots(); ++k) slot_changed_[k] = ++clock_;  // a new plan throughout
}

std::vector<Route> SearchState::to_routes() const {
  std::vector<Route> out;
  for (int k = 0; k < num_slots(); ++k)
    if (!slots_[k].users.empty()) out.push_back({k, slots_[k].users});
  return out;
}

Segment SearchState::piece(int slot, int i, int j) const {
  const Slot& s = slots_[slot];
  const int m = static_cast<int>(s.users.size());
  if (i >= j) return {};
  if (i == 0) return s.prefix[j - 1];
  if (j == m) return s.suffix[i];
  Segment seg = model_->node(s.users[i]);
  for (int p = i + 1; p < j; ++p) seg = model_->merge(seg, model_->node(s.users[p]));
  return seg;
}

// Trip slots: the max is over vehicles (the mean's weight was scaled to the slots by solve_search).
double SearchState::objective() const { return model_->objective().plan_cost(sum_ot(), plan_max(), num_slots()); }

double SearchState::max_after(std::span<const std::pair<int, double>> replaced) const {
  if (!model_->has_trips()) throw InternalError("max_after: a day without trip slots");
  const TripLayout& layout = model_->trips();
  double best = 0;
  for (int k = 0; k < layout.num_vehicles(); ++k) {
    double ot = 0;
    for (int t = 0; t < layout.trips; ++t) {
      const int slot = layout.first_slot(k) + t;
      bool listed = false;
      for (const auto& [s, new_ot] : replaced)
        if (s == slot) {
          ot += new_ot;
          listed = true;
        }
      if (!listed) ot += slots_[slot].ot;
    }
    best = std::max(best, ot);
  }
  return best;
}

double SearchState::balance() const {
  double b = 0;
  for (const Slot& s : slots_) b += s.ot * s.ot;
  return b;
}

void SearchState::apply(const Move& m, std::vector<int> a, std::vector<int> b) {
  if (m.from_a >= 0) set_slot(m.from_a, {});
  if (m.from_b >= 0) set_slot(m.from_b, {});
  if (m.to_a >= 0) set_slot(m.to_a, std::move(a));
  if (m.to_b >= 0) set_slot(m.to_b, std::move(b));
  refresh_totals();
}

void SearchState::set_routes(const std::vector<std::pair<int, std::vector<int>>>& changes) {
  for (const auto& [slot, users] : changes) set_slot(slot, users);
  refresh_totals();
}

void SearchState::unassign(int user) {
  const int slot = slot_of_[user];
  if (slot < 0) return;
  std::vector<int> rest = slots_[slot].users;
  rest.erase(rest.begin() + pos_of_[user]);
  // Without a triangle inequality (explicit matrices) or with the visiting
  // restriction, the rest of a feasible route need not be feasible: then the
  // whole route is taken out.
  const Segment seg = model_->of(rest);
  if (!slot_feasible(seg, slot)) {
    unassigned_.insert(unassigned_.end(), slots_[slot].users.begin(), slots_[slot].users.end());
    set_slot(slot, {});
  } else {
    set_slot(slot, std::move(rest));
    unassigned_.push_back(user);
  }
  refresh_totals();
}

void SearchState::insert(const Move& m) {
  std::vector<int> seq;
  if (m.v >= 0) seq = slots_[m.v].users;
  seq.insert(seq.begin() + m.variant, m.u);
  std::erase(unassigned_, m.u);
  apply(m, std::move(seq), {});
}

void SearchState::set_slot(int slot, std::vector<int> users) {
  Slot& s = slots_[slot];
  for (int u : s.users)
    if (slot_of_[u] == slot) slot_of_[u] = pos_of_[u] = -1;
  remember(slot);
  touched_.push_back(slot);
  slot_changed_[slot] = ++clock_;
  s.users = std::move(users);
  const size_t m = s.users.size();
  s.prefix.resize(m);
  s.suffix.resize(m);
  // An empty slot keeps no arrays, as a fresh Slot{} (no piece of it is read).
  s.seats.assign(m > 0 ? m + 1 : 0, SeatKinds{});
  s.pinned.assign(pins_ && m > 0 ? m + 1 : 0, 0);
  s.edges.resize(m > 0 ? m - 1 : 0);
  for (size_t p = 0; p < m; ++p) {
    const int u = s.users[p];
    slot_of_[u] = slot;
    pos_of_[u] = static_cast<int>(p);
    s.prefix[p] = p == 0 ? model_->node(u) : model_->merge(s.prefix[p - 1], model_->node(u));
    s.seats[p + 1] = s.seats[p] + user_kinds_[u];
    if (pins_) s.pinned[p + 1] = s.pinned[p] + (instance().fixed_vehicle(u) >= 0 ? 1 : 0);
    if (p > 0) s.edges[p - 1] = instance().travel(s.users[p - 1], u);
  }
  for (size_t p = m; p-- > 0;)
    s.suffix[p] = p + 1 == m ? model_->node(s.users[p]) : model_->merge(model_->node(s.users[p]), s.suffix[p + 1]);
  s.ot = m == 0 ? 0 : model_->figures(s.prefix[m - 1], s.users, slot).ot;
  if (model_->has_trips()) refresh_bounds(model_->trips().vehicle_of(slot));
}

const RouteSegment& SearchState::whole(int slot) const {
  static const RouteSegment kEmpty{};
  const Slot& s = slots_[slot];
  return s.users.empty() ? kEmpty : s.prefix.back();
}

void SearchState::refresh_bounds(int vehicle) {
  const TripLayout& layout = model_->trips();
  const VehicleShift& shift = layout.shifts[static_cast<size_t>(vehicle)];
  const int first = layout.first_slot(vehicle);
  std::array<VehicleShift, limits::kMaxTrips> fresh{};
  // Forward: a trip may leave once the trips before it are back, each as early as it can be, plus the turnaround.
  double ready = shift.start;
  for (int t = 0; t < layout.trips; ++t) {
    fresh[t].start = ready;
    const RouteSegment& seg = whole(first + t);
    if (!seg.empty()) ready = model_->timing(seg, VehicleShift{ready, shift.end}).return_time + layout.turnaround;
  }
  // Backward: a trip must be back in time for the trips after it, each leaving as late as it can.
  double deadline = shift.end;
  for (int t = layout.trips; t-- > 0;) {
    fresh[t].end = deadline;
    const RouteSegment& seg = whole(first + t);
    if (!seg.empty())
      deadline =
          latest_departure(seg, model_->leg_out(seg.first), model_->leg_back(seg.last), model_->beta(), deadline) -
          layout.turnaround;
  }
  for (int t = 0; t < layout.trips; ++t) {
    const int slot = first + t;
    if (bounds_[slot] == fresh[t]) continue;
    bounds_[slot] = fresh[t];
    slot_changed_[slot] = ++clock_;                                  // its moves score anew
    if (slots_[slot].users.empty()) free_kinds_changed_ = ++clock_;  // and new routes on it
  }
}

bool SearchState::chain_holds(std::span<const std::pair<int, const RouteSegment*>> changed) const {
  if (!model_->has_trips()) return true;
  const TripLayout& layout = model_->trips();
  for (const auto& [slot, unused] : changed) {
    const int vehicle = layout.vehicle_of(slot), first = layout.first_slot(vehicle);
    const VehicleShift& shift = layout.shifts[static_cast<size_t>(vehicle)];
    double ready = shift.start;
    for (int t = 0; t < layout.trips; ++t) {
      const RouteSegment* seg = &whole(first + t);
      for (const auto& [s, replaced] : changed)
        if (s == first + t) seg = replaced;
      if (seg->empty()) continue;
      const RouteFigures f = model_->timing(*seg, VehicleShift{ready, shift.end});
      if (!f.timing_feasible) return false;
      ready = f.return_time + layout.turnaround;
    }
  }
  return true;
}

void SearchState::refresh_totals() {
  // After every change; recreate and the local search change a slot or two
  // at a time, some hundred times per iteration, so only what may have
  // changed is redone. The sum of OT is summed afresh when read (sum_ot():
  // no drift). The free slots are rebuilt only when a slot set since the
  // last refresh became free or used.
  sum_stale_ = true;
  // The top three by OT, ties to the lower slot. When no slot set since was
  // among them, the others are as they were, below them: the new top three
  // are the best of the old three and the slots set. (The first place is
  // the lowest slot of the max, as it always was; the skip marks read it.
  // Below it, equal OTs may stand in another order than before 66749f0,
  // which max_excluding cannot see: it returns values.)
  const auto enter = [this](int k) {
    Top t{slots_[k].ot, k};
    for (Top& slot : top_)
      if (slot.slot < 0 || t.ot > slot.ot || (t.ot == slot.ot && t.slot < slot.slot)) std::swap(slot, t);
  };
  const auto in_top = [this](int k) { return k == top_[0].slot || k == top_[1].slot || k == top_[2].slot; };
  bool rescan = !free_known_ || top_[2].slot < 0;
  for (int k : touched_) rescan |= in_top(k);
  if (rescan) {
    top_.fill(Top{});
    for (int k = 0; k < num_slots(); ++k)
      if (top_[2].slot < 0 || slots_[k].ot > top_[2].ot) enter(k);  // else it cannot enter (ties: a lower slot is in)
  } else {
    for (int k : touched_)
      if (!in_top(k)) enter(k);
  }
  bool free_changed = !free_known_;
  for (int k : touched_) free_changed |= slots_[k].users.empty() != static_cast<bool>(is_free_[k]);
  touched_.clear();
  if (!free_changed) return;
  new_free_slots_.clear();
  for (int k = 0; k < num_slots(); ++k) {
    is_free_[k] = slots_[k].users.empty();
    if (is_free_[k]) new_free_slots_.push_back({k, capacity_[k]});
  }
  free_known_ = true;
  if (new_free_slots_ != free_slots_) {
    std::swap(free_slots_, new_free_slots_);
    group_free_slots();
    note_free_kinds();
  }
}

// A cache written by a const function: a SearchState is used by one thread at a time.
double SearchState::sum_ot() const {
  if (sum_stale_) {
    sum_ot_ = 0;
    for (const Slot& s : slots_) sum_ot_ += s.ot;  // in slot order, as always: the same sum for the same slots
    sum_stale_ = false;
  }
  return sum_ot_;
}

void SearchState::note_free_kinds() {
  new_free_kinds_.assign(free_kinds_.size(), 0);
  for (const FreeSlot& f : free_slots_) {
    uint8_t& n = new_free_kinds_[kind_of_slot_[f.slot]];
    n = std::min<uint8_t>(n + 1, 2);
  }
  if (new_free_kinds_ != free_kinds_) {
    std::swap(free_kinds_, new_free_kinds_);
    free_kinds_changed_ = ++clock_;
  }
}

void SearchState::group_free_slots() {
  free_groups_.clear();

  for (const FreeSlot& f : free_slots_) {  // in index order: the first two per group are the lowest
    auto g = std::find_if(free_groups_.begin(), free_groups_.end(),
                          [&](const FreeGroup& x) { return x.capacity == f.capacity; });
    if (g == free_groups_.end()) {
      free_groups_.push_back({f.capacity, SeatKinds::of(f.capacity), f.slot, -1});
    } else if (g->second < 0) {
      g->second = f.slot;
    }
  }
  // fits_some_free's table: per wheelchair seats w, the most normal seats
  // of a free vehicle with at least w wheelchair seats (-1: none), and a
  // last entry -1 for more wheelchair seats than any free vehicle has.
  int64_t most_wheelchair = -1;
  for (const FreeGroup& g : free_groups_) most_wheelchair = std::max(most_wheelchair, g.kinds.wheelchair());
  free_fit_table_ = most_wheelchair < kMaxFreeFitTable;
  if (!free_fit_table_) return;
  most_normal_free_.assign(static_cast<size_t>(most_wheelchair + 2), -1);
  for (const FreeGroup& g : free_groups_)
    for (int64_t w = 0; w <= g.kinds.wheelchair(); ++w)
      most_normal_free_[w] = std::max(most_normal_free_[w], g.kinds.normal());
}

void SearchState::checkpoint() {
  end_trial();
  logging_ = true;
  saved_unassigned_ = unassigned_;
  saved_free_slots_ = free_slots_;
  saved_sum_ot_ = sum_ot_;
  saved_sum_stale_ = sum_stale_;
  saved_top_ = top_;
}

void SearchState::remember(int slot) {
  if (!logging_ || saved_[slot]) return;
  saved_[slot] = 1;
  if (saved_count_ == saved_slots_.size()) saved_slots_.emplace_back();
  SavedSlot& entry = saved_slots_[saved_count_++];
  entry.slot = slot;
  // A swap, not a copy: set_slot overwrites every field of the slot next, so
  // it may as well reuse the buffers of an old log entry.
  std::swap(entry.content, slots_[slot]);
}

void SearchState::rollback() {
  if (!logging_) return;
  // Users of the contents being thrown away first (some of them may have
  // been unassigned at the checkpoint), then the saved contents.
  for (size_t e = 0; e < saved_count_; ++e) {
    const int k = saved_slots_[e].slot;
    for (int u : slots_[k].users)
      if (slot_of_[u] == k) slot_of_[u] = pos_of_[u] = -1;
  }
  for (size_t e = 0; e < saved_count_; ++e) {
    SavedSlot& entry = saved_slots_[e];
    std::swap(slots_[entry.slot], entry.content);
    slot_changed_[entry.slot] = ++clock_;
    const std::vector<int>& users = slots_[entry.slot].users;
    for (size_t p = 0; p < users.size(); ++p) {
      slot_of_[users[p]] = entry.slot;
      pos_of_[users[p]] = static_cast<int>(p);
    }
  }
  if (model_->has_trips())  // the bounds are the contents' own: recomputed, not logged
    for (size_t e = 0; e < saved_count_; ++e) refresh_bounds(model_->trips().vehicle_of(saved_slots_[e].slot));
  std::swap(unassigned_, saved_unassigned_);
  std::swap(free_slots_, saved_free_slots_);
  group_free_slots();
  note_free_kinds();
  sum_ot_ = saved_sum_ot_;
  sum_stale_ = saved_sum_stale_;
  top_ = saved_top_;
  // The restored free slots are those of the checkpoint, when each slot was
  // free exactly when is_free_ said; the slots that changed since are back.
  for (size_t e = 0; e < saved_count_; ++e) {
    const int k = saved_slots_[e].slot;
    is_free_[k] = slots_[k].users.empty();
  }
  touched_.clear();
  end_trial();
}

void SearchState::commit() { end_trial(); }

bool SearchState::route_unchanged(int slot, const Neighbours& nb) const {
  const TestMark& t = route_tested_[slot];
  if (model_->has_trips() || !unchanged_since(t, slot)) return false;  // trips: see moves_unchanged
  for (int x : slots_[slot].users)
    for (int w : nb.of(x)) {
      const int other = slot_of_[w];
      if (other < 0) return false;  // which slot w was in at the test is unknown
      if (other != slot && !unchanged_since(t, other)) return false;
    }
  return true;
}

void SearchState::claim_tests(uint64_t owner) {
  if (owner == tests_owner_) return;
  tests_owner_ = owner;
  std::fill(tested_.begin(), tested_.end(), TestMark{});
  std::fill(route_tested_.begin(), route_tested_.end(), TestMark{});
}

void SearchState::end_trial() {
  for (size_t e = 0; e < saved_count_; ++e) saved_[saved_slots_[e].slot] = 0;
  saved_count_ = 0;
  logging_ = false;
}

SearchState::Snapshot SearchState::snapshot() const {
  Snapshot snap;
  snap.slot_users.reserve(slots_.size());
  for (const Slot& s : slots_) snap.slot_users.push_back(s.users);
  snap.unassigned = unassigned_;
  return snap;
}

void SearchState::restore(const Snapshot& snap) {
  end_trial();
  // Only the slots that differ are rebuilt; set_slot leaves a user that has
  // moved to a slot rebuilt earlier where it now is.
  for (int k = 0; k < num_slots(); ++k)
    if (slots_[k].users != snap.slot_users[k]) set_slot(k, snap.slot_users[k]);
  unassigned_ = snap.unassigned;
  refresh_totals();
}

bool SearchState::identical_to(const SearchState& o) const {
  return model_ == o.model_ && slots_ == o.slots_ && bounds_ == o.bounds_ && slot_of_ == o.slot_of_ &&
         pos_of_ == o.pos_of_ && unassigned_ == o.unassigned_ && free_slots_ == o.free_slots_ &&
         sum_ot() == o.sum_ot() && top_ == o.top_;
}

void SearchState::check_consistency() const {
  auto fail = [](const std::string& what) { throw InternalError("search state inconsistent: " + what); };
  std::vector<int> seen(instance().num_nodes(), 0);
  for (int k = 0; k < num_slots(); ++k) {
    const Slot& s = slots_[k];
    for (size_t p = 0; p < s.users.size(); ++p) {
      const int u = s.users[p];
      if (slot_of_[u] != k || pos_of_[u] != static_cast<int>(p)) fail("position of user " + std::to_string(u));
      ++seen[u];
    }
    const Segment seg = model_->of(s.users);
    if (std::fabs(model_->figures(seg, s.users, k).ot - s.ot) > 1e-9) fail("OT of slot " + std::to_string(k));
    if (!s.users.empty() && (!slot_feasible(seg, k) || !model_->fits(seg, k)))
      fail("slot " + std::to_string(k) + " infeasible");
  }
  if (model_->has_trips()) {  // the bounds are those of the contents, and every vehicle's chain holds
    SearchState fresh(*model_);
    fresh.load(to_routes());
    if (fresh.bounds_ != bounds_) fail("trip bounds");
    for (int k = 0; k < num_slots(); ++k) {
      const std::pair<int, const RouteSegment*> self{k, &whole(k)};
      if (!chain_holds({&self, 1})) fail("turnaround chain of slot " + std::to_string(k));
    }
  }
  for (int u : unassigned_) ++seen[u];
  for (int u = 1; u < instance().num_nodes(); ++u)
    if (seen[u] != 1) fail("user " + std::to_string(u) + " seen " + std::to_string(seen[u]) + " times");
  // The totals, against a recomputation.
  double sum = 0;
  std::vector<int> free;
  for (int k = 0; k < num_slots(); ++k) {
    sum += slots_[k].ot;
    if (slots_[k].users.empty()) free.push_back(k);
  }
  if (std::fabs(sum - sum_ot()) > 1e-9) fail("sum of OT");
  // The top three by OT, ties to the lower slot (refresh_totals' order,
  // which the skip marks read through the max's slot).
  std::vector<std::pair<double, int>> ranked;
  for (int k = 0; k < num_slots(); ++k) ranked.push_back({-slots_[k].ot, k});
  std::sort(ranked.begin(), ranked.end());
  for (size_t t = 0; t < top_.size(); ++t) {
    const Top expected = t < ranked.size() ? Top{-ranked[t].first, ranked[t].second} : Top{};
    if (top_[t].ot != expected.ot || top_[t].slot != expected.slot) fail("top OT " + std::to_string(t));
  }
  if (free.size() != free_slots_.size()) fail("free slots");
  for (int k = 0; k < num_slots() && free_known_; ++k)  // what refresh_totals trusts for the slots not set since
    if (static_cast<bool>(is_free_[k]) != slots_[k].users.empty()) fail("free mark of slot " + std::to_string(k));
  for (size_t f = 0; f < free.size(); ++f)
    if (free[f] != free_slots_[f].slot || !(free_slots_[f].capacity == capacity_[free[f]])) fail("free slots");
  // The grouped search for a free vehicle answers as core's rule does.
  int64_t most_wheel = 0, most_normal = 0;
  for (const SeatCount& c : capacity_) {
    most_wheel = std::max(most_wheel, c.wheelchair);
    most_normal = std::max(most_normal, c.normal);
  }
  for (int64_t w = 0; w <= most_wheel + 1; ++w)
    for (int64_t n = 0; n <= most_normal + 1; ++n) {
      const SeatCount need{w, n};
      const Load l{1, SeatKinds::of(need)};
      for (int exclude = -1; exclude < num_slots(); ++exclude) {
        const int rule =
            pick_free_vehicle(instance(), need, [&](int k) { return k != exclude && slots_[k].users.empty(); });
        const int scan = rule == kNoVehicle ? -1 : rule;
        if (best_free_slot(l, exclude) != scan) fail("free vehicle for a load");
        // The seat filter's test (a table, or a loop for big vehicles) agrees with the rule on whether one exists.
        if (exclude == -1 && fits_some_free(l.seats) != (scan >= 0)) fail("some free vehicle fits a load");
      }
    }
}

}  // namespace nctd::search
