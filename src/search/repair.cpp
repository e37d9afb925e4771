#include "search/repair.h"

#include <algorithm>

#include "core/route_rules.h"
#include "search/insertion.h"

namespace nctd::search {

namespace {

bool seats_fit(const Instance& inst, int vehicle, const std::vector<int>& users) {
  return nctd::seats_fit(inst, seats_of(inst, users), vehicle);
}

// Kuhn's augmenting path from route r over vehicles with enough seats.
bool augment(const Instance& inst, const std::vector<Route>& routes, int r, std::vector<int>& route_of_vehicle,
             std::vector<bool>& visited) {
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    if (visited[k] || !seats_fit(inst, k, routes[r].users)) continue;
    visited[k] = true;
    if (route_of_vehicle[k] < 0 || augment(inst, routes, route_of_vehicle[k], route_of_vehicle, visited)) {
      route_of_vehicle[k] = r;
      return true;
    }
  }
  return false;
}

// Gives each route a vehicle (see repair.h); returns the routes left unseated.
std::vector<int> assign_vehicles(const Instance& inst, std::vector<Route>& routes) {
  std::vector<int> route_of_vehicle(inst.num_vehicles(), -1);
  for (size_t r = 0; r < routes.size(); ++r) {
    const int k = routes[r].vehicle;
    if (k >= 0 && k < inst.num_vehicles() && route_of_vehicle[k] < 0 && seats_fit(inst, k, routes[r].users))
      route_of_vehicle[k] = static_cast<int>(r);
  }
  std::vector<bool> seated(routes.size(), false);
  for (int r : route_of_vehicle)
    if (r >= 0) seated[r] = true;
  for (size_t r = 0; r < routes.size(); ++r) {
    if (seated[r]) continue;
    std::vector<bool> visited(inst.num_vehicles(), false);
    augment(inst, routes, static_cast<int>(r), route_of_vehicle, visited);
  }
  std::vector<int> unseated;
  for (Route& route : routes) route.vehicle = kNoVehicle;
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (route_of_vehicle[k] >= 0) routes[route_of_vehicle[k]].vehicle = k;
  for (size_t r = 0; r < routes.size(); ++r)
    if (routes[r].vehicle == kNoVehicle) unseated.push_back(static_cast<int>(r));
  return unseated;
}

}  // namespace

RepairResult repair_vehicle_number(const Instance& inst, std::vector<Route> routes) {
  RepairResult result;
  std::erase_if(routes, [](const Route& r) { return r.users.empty(); });

  // Deleting paths: AscendingSort by users (stable, so among routes of equal
  // size the earlier listed goes first), remove the first N'_V - N_V; their
  // users, in that order, are nu_1..nu_r. The survivors keep their order.
  std::vector<int> removed_users;
  const int excess = static_cast<int>(routes.size()) - inst.num_vehicles();
  if (excess > 0) {
    std::vector<size_t> order(routes.size());
    for (size_t r = 0; r < order.size(); ++r) order[r] = r;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return routes[a].users.size() < routes[b].users.size(); });
    std::vector<bool> drop(routes.size(), false);
    for (int i = 0; i < excess; ++i) {
      const Route& r = routes[order[i]];
      removed_users.insert(removed_users.end(), r.users.begin(), r.users.end());
      drop[order[i]] = true;
    }
    std::vector<Route> kept;
    for (size_t r = 0; r < routes.size(); ++r)
      if (!drop[r]) kept.push_back(std::move(routes[r]));
    routes = std::move(kept);
    result.dropped_routes = excess;
  }

  // Seat the survivors; dissolve any that cannot be seated (beyond the paper).
  const std::vector<int> unseated = assign_vehicles(inst, routes);
  std::vector<int> unseated_users;
  for (int r : unseated) unseated_users.insert(unseated_users.end(), routes[r].users.begin(), routes[r].users.end());
  result.dropped_routes += static_cast<int>(unseated.size());
  std::erase_if(routes, [](const Route& r) { return r.vehicle == kNoVehicle; });

  // Inserting users, one at a time: those of the deleted paths into the kept
  // routes only (Algorithm 3); those of dissolved routes may also open the
  // vehicles the dissolving freed.
  auto reinsert = [&](const std::vector<int>& users, bool allow_new_route) {
    for (int u : users) {
      if (!insert_cheapest(inst, routes, u, {.allow_new_route = allow_new_route})) {
        result.failed_user = u;
        return false;
      }
      ++result.reinserted_users;
    }
    return true;
  };
  if (!reinsert(removed_users, false) || !reinsert(unseated_users, true)) {
    result.routes = std::move(routes);
    return result;
  }
  result.ok = true;
  result.routes = std::move(routes);
  return result;
}

}  // namespace nctd::search
