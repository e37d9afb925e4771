#include "learn/sequence.h"

#include <algorithm>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/route_rules.h"

namespace nctd::learn {

namespace {

// Kuhn's augmenting paths: whether every route in `routes` gets a distinct
// slot in `slots` it fits (fits[route][slot]). Routes are at most the fleet
// size (tens), so the cubic bound does not matter.
bool complete_assignment_exists(const std::vector<std::vector<char>>& fits, const std::vector<int>& routes,
                                const std::vector<int>& slots) {
  std::vector<int> route_of_slot(fits.empty() ? 0 : fits.front().size(), -1);
  std::vector<char> visited;
  auto augment = [&](auto&& self, int route) -> bool {
    for (int slot : slots) {
      if (!fits[route][slot] || visited[slot]) continue;
      visited[slot] = 1;
      if (route_of_slot[slot] < 0 || self(self, route_of_slot[slot])) {
        route_of_slot[slot] = route;
        return true;
      }
    }
    return false;
  };
  for (int route : routes) {
    visited.assign(route_of_slot.size(), 0);
    if (!augment(augment, route)) return false;
  }
  return true;
}

std::string user_words(const Instance& inst, int user) {
  return "user " + std::to_string(user) + " (\"" + inst.user_id(user) + "\")";
}

}  // namespace

const char* route_order_name(RouteOrder order) {
  return order == RouteOrder::FirstPickup ? "first-pickup" : "plan-vehicles";
}

std::optional<RouteOrder> parse_route_order(std::string_view name) {
  if (name == "first-pickup") return RouteOrder::FirstPickup;
  if (name == "plan-vehicles") return RouteOrder::PlanVehicles;
  return std::nullopt;
}

std::optional<Solution> in_vehicle_order(const Instance& inst, const Solution& plan, RouteOrder order) {
  std::vector<Route> routes;
  for (const Route& r : plan.routes)
    if (!r.users.empty()) routes.push_back(r);
  // The plan's vehicle order (routes without a vehicle last), so that a plan
  // already on vehicles 0..R-1 is its own answer.
  std::stable_sort(routes.begin(), routes.end(), [](const Route& a, const Route& b) {
    return static_cast<unsigned>(a.vehicle) < static_cast<unsigned>(b.vehicle);  // kNoVehicle = -1 sorts last
  });
  if (order == RouteOrder::FirstPickup) {
    // The minute each route's first user is picked up, by the evaluator's own
    // schedule of the plan (its vehicle's shift included), so the order is the
    // one a dispatcher reads off the printed plan.
    Solution nonempty = plan;
    nonempty.routes = routes;
    const Evaluation ev = evaluate(inst, nonempty);
    std::vector<std::pair<double, int>> key(routes.size());
    for (size_t r = 0; r < routes.size(); ++r) {
      const auto& pickups = ev.routes[r].schedule.pickups;
      key[r] = {pickups.empty() ? 0.0 : pickups.front(), routes[r].users.front()};
    }
    std::vector<size_t> rank(routes.size());
    for (size_t r = 0; r < rank.size(); ++r) rank[r] = r;
    std::stable_sort(rank.begin(), rank.end(), [&](size_t a, size_t b) { return key[a] < key[b]; });
    std::vector<Route> ranked;
    for (size_t r : rank) ranked.push_back(routes[r]);
    routes = std::move(ranked);
  }
  const int count = static_cast<int>(routes.size());
  if (count > inst.num_vehicles()) return std::nullopt;
  std::vector<std::vector<char>> fits(count, std::vector<char>(count, 0));
  for (int r = 0; r < count; ++r)
    for (int k = 0; k < count; ++k) fits[r][k] = seats_fit(inst, seats_of(inst, routes[r].users), k) ? 1 : 0;

  Solution out = plan;
  out.routes.clear();
  std::vector<int> unplaced(count);
  for (int r = 0; r < count; ++r) unplaced[r] = r;
  for (int vehicle = 0; vehicle < count; ++vehicle) {
    std::vector<int> later_slots;
    for (int k = vehicle + 1; k < count; ++k) later_slots.push_back(k);
    bool placed = false;
    for (size_t i = 0; i < unplaced.size() && !placed; ++i) {
      const int r = unplaced[i];
      if (!fits[r][vehicle]) continue;
      std::vector<int> rest = unplaced;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      if (!complete_assignment_exists(fits, rest, later_slots)) continue;
      out.routes.push_back({vehicle, routes[r].users});
      unplaced = std::move(rest);
      placed = true;
    }
    if (!placed) return std::nullopt;
  }
  return out;
}

std::vector<int> plan_to_sequence(const Solution& plan) {
  std::vector<int> sequence;
  for (size_t r = 0; r < plan.routes.size(); ++r) {
    const Route& route = plan.routes[r];
    if (route.vehicle != static_cast<int>(r) || route.users.empty())
      throw InternalError("plan_to_sequence: route " + std::to_string(r) +
                          " is not a non-empty route on vehicle index " + std::to_string(r) +
                          " (put the plan in vehicle order first)");
    sequence.insert(sequence.end(), route.users.begin(), route.users.end());
    sequence.push_back(0);
  }
  return sequence;
}

Solution sequence_to_plan(const Instance& inst, std::span<const int> sequence) {
  const int n = inst.num_users();
  std::vector<int> first_seen(static_cast<size_t>(n) + 1, -1);
  Solution plan;
  Route open;
  auto at = [](size_t p) { return "sequence[" + std::to_string(p) + "]"; };
  for (size_t p = 0; p < sequence.size(); ++p) {
    const int v = sequence[p];
    if (v < 0 || v > n)
      throw InputError(at(p), "must be a user index in 1.." + std::to_string(n) + " or 0 (closes a route), got " +
                                  std::to_string(v));
    if (v == 0) {
      if (open.users.empty())
        throw InputError(at(p), std::string(p == 0 ? "0 at the start" : "0 right after 0") +
                                    " closes an empty route (the facility may not follow the facility, SPEC §4)");
      const int route = static_cast<int>(plan.routes.size());
      open.vehicle = route < inst.num_vehicles() ? route : kNoVehicle;
      plan.routes.push_back(std::move(open));
      open = Route{};
      continue;
    }
    if (first_seen[v] >= 0)
      throw InputError(at(p), user_words(inst, v) + " again (first at " + at(static_cast<size_t>(first_seen[v])) + ")");
    first_seen[v] = static_cast<int>(p);
    open.users.push_back(v);
  }
  if (!open.users.empty()) throw InputError(at(sequence.size() - 1), "the last route is not closed by 0");
  for (int u = 1; u <= n; ++u)
    if (first_seen[u] < 0) throw InputError("sequence", user_words(inst, u) + " never appears");
  return plan;
}

}  // namespace nctd::learn
