#include "search/penalised_state.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/tolerance.h"
#include "search/search_state.h"

namespace nctd::search {

PenalisedState::PenalisedState(const SegmentModel& model, const Penalties& penalties)
    : model_(&model), penalties_(penalties) {
  // A deviation weight makes a route's cost a function of its whole sequence
  // (core/deviation_schedule.h), not a segment figure.
  if (model.prices_deviation())
    throw InputError("weights.deviation", "the population search cannot price deviation from the requested pickups");
  const Instance& inst = model.instance();
  routes_.resize(inst.num_vehicles());
  capacity_.resize(inst.num_vehicles());
  for (int k = 0; k < inst.num_vehicles(); ++k)
    capacity_[k] = SeatCount{inst.wheelchair_seats(k), inst.normal_seats(k)};
  slot_of_.assign(inst.num_nodes(), -1);
  pos_of_.assign(inst.num_nodes(), -1);
}

void PenalisedState::load(const std::vector<std::vector<int>>& slot_users, bool allow_missing) {
  const Instance& inst = instance();
  if (static_cast<int>(slot_users.size()) != num_slots())
    throw InternalError("PenalisedState::load: one list per vehicle");
  std::vector<int> seen(inst.num_nodes(), 0);
  for (int k = 0; k < num_slots(); ++k)
    for (int u : slot_users[k]) {
      if (u < 1 || u > inst.num_users() || seen[u]++)
        throw InternalError("PenalisedState::load: user " + std::to_string(u) + " out of range or twice");
      if (inst.fixed_vehicle(u) >= 0 && inst.fixed_vehicle(u) != k)
        throw InternalError("PenalisedState::load: a user fixed to a vehicle is in another slot");
    }
  std::fill(slot_of_.begin(), slot_of_.end(), -1);
  std::fill(pos_of_.begin(), pos_of_.end(), -1);
  for (int u = 1; u <= inst.num_users() && !allow_missing; ++u)
    if (!seen[u]) throw InternalError("PenalisedState::load: user " + std::to_string(u) + " in no route");
  for (int k = 0; k < num_slots(); ++k) set_route(k, slot_users[k]);
  refresh_totals();
}

std::vector<std::vector<int>> PenalisedState::slot_users() const {
  std::vector<std::vector<int>> out(routes_.size());
  for (size_t k = 0; k < routes_.size(); ++k) out[k] = routes_[k].users;
  return out;
}

void PenalisedState::set_penalties(const Penalties& p) {
  penalties_ = p;
  for (Route& r : routes_) r.penalty = r.viol.price(penalties_);
  refresh_totals();
}

double PenalisedState::objective() const { return model_->objective().plan_cost(sum_ot_, max_ot(), num_slots()); }

double PenalisedState::cost() const { return objective() + sum_penalty_; }

Violations PenalisedState::violations() const {
  Violations v;
  for (const Route& r : routes_) v += r.viol;
  return v;
}

Segment PenalisedState::piece(int slot, int i, int j) const {
  Segment s;
  append_piece(s, slot, i, j);
  return s;
}

void PenalisedState::append_piece(Segment& acc, int slot, int i, int j) const {
  const Route& r = routes_[slot];
  if (i >= j) return;
  if (i == 0) return model_->append(acc, r.prefix[j - 1]);
  if (j == static_cast<int>(r.users.size())) return model_->append(acc, r.suffix[i]);
  for (int p = i; p < j; ++p) model_->append(acc, model_->node(r.users[p]));
}

PenalisedState::Priced PenalisedState::price(const Segment& s, int slot) const {
  Priced p;
  if (s.empty()) return p;
  const RouteFigures f = model_->timing(s, slot);
  p.ot = model_->objective().route_cost(f.travel, f.stay, 0);
  // Each excess counts only past the tolerance timing_feasible allows, so
  // that no violation is exactly timing_feasible && seats && no pair.
  auto over = [](double x) { return x > kTimeEps ? x : 0.0; };
  // A shift that begins after the route's latest start makes it late by the difference (route_timing).
  const double shift_first = instance().shift(slot).start + model_->leg_out(s.first);
  p.viol.time = over(s.time_warp) + over(f.return_time - f.deadline) +
                over(s.ride_to_last + s.last_task + model_->leg_back(s.last)) + over(f.return_time + s.ride_pairs) +
                Violations::kArcMinutes * s.forbidden_arcs +
                over(shift_first - std::max(s.latest_start, s.earliest_start));
  const SeatCount& cap = capacity_[slot];
  p.viol.seats = static_cast<double>(std::max<int64_t>(0, s.seats.wheelchair - cap.wheelchair) +
                                     std::max<int64_t>(0, s.seats.normal - cap.normal));
  p.viol.pairs = s.conflicts;
  return p;
}

Segment PenalisedState::fold(const RoutePlan& r) const {
  Segment s;
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    if (part.user > 0) {
      model_->append(s, model_->node(part.user));
    } else {
      append_piece(s, part.slot, part.i, part.j);
    }
  }
  return s;
}

