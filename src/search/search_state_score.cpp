// Scoring moves on the search state: the hot path of the local search and of
// recreate. A move is judged cheapest check first: for the local search a
// lower bound of its delta (nearly all its moves fail here; the operators'
// seat filter, exchange_may_seat, has put aside most unseatable ones before
// they were built), seats and vehicles (integers), the junctions between its parts (a
// precomputed necessary condition, SegmentModel::may_follow), the time fold
// of each new route (stops as soon as it is late), incompatible pairs
// (bitsets), and only then the objective. Every figure is computed with the
// same merges in the same order as folding whole segments would, so the
// scores are bit for bit those of figures(merge(...)); the order of the
// checks only saves work (a move the bound refuses is returned invalid, not
// priced: the local search takes improving moves only).
#include <algorithm>
#include <cmath>

#include "core/tolerance.h"
#include "search/search_state.h"

namespace nctd::search {

double SearchState::max_excluding(int s1, int s2) const {
  for (const Top& t : top_) {
    if (t.slot >= 0 && (t.slot == s1 || t.slot == s2)) continue;
    return t.ot;  // an unfilled entry (fewer than three slots) holds 0
  }
  return 0;
}

int SearchState::best_free_slot(const Load& l, int exclude) const {
  // Core's pick_free_vehicle over the free slots but exclude, one group at a
  // time (see FreeGroup), with the rule's precomputed ranks.
  // A load with fixed users fits only their vehicle (each such vehicle is a
  // group of its own: capacities with fixed vehicles carry their tag).
  const std::vector<int>& rank = free_rank_[l.seats.wheelchair() > 0 ? 1 : 0];
  int best = -1;
  for (const FreeGroup& g : free_groups_) {
    if (!l.seats.fits(g.kinds)) continue;
    const int slot = g.first == exclude ? g.second : g.first;
    if (slot >= 0 && (l.pin == kNoPin || l.pin == slot) && (best < 0 || rank[slot] < rank[best])) best = slot;
  }
  return best;
}

const Segment* SearchState::stored_piece(int slot, int i, int j) const {
  const Slot& s = slots_[slot];
  if (i == 0) return &s.prefix[j - 1];  // as piece(): a whole route is its last prefix
  if (j == static_cast<int>(s.users.size())) return &s.suffix[i];
  return nullptr;
}

bool SearchState::junctions_allowed(const RoutePlan& r) const {
  int last = 0;  // last user of the previous part
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    const int first = part.user > 0 ? part.user : slots_[part.slot].users[part.i];
    if (last > 0) {
      if (!model_->may_follow(last, first)) return false;
      // The merge reads this travel time next: start the (often uncached)
      // load now so that the loads of all junctions overlap.
      __builtin_prefetch(instance().travel_address(last, first));
    }
    last = part.user > 0 ? part.user : slots_[part.slot].users[part.j - 1];
  }
  return true;
}

// Adds to l (an out-parameter: returning the small struct by value cost a
// store-forwarding stall on this hot path).
void SearchState::add_load(const RoutePlan& r, Load& l) const {
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    l = l + (part.user > 0 ? user_load(part.user) : piece_load(part.slot, part.i, part.j));
  }
}

bool SearchState::fold_core(const RoutePlan& r, RouteSegment& out) const {
  out = RouteSegment{};
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    const int first = part.user > 0 ? part.user : slots_[part.slot].users[part.i];
    const double edge = out.empty() ? 0 : instance().travel(out.last, first);  // prefetched by junctions_allowed
    // Every arc merged over is allowed (junctions_allowed, and the slots'
    // routes are feasible), hence `true`: the bits of merge_core.
    if (part.user > 0) {
      out.append(node(part.user), edge, true);
    } else if (const Segment* stored = stored_piece(part.slot, part.i, part.j)) {
      out.append(*stored, edge, true);
    } else {  // a middle piece is merged on its own first, as piece() does
      const Slot& s = slots_[part.slot];
      RouteSegment mid = node(s.users[part.i]);
      for (int q = part.i + 1; q < part.j; ++q) mid.append(node(s.users[q]), s.edges[q - 1], true);
      out.append(mid, edge, true);
    }
    if (out.time_warp > kTimeEps) return false;
  }
  return true;
}

