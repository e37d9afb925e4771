#include "engine/locks.h"

#include <algorithm>

#include "core/errors.h"
#include "core/evaluator.h"

namespace nctd::engine {

LockedDay lock_routes(const Instance& inst, const std::vector<Route>& routes, const Objective& objective) {
  LockedDay day;
  day.whole_users = inst.num_users();
  day.whole_vehicles = inst.num_vehicles();
  std::vector<bool> user_locked(static_cast<size_t>(inst.num_nodes()), false);
  std::vector<bool> vehicle_locked(static_cast<size_t>(inst.num_vehicles()), false);
  Objective::Fixed fixed;
  for (const Route& r : routes) {
    if (!r.locked) continue;
    if (r.vehicle == kNoVehicle) throw InputError("--lock", "a locked route must name its vehicle");
    if (vehicle_locked[static_cast<size_t>(r.vehicle)])
      throw InputError("--lock", "vehicle " + inst.vehicle_id(r.vehicle) + " is locked in two routes");
    vehicle_locked[static_cast<size_t>(r.vehicle)] = true;
    if (r.users.empty()) {  // a vehicle locked as unused: held back, OT 0
      ++fixed.vehicles;
      day.locked.push_back(r);
      continue;
    }
    for (int u : r.users) {
      if (user_locked[static_cast<size_t>(u)])
        throw InputError("--lock", "user " + inst.user_id(u) + " is in two locked routes");
      user_locked[static_cast<size_t>(u)] = true;
    }
    Solution alone;
    alone.routes = {r};
    const Evaluation ev = evaluate(inst, alone, objective);
    for (const Violation& v : ev.violations)
      if (v.kind != ViolationKind::Uncovered)
        throw InputError("--lock", "the locked route of " + inst.vehicle_id(r.vehicle) + " breaks a rule (" +
                                       to_string(v.kind) + ": " + v.detail + ")");
    fixed.sum_ot += ev.routes[0].ot;
    fixed.max_ot = std::max(fixed.max_ot, ev.routes[0].ot);
    ++fixed.vehicles;
    day.locked.push_back(r);  // as given, promised times included
  }
  day.objective = objective.with_fixed(fixed);

  // The rest of the day: unlocked users in file order, unlocked vehicles in fleet order.
  // A copy of the whole day (every field a day may carry), then cut to the rest.
  const InstanceSpec& spec = inst.spec();
  InstanceSpec rest = spec;
  rest.users.clear();
  rest.vehicles.clear();
  rest.incompatible.clear();
  rest.travel_minutes.reset();
  day.user_of_rest = {0};
  for (int u = 1; u <= inst.num_users(); ++u)
    if (!user_locked[static_cast<size_t>(u)]) {
      const int fixed = inst.fixed_vehicle(u);
      if (fixed >= 0 && vehicle_locked[static_cast<size_t>(fixed)])
        throw InputError("--lock", "user " + inst.user_id(u) + " must ride in " + inst.vehicle_id(fixed) +
                                       ", whose locked route does not serve it");
      rest.users.push_back(inst.user(u));
      day.user_of_rest.push_back(u);
    }
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (!vehicle_locked[static_cast<size_t>(k)]) {
      rest.vehicles.push_back(inst.vehicle(k));
      day.vehicle_of_rest.push_back(k);
    }
  if (rest.users.empty()) return day;
  if (rest.vehicles.empty())
    throw InputError("--lock", "the locked routes hold every vehicle, but " + std::to_string(rest.users.size()) +
                                   " users are in none of them");
  for (const auto& [a, b] : spec.incompatible) {
    const auto ia = inst.find_user(a), ib = inst.find_user(b);
    if (ia && ib && !user_locked[static_cast<size_t>(*ia)] && !user_locked[static_cast<size_t>(*ib)])
      rest.incompatible.emplace_back(a, b);
  }
  const size_t n = day.user_of_rest.size();
  std::vector<double> minutes(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) minutes[i * n + j] = inst.travel(day.user_of_rest[i], day.user_of_rest[j]);
  if (spec.travel_minutes) {  // the file's own matrix, cut to the same rows
    std::vector<std::vector<double>> rows(n, std::vector<double>(n));
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) rows[i][j] = minutes[i * n + j];
    rest.travel_minutes = std::move(rows);
  }
  day.rest.emplace(std::move(rest), TravelMatrix(n, std::move(minutes)));
  return day;
}

Solution join_locked(const LockedDay& day, const Solution& rest) {
  Solution whole = rest;
  whole.routes = day.locked;
  for (const Route& r : rest.routes) {
    Route mapped;
    mapped.vehicle = r.vehicle == kNoVehicle ? kNoVehicle : day.vehicle_of_rest[static_cast<size_t>(r.vehicle)];
    for (int u : r.users) mapped.users.push_back(day.user_of_rest[static_cast<size_t>(u)]);
    mapped.pickups = r.pickups;
    whole.routes.push_back(std::move(mapped));
  }
  return whole;
}

Solution restrict_to_rest(const LockedDay& day, const Solution& whole) {
  std::vector<int> rest_user(static_cast<size_t>(day.whole_users) + 1, 0);  // 0: locked (or the facility)
  for (size_t i = 1; i < day.user_of_rest.size(); ++i)
    rest_user[static_cast<size_t>(day.user_of_rest[i])] = static_cast<int>(i);
  std::vector<int> rest_vehicle(static_cast<size_t>(day.whole_vehicles), -1);  // -1: locked
  for (size_t i = 0; i < day.vehicle_of_rest.size(); ++i)
    rest_vehicle[static_cast<size_t>(day.vehicle_of_rest[i])] = static_cast<int>(i);
  Solution part = whole;
  part.routes.clear();
  for (const Route& r : whole.routes) {
    Route mapped;
    // A route on a locked vehicle keeps its unlocked users without a vehicle: the method's repair places them.
    mapped.vehicle = r.vehicle == kNoVehicle ? kNoVehicle : rest_vehicle[static_cast<size_t>(r.vehicle)];
    for (int u : r.users)
      if (rest_user[static_cast<size_t>(u)] > 0) mapped.users.push_back(rest_user[static_cast<size_t>(u)]);
    if (!mapped.users.empty()) part.routes.push_back(std::move(mapped));
  }
  return part;
}

}  // namespace nctd::engine
