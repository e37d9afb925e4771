#include "engine/stable_vehicles.h"

#include <cmath>
#include <vector>

#include "core/assignment.h"
#include "core/errors.h"

namespace nctd::engine {

Solution keep_vehicles(const Instance& day, const Solution& plan, const std::map<std::string, EarlierStop>& earlier,
                       const Objective& objective, double call_minutes) {
  std::vector<char> held(static_cast<size_t>(day.num_vehicles()), 0);
  std::vector<size_t> movable;  // routes whose vehicle may change
  for (size_t r = 0; r < plan.routes.size(); ++r) {
    const Route& route = plan.routes[r];
    if (route.vehicle == kNoVehicle || route.users.empty()) continue;
    if (route.locked) {
      held[static_cast<size_t>(route.vehicle)] = 1;
      continue;
    }
    movable.push_back(r);
  }
  std::vector<int> free;  // vehicles no locked route holds
  for (int k = 0; k < day.num_vehicles(); ++k)
    if (!held[static_cast<size_t>(k)]) free.push_back(k);
  if (movable.empty()) return plan;
  const Evaluation scored = evaluate(day, plan, objective);  // the times do not depend on the vehicle chosen below
  // Cost per (route, vehicle): the users it leaves to call (1 each), less a hundredth for each user kept on
  // their vehicle though retimed (so that ties prefer fewer moves), less a thousandth for the plan's own
  // vehicle (so that a tie changes nothing).
  std::vector<std::vector<double>> cost(movable.size(), std::vector<double>(free.size(), kForbidden));
  for (size_t i = 0; i < movable.size(); ++i) {
    const Route& route = plan.routes[movable[i]];
    for (size_t c = 0; c < free.size(); ++c) {
      const int k = free[c];
      if (day.has_shifts() && !(day.shift(k) == day.shift(route.vehicle))) continue;
      if (k != route.vehicle && !route_feasible(day, k, route.users)) continue;
      double calls = 0, kept_retimed = 0;
      const std::vector<double>& times = scored.routes[movable[i]].schedule.pickups;
      for (size_t p = 0; p < route.users.size(); ++p) {
        const auto it = earlier.find(day.user_id(route.users[p]));
        if (it == earlier.end()) continue;  // added: called whatever the vehicle
        const bool same_vehicle = it->second.vehicle == day.vehicle_id(k);
        const bool near = std::fabs(times[p] - it->second.time) < call_minutes;
        calls += !(same_vehicle && near);
        kept_retimed += same_vehicle && !near;
      }
      cost[i][c] = calls - 0.01 * kept_retimed - (k == route.vehicle ? 1e-3 : 0);
    }
  }
  const std::vector<int> column = min_cost_assignment(cost);
  if (column.empty()) return plan;  // cannot happen: the plan's own assignment is allowed
  Solution out = plan;
  bool changed = false;
  for (size_t i = 0; i < movable.size(); ++i) {
    const int k = free[static_cast<size_t>(column[i])];
    changed |= k != out.routes[movable[i]].vehicle;
    out.routes[movable[i]].vehicle = k;
  }
  if (!changed) return plan;
  const Evaluation before = evaluate(day, plan, objective), after = evaluate(day, out, objective);
  if (after.feasible != before.feasible ||
      std::fabs(after.objective - before.objective) > 1e-9 * std::max(1.0, std::fabs(before.objective)))
    throw InternalError("keep_vehicles: giving routes their earlier vehicles changed the plan's score");
  return out;
}

}  // namespace nctd::engine