// Pieces of slot routes hold no pair themselves (the routes are feasible), so
// the new route holds one exactly when two of its parts do between them.
bool SearchState::pairs_free(const RoutePlan& r) const {
  if (!model_->has_pairs() || r.count < 2) return true;
  PairBits seen;
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    PairBits bits;
    if (part.user > 0) {
      bits = node(part.user).pairs;
    } else if (const Segment* stored = stored_piece(part.slot, part.i, part.j)) {
      bits = stored->pairs;
    } else {
      for (int q = part.i; q < part.j; ++q) bits.add(node(slots_[part.slot].users[q]).pairs);
    }
    if (seen.any_cross(bits)) return false;
    seen.add(bits);
  }
  return true;
}

// Vehicles for the new contents: keep the slots; else swap the two vehicles;
// else move a content that does not fit to the free vehicle that core's
// free-vehicle rule prefers for it. OT does not depend on the vehicle, so this only decides validity.
bool SearchState::choose_vehicles(int from_a, const Load& a, int from_b, const Load& b, int& to_a, int& to_b) const {
  to_a = to_b = -1;
  const bool real_a = from_a >= 0, real_b = from_b >= 0;
  if (real_a && fits(a, from_a) && (!real_b || fits(b, from_b)) && (real_b || b.empty())) {
    to_a = a.empty() ? -1 : from_a;
    to_b = b.empty() ? -1 : from_b;
  } else if (real_a && real_b && fits(a, from_b) && fits(b, from_a)) {
    to_a = a.empty() ? -1 : from_b;
    to_b = b.empty() ? -1 : from_a;
  } else {
    if (!a.empty()) {
      to_a = real_a && fits(a, from_a) ? from_a : best_free_slot(a, -1);
      if (to_a < 0) return false;
    }
    if (!b.empty()) {
      to_b = real_b && fits(b, from_b) && from_b != to_a ? from_b : best_free_slot(b, to_a);
      if (to_b < 0) return false;
    }
  }
  return true;
}

// Each slot's bounds hold while the vehicle's other trips stay as they are; when the move writes two slots of
// one vehicle (or writes one and empties another of it), the whole chain is checked with both.
bool SearchState::two_trips_chain(const Plan& plan, const RouteSegment& a, int to_a, const RouteSegment& b,
                                  int to_b) const {
  static const RouteSegment kEmpty{};
  std::array<std::pair<int, const RouteSegment*>, 4> changed{};
  size_t count = 0;
  if (to_a >= 0) changed[count++] = {to_a, &a};
  if (to_b >= 0) changed[count++] = {to_b, &b};
  for (int from : {plan.from_a, plan.from_b})
    if (from >= 0 && from != to_a && from != to_b) changed[count++] = {from, &kEmpty};
  const TripLayout& layout = model_->trips();
  bool shared = false;
  for (size_t i = 0; i < count; ++i)
    for (size_t j = i + 1; j < count; ++j)
      shared |= layout.vehicle_of(changed[i].first) == layout.vehicle_of(changed[j].first);
  return !shared || chain_holds({changed.data(), count});
}

void SearchState::refit_to_shift(const Load& l, const RouteSegment& seg, int taken, int& to, RouteFigures& f) const {
  const std::vector<int>& rank = free_rank_[l.seats.wheelchair() > 0 ? 1 : 0];
  int best = -1;
  for (const FreeSlot& free : free_slots_) {
    if (free.slot == taken || !fits(l, free.slot) || (best >= 0 && rank[free.slot] >= rank[best])) continue;
    const RouteFigures g = slot_timing(seg, free.slot);
    if (!g.timing_feasible) continue;
    best = free.slot;
    f = g;
  }
  if (best >= 0) to = best;
}

double SearchState::cost_of(const RoutePlan& r, const RouteFigures& timing, int vehicle) const {
  if (!model_->prices_deviation()) return model_->cost(timing, {});
  thread_local std::vector<int> users;  // the sequence itself: a deviation-priced cost depends on all of it
  users.clear();
  append_plan_users(
      r, [&](int slot) -> const std::vector<int>& { return slots_[slot].users; }, users);
  return model_->cost(timing, users, vehicle);
}