bool PenalisedState::pins_hold(const RoutePlan& r, int slot) const {
  const Instance& inst = instance();
  if (!inst.has_fixed_vehicles()) return true;
  auto ok = [&](int u) { return inst.fixed_vehicle(u) < 0 || inst.fixed_vehicle(u) == slot; };
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    if (part.user > 0) {
      if (!ok(part.user)) return false;
    } else if (part.slot != slot) {
      for (int q = part.i; q < part.j; ++q)
        if (!ok(routes_[part.slot].users[q])) return false;
    }
  }
  return true;
}

double PenalisedState::max_excluding(int a, int b) const {
  for (const Top& t : top_)
    if (t.slot != a && t.slot != b) return t.ot;
  return 0;
}

double PenalisedState::cost_lower_bound(const RoutePlan& r) const {
  const Instance& inst = instance();
  double travel = 0, tasks = 0;
  int first = 0, last = 0;
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    int head, tail;
    if (part.user > 0) {
      head = tail = part.user;
      tasks += inst.task(part.user);
    } else {
      const Route& from = routes_[part.slot];
      head = from.users[part.i];
      tail = from.users[part.j - 1];
      travel += from.travel_to[part.j - 1] - from.travel_to[part.i];
      tasks += from.tasks_before[part.j] - from.tasks_before[part.i];
    }
    if (first == 0) {
      first = head;
    } else {
      travel += inst.travel(last, head);
    }
    last = tail;
  }
  if (first == 0) return 0;
  travel += model_->leg_out(first) + model_->leg_back(last);
  return model_->objective().route_cost(travel, tasks, 0);
}

bool PenalisedState::provably_not_improving(const Plan& plan) const {
  const int a = plan.from_a, b = plan.from_b;
  const double lb_a = cost_lower_bound(plan.a), lb_b = b >= 0 ? cost_lower_bound(plan.b) : 0;
  double sum_change = lb_a - routes_[a].ot, penalties = routes_[a].penalty;
  double new_max = std::max(max_excluding(a, b), lb_a);
  if (b >= 0) {
    sum_change += lb_b - routes_[b].ot;
    penalties += routes_[b].penalty;
    new_max = std::max(new_max, lb_b);
  }
  const double bound = model_->objective().delta(0, max_ot(), sum_change, new_max, num_slots()) - penalties;
  // The move's own tolerance (PenalisedMove::scale), twice: once for the
  // improvement test, once for the bound's rounding (another order of sums).
  const double scale = std::fabs(routes_[a].ot) + (b >= 0 ? std::fabs(routes_[b].ot) : 0) + penalties;
  return bound > 2 * kImproveEps * (1 + scale);
}

PenalisedMove PenalisedState::evaluate(const Plan& plan, bool improving_only) const {
  PenalisedMove m;
  const int a = plan.from_a, b = plan.from_b;
  if (a < 0 || a == b || !pins_hold(plan.a, a) || (b >= 0 && !pins_hold(plan.b, b))) return m;
  if (improving_only && provably_not_improving(plan)) return m;
  const Priced pa = price(fold(plan.a), a);
  double sum_change = pa.ot - routes_[a].ot;
  double penalty_change = pa.viol.price(penalties_) - routes_[a].penalty;
  m.balance = square_change(routes_[a].ot, pa.ot);
  m.scale = std::fabs(routes_[a].ot) + routes_[a].penalty;
  double new_max = std::max(max_excluding(a, b), pa.ot);
  if (b >= 0) {
    const Priced pb = price(fold(plan.b), b);
    sum_change += pb.ot - routes_[b].ot;
    penalty_change += pb.viol.price(penalties_) - routes_[b].penalty;
    m.balance += square_change(routes_[b].ot, pb.ot);
    m.scale += std::fabs(routes_[b].ot) + routes_[b].penalty;
    new_max = std::max(new_max, pb.ot);
  }
  m.delta = model_->objective().delta(0, max_ot(), sum_change, new_max, num_slots()) + penalty_change;
  m.valid = true;
  return m;
}

