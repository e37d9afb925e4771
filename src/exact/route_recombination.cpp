#include "exact/route_recombination.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/pairs.h"
#include "core/route_segment.h"
#include "core/tolerance.h"
#include "exact/set_partition.h"
#include "milp/cbc_solve.h"

namespace nctd::exact {

bool recombination_applies(const Instance& inst, const Objective& objective) {
  // Its routes are vehicle-free (one per seat kind): a shift would make a route's feasibility the vehicle's.
  if (inst.num_users() < 1 || inst.num_users() > kMaxUsers || objective.prices_deviation() || inst.has_shifts())
    return false;
  for (int u = 1; u <= inst.num_users(); ++u)
    if (inst.fixed_vehicle(u) >= 0) return false;
  return true;
}

RouteRecombination::RouteRecombination(const Instance& inst, const Objective& objective, uint64_t seed)
    : inst_(inst), objective_(objective), seed_(seed) {
  for (int v = 0; v < inst.num_vehicles(); ++v) capacities_.push_back(capacity_of(inst, v));
}

void RouteRecombination::add(const std::vector<int>& route) {
  if (route.empty()) return;
  UserMask users = 0;
  for (int u : route) {
    if (u < 1 || u > inst_.num_users() || (users & user_bit(u))) return;
    users |= user_bit(u);
  }
  const auto it = index_.find(users);
  if (it != index_.end() && pool_.routes[it->second].order == route) return;  // the common case: seen as it is
  const RouteSegment seg = segment_of(inst_, route);
  const RouteFigures f = route_figures(inst_, objective_, seg);
  if (!f.timing_feasible || seg.time_warp > kTimeEps) return;
  if (std::none_of(capacities_.begin(), capacities_.end(), [&](const SeatCount& c) { return seats_fit(seg.seats, c); }))
    return;
  if (has_conflict(inst_, route)) return;
  if (it == index_.end()) {
    index_.emplace(users, pool_.routes.size());
    pool_.routes.push_back({users, route, f.ot, seg.seats});
  } else if (f.ot < pool_.routes[it->second].ot) {
    pool_.routes[it->second].ot = f.ot;
    pool_.routes[it->second].order = route;
  }
}

std::optional<Solution> RouteRecombination::solve(const Solution& best, StopToken& stop) {
  if (broken_ || pool_.routes.empty()) return std::nullopt;
  const Evaluation incumbent = evaluate(inst_, best, objective_);
  if (!incumbent.feasible) return std::nullopt;
  // Least total OT over the pool's routes within the best plan's max OT:
  // every plan of them has a max no higher and so scores at most the best's.
  // This minimises a bound of the objective, not the objective: a plan of a
  // lower max and a slightly higher total can be missed. The max term's own
  // rows (exact/set_partition.h) would not miss it, but their LP is weak:
  // CBC did not close the root of a 1,700-route pool in 0.9 s, where this
  // model's, nearly integral, solves in 0.1-0.5 s. Without a max term the
  // cap would only remove routes: the least total is then over all of them.
  const double cap = objective_.max_weight() > 0 ? incumbent.max_ot + kTimeEps : milp::kInf;
  RoutePool capped;
  for (const PoolRoute& r : pool_.routes)
    if (r.ot <= cap) capped.routes.push_back(r);
  milp::LinearProgram lp;
  try {
    lp = build_total_ot_lp(inst_, capped);
  } catch (const InputError&) {  // more seat kinds than Hall's rows allow: not for this day
    broken_ = true;
    return std::nullopt;
  }
  std::fill(lp.integer.begin(), lp.integer.end(), true);
  std::vector<double> warm(lp.num_cols(), 0.0);
  const std::optional<std::vector<size_t>> chosen = pool_routes_of_plan(capped, best);
  bool warm_ok = chosen.has_value();
  if (chosen)
    for (size_t r : *chosen) warm[r] = 1;
  warm_ok = warm_ok && lp.max_violation(warm) <= 1e-6;
  milp::CbcSettings cs;
  cs.stop = &stop;
  cs.seed = static_cast<int>(seed_ % 1000000);
  cs.warm_start = warm_ok ? &warm : nullptr;
  cs.warm_start_verified = warm_ok;
  cs.dual_simplex = true;
  const milp::CbcOutcome mip = milp::run_cbc(lp, cs);
  if (!mip.error.empty() || mip.values.empty()) return std::nullopt;
  std::optional<Solution> plan = plan_from_columns(inst_, capped, mip.values);
  if (!plan) return std::nullopt;
  const Evaluation after = evaluate(inst_, *plan, objective_);
  if (!after.feasible || after.objective >= incumbent.objective - Objective::kCostEps) return std::nullopt;
  return plan;
}

}  // namespace nctd::exact