// A lower bound of the cost of new contents from their parts alone. Its
// travel is exactly the route's (inside the parts, across the junctions, and
// the legs to and from the facility), and merging never shortens a part's
// stay (RouteSegment::append adds only waiting), so route_cost(travel, sum of
// the parts' stays) cannot exceed the route's cost, whose weights are not
// negative. A piece in the middle of a route counts its users' own stays.
// Only without a deviation weight (its cost is not a segment figure).
double SearchState::cost_lower_bound(const RoutePlan& r) const {
  if (r.count == 0) return 0;
  double travel = 0, stay = 0;
  int first = 0, last = 0;
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    const int head = part.user > 0 ? part.user : slots_[part.slot].users[part.i];
    if (p == 0) {
      first = head;
    } else {
      travel += instance().travel(last, head);
    }
    if (part.user > 0) {
      stay += node(part.user).duration;  // a user alone: its task
    } else if (const Segment* stored = stored_piece(part.slot, part.i, part.j)) {
      travel += stored->travel;
      stay += stored->duration - stored->travel;
    } else {
      const Slot& s = slots_[part.slot];
      for (int q = part.i; q < part.j; ++q) stay += node(s.users[q]).duration;
      for (int q = part.i; q + 1 < part.j; ++q) travel += s.edges[q];
    }
    last = part.user > 0 ? part.user : slots_[part.slot].users[part.j - 1];
  }
  travel += model_->leg_out(first) + model_->leg_back(last);
  return model_->objective().route_cost(travel, stay, 0);
}

// The delta from the lower bounds of both new routes bounds the move's delta
// from below (the delta grows with the sum and the max). The margin absorbs
// the rounding of the bound's other order of sums (some 1e-15 of the costs,
// here allowed 1e-12).
bool SearchState::provably_not_improving(const Plan& plan) const {
  if (model_->prices_deviation() || model_->has_trips()) return false;  // trips: the max is a vehicle's sum
  const double old_a = plan.from_a >= 0 ? slots_[plan.from_a].ot : 0;
  const double old_b = plan.from_b >= 0 ? slots_[plan.from_b].ot : 0;
  const double low_a = cost_lower_bound(plan.a), low_b = cost_lower_bound(plan.b);
  const double low_max = std::max({max_excluding(plan.from_a, plan.from_b), low_a, low_b});
  const double low_delta =
      model_->objective().delta(0, max_ot(), (low_a + low_b) - (old_a + old_b), low_max, num_slots());
  const double rounding = 1e-12 * prune_weight_ * (old_a + old_b + low_a + low_b + max_ot());
  return low_delta > kPruneMargin + rounding;
}