std::vector<int> PenalisedState::build(const RoutePlan& r) const {
  std::vector<int> out;
  append_plan_users(
      r, [&](int slot) -> const std::vector<int>& { return routes_[slot].users; }, out);
  return out;
}

void PenalisedState::apply(const Plan& plan) {
  std::vector<int> a = build(plan.a);
  std::vector<int> b = plan.from_b >= 0 ? build(plan.b) : std::vector<int>{};
  set_route(plan.from_a, std::move(a));
  if (plan.from_b >= 0) set_route(plan.from_b, std::move(b));
  refresh_totals();
}

void PenalisedState::set_route(int slot, std::vector<int> users) {
  Route& r = routes_[slot];
  if (!r.viol.none()) --broken_routes_;
  r.users = std::move(users);
  const int m = static_cast<int>(r.users.size());
  r.prefix.resize(m);
  r.suffix.resize(m);
  r.travel_to.resize(m);
  r.tasks_before.resize(m + 1);
  const Instance& inst = instance();
  if (m > 0) r.tasks_before[0] = 0, r.travel_to[0] = 0;
  for (int p = 0; p < m; ++p) {
    r.tasks_before[p + 1] = r.tasks_before[p] + inst.task(r.users[p]);
    if (p > 0) r.travel_to[p] = r.travel_to[p - 1] + inst.travel(r.users[p - 1], r.users[p]);
  }
  for (int p = 0; p < m; ++p) {
    const int u = r.users[p];
    r.prefix[p] = p == 0 ? model_->node(u) : model_->merge(r.prefix[p - 1], model_->node(u));
    slot_of_[u] = slot;
    pos_of_[u] = p;
  }
  for (int p = m - 1; p >= 0; --p)
    r.suffix[p] = p == m - 1 ? model_->node(r.users[p]) : model_->merge(model_->node(r.users[p]), r.suffix[p + 1]);
  const Priced pr = price(m > 0 ? r.prefix.back() : Segment{}, slot);
  r.ot = pr.ot;
  r.viol = pr.viol;
  r.penalty = r.viol.price(penalties_);
  if (!r.viol.none()) ++broken_routes_;
  r.changed = ++clock_;
}

void PenalisedState::refresh_totals() {
  sum_ot_ = sum_penalty_ = 0;
  top_ = {};
  for (int k = 0; k < num_slots(); ++k) {
    const Route& r = routes_[k];
    sum_ot_ += r.ot;
    sum_penalty_ += r.penalty;
    Top t{r.ot, k};
    for (Top& x : top_)
      if (x.slot < 0 || t.ot > x.ot) std::swap(x, t);
  }
}

void PenalisedState::check_consistency() const {
  const Instance& inst = instance();
  double sum = 0, max = 0;
  int broken = 0;
  for (int k = 0; k < num_slots(); ++k) {
    const Route& r = routes_[k];
    broken += r.viol.none() ? 0 : 1;
    const Segment whole = model_->of(r.users);
    if (whole != (r.users.empty() ? Segment{} : r.prefix.back()))
      throw InternalError("PenalisedState: slot " + std::to_string(k) + " prefix differs from its fold");
    const Priced p = price(whole, k);
    if (p.ot != r.ot || p.viol.time != r.viol.time || p.viol.seats != r.viol.seats || p.viol.pairs != r.viol.pairs)
      throw InternalError("PenalisedState: slot " + std::to_string(k) + " figures differ from a re-pricing");
    for (size_t q = 0; q < r.users.size(); ++q)
      if (slot_of_[r.users[q]] != k || pos_of_[r.users[q]] != static_cast<int>(q))
        throw InternalError("PenalisedState: user positions out of date");
    sum += r.ot;
    max = std::max(max, r.ot);
  }
  if (std::fabs(sum - sum_ot_) > 1e-9 * std::max(1.0, sum) || max != max_ot() || broken != broken_routes_)
    throw InternalError("PenalisedState: totals out of date");
  (void)inst;
}

}  // namespace nctd::search