// flatten: the checks above are inlined into their one caller on the hot path.
[[gnu::flatten]] Move SearchState::score(const Plan& plan, bool improving_only) const {
  Move m;
  // The bound first: the operators' seat filter (exchange_may_seat) has
  // already put aside nearly every move without vehicles, and the bound
  // refuses nearly all the others.
  if (improving_only && provably_not_improving(plan)) return m;
  Load load_a, load_b;
  add_load(plan.a, load_a);
  add_load(plan.b, load_b);
  int to_a = -1, to_b = -1;
  if (!choose_vehicles(plan.from_a, load_a, plan.from_b, load_b, to_a, to_b)) return m;
  if (!junctions_allowed(plan.a) || !junctions_allowed(plan.b)) return m;
  RouteSegment a, b;
  if (!fold_core(plan.a, a) || !fold_core(plan.b, b)) return m;
  RouteFigures fa = to_a >= 0 ? slot_timing(a, to_a) : model_->timing(a),
               fb = to_b >= 0 ? slot_timing(b, to_b) : model_->timing(b);
  if (model_->has_shifts()) {  // the vehicles were chosen by seats: a route outside its shift may fit a free one
    if (!a.empty() && !fa.timing_feasible) refit_to_shift(load_a, a, to_b, to_a, fa);
    if (!b.empty() && !fb.timing_feasible) refit_to_shift(load_b, b, to_a, to_b, fb);
  }
  if (!fa.timing_feasible || !fb.timing_feasible || !pairs_free(plan.a) || !pairs_free(plan.b)) return m;
  if (model_->has_trips() && !two_trips_chain(plan, a, to_a, b, to_b)) return m;

  const bool real_a = plan.from_a >= 0, real_b = plan.from_b >= 0;
  const double old_a = real_a ? slots_[plan.from_a].ot : 0, old_b = real_b ? slots_[plan.from_b].ot : 0;
  const double new_a = a.empty() ? 0 : cost_of(plan.a, fa, to_a), new_b = b.empty() ? 0 : cost_of(plan.b, fb, to_b);
  double new_max = 0;
  if (model_->has_trips()) {  // the max over vehicles: the from slots emptied, the to slots filled
    const std::array<std::pair<int, double>, 4> replaced{
        {{plan.from_a, 0.0}, {plan.from_b, 0.0}, {to_a, new_a}, {to_b, new_b}}};
    new_max = max_after(replaced);
  } else {
    new_max = std::max({max_excluding(plan.from_a, plan.from_b), new_a, new_b});
  }
  // The sum changes by what the two slots change, computed from them alone:
  // through the total (sum - old + new) its rounding would make the score of
  // a move depend on every other route, and skipping unchanged moves
  // (local_search.cpp) needs a score that depends only on the two slots and
  // the globals.
  const double sum_change = (new_a + new_b) - (old_a + old_b);

  m.valid = true;
  m.delta = model_->objective().delta(0, plan_max(), sum_change, new_max, num_slots());
  m.balance = square_change(old_a, new_a) + square_change(old_b, new_b);
  // A change within the rounding of the costs involved is no change: costs
  // far above 1 (a cost per vehicle, large weights) round by more than
  // kCostEps, and two orders of merging one route may differ by that much.
  // Both allowances stay below 1e-9 while the costs involved sum to under
  // some 1000 (the paper's days: 50-300), so there they change nothing.
  const double scale = old_a + old_b + new_a + new_b + max_ot();
  if (std::fabs(m.delta) <= 1e-13 * prune_weight_ * scale) m.delta = 0;
  if (std::fabs(m.balance) <= 1e-15 * scale * scale) m.balance = 0;
  m.from_a = plan.from_a;
  m.from_b = plan.from_b;
  m.to_a = to_a;
  m.to_b = to_b;
  return m;
}

Move SearchState::score_insertion(int user, int slot, int pos) const {
  Plan plan;
  plan.from_a = slot;  // -1: a route of its own on a free vehicle
  if (slot >= 0) plan.a.piece(slot, 0, pos);
  plan.a.user(user);
  if (slot >= 0) plan.a.piece(slot, pos, size(slot));
  Move m = score(plan);
  m.u = user;
  m.v = slot;
  m.variant = pos;
  return m;
}

Move SearchState::best_insertion(int user, std::span<const int> near, bool allow_new_route) const {
  Move best;
  for (int w : near) {
    const int slot = slot_of_[w];
    if (slot < 0) continue;
    for (int pos : {pos_of_[w], pos_of_[w] + 1}) {
      const Move m = score_insertion(user, slot, pos);
      if (better(m, best)) best = m;
    }
  }
  return consider_new_route(user, allow_new_route, best);
}

Move SearchState::best_insertion_anywhere(int user, bool allow_new_route) const {
  Move best;
  for (int slot = 0; slot < num_slots(); ++slot) {
    if (size(slot) == 0) continue;
    for (int pos = 0; pos <= size(slot); ++pos) {
      const Move m = score_insertion(user, slot, pos);
      if (better(m, best)) best = m;
    }
  }
  return consider_new_route(user, allow_new_route, best);
}

Move SearchState::consider_new_route(int user, bool allow_new_route, Move best) const {
  if (allow_new_route && has_free_slot()) {
    const Move m = score_insertion(user, -1, 0);
    if (better(m, best)) best = m;
  }
  return best;
}

}  // namespace nctd::search
