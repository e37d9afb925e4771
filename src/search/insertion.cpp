#include "search/insertion.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <tuple>

#include "core/evaluator.h"
#include "core/tolerance.h"

namespace nctd {

namespace {

// Where the best insertion goes: into routes[route] before position pos, or a
// new route on vehicle new_vehicle (route == -1).
struct Candidate {
  double cost = std::numeric_limits<double>::infinity();
  int route = -1;
  int pos = 0;
  int new_vehicle = kNoVehicle;
  bool found() const { return route >= 0 || new_vehicle != kNoVehicle; }
};

// Travel increase of putting u between the nodes around position pos.
double insertion_cost(const Instance& inst, const std::vector<int>& users, size_t pos, int u) {
  const int a = pos == 0 ? 0 : users[pos - 1];
  const int b = pos == users.size() ? 0 : users[pos];
  return inst.travel(a, u) + inst.travel(u, b) - inst.travel(a, b);
}

// Position-independent necessary conditions (seats, incompatibility): a cheap
// pre-filter that spares m+1 schedule computations for a route that can never
// take u. route_feasible remains the judge of every candidate.
bool could_take(const Instance& inst, int vehicle, const std::vector<int>& users, int u) {
  int seats_needed = inst.seats(u);
  for (int v : users) {
    if (inst.incompatible(u, v)) return false;
    if (inst.wheelchair(v) == inst.wheelchair(u)) seats_needed += inst.seats(v);
  }
  const int seats = inst.wheelchair(u) ? inst.wheelchair_seats(vehicle) : inst.normal_seats(vehicle);
  return seats_needed <= seats;
}

// Vehicles serving nobody in `routes`, in index order.
std::vector<int> unused_vehicles(const Instance& inst, const std::vector<Route>& routes) {
  std::vector<bool> used(inst.num_vehicles(), false);
  for (const Route& r : routes)
    if (r.vehicle != kNoVehicle && !r.users.empty()) used[r.vehicle] = true;
  std::vector<int> out;
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (!used[k]) out.push_back(k);
  return out;
}

// The "smallest fitting" unused vehicle for a route [u] (see insertion.h).
int pick_new_vehicle(const Instance& inst, const std::vector<Route>& routes, int u) {
  int best = kNoVehicle;
  auto key = [&](int k) {
    const int spare_wheel = inst.wheelchair(u) ? 0 : inst.wheelchair_seats(k);
    return std::make_tuple(spare_wheel, inst.wheelchair_seats(k) + inst.normal_seats(k), k);
  };
  const int single[] = {u};
  for (int k : unused_vehicles(inst, routes))
    if (route_feasible(inst, k, single) && (best == kNoVehicle || key(k) < key(best))) best = k;
  return best;
}

void apply(std::vector<Route>& routes, const Candidate& c, int u) {
  if (c.route >= 0) {
    auto& users = routes[c.route].users;
    users.insert(users.begin() + c.pos, u);
    return;
  }
  for (Route& r : routes)
    if (r.vehicle == c.new_vehicle && r.users.empty()) {
      r.users.push_back(u);
      return;
    }
  routes.push_back({c.new_vehicle, {u}});
}

}  // namespace

bool insert_cheapest(const Instance& inst, std::vector<Route>& routes, int user, const InsertionOptions& opt) {
  Candidate best;
  std::vector<int> trial;  // reused buffer for the candidate sequence
  for (size_t r = 0; r < routes.size(); ++r) {
    const Route& route = routes[r];
    if (route.vehicle == kNoVehicle || route.users.empty()) continue;
    if (!could_take(inst, route.vehicle, route.users, user)) continue;
    for (size_t pos = 0; pos <= route.users.size(); ++pos) {
      const double cost = insertion_cost(inst, route.users, pos, user);
      if (cost >= best.cost - kTimeEps) continue;  // cannot beat the best: skip the check
      trial = route.users;
      trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(pos), user);
      if (!route_feasible(inst, route.vehicle, trial)) continue;
      best = {cost, static_cast<int>(r), static_cast<int>(pos), kNoVehicle};
    }
  }
  if (opt.allow_new_route) {
    const double cost = inst.travel(0, user) + inst.travel(user, 0);
    if (cost < best.cost - kTimeEps) {
      const int k = pick_new_vehicle(inst, routes, user);
      if (k != kNoVehicle) best = {cost, -1, 0, k};
    }
  }
  if (!best.found()) return false;
  apply(routes, best, user);
  return true;
}

namespace {

using Order = std::vector<int>;

Order all_users(const Instance& inst) {
  Order users(inst.num_users());
  std::iota(users.begin(), users.end(), 1);
  return users;
}

// Stable sort by key, so equal keys keep node-index order.
template <class Key>
Order sorted_by(const Instance& inst, Key key) {
  Order users = all_users(inst);
  std::stable_sort(users.begin(), users.end(), [&](int a, int b) { return key(a) < key(b); });
  return users;
}

// The insertion orders of construct_cheapest_insertion, in the order tried.
std::vector<Order> insertion_orders(const Instance& inst) {
  auto hard = [&](int u) { return inst.wheelchair(u) || !inst.incompatible_with(u).empty(); };
  std::vector<Order> orders;
  orders.push_back(sorted_by(inst, [&](int u) { return inst.requested(u); }));
  orders.push_back(sorted_by(inst, [&](int u) { return std::make_pair(!hard(u), inst.requested(u)); }));
  orders.push_back(sorted_by(inst, [&](int u) { return std::make_pair(inst.arrive_by(u), inst.requested(u)); }));
  orders.push_back(sorted_by(inst, [&](int u) { return -inst.requested(u); }));
  constexpr int kRandomOrders = 4;
  std::mt19937_64 rng(0x5eed);  // fixed: the heuristic is deterministic
  for (int i = 0; i < kRandomOrders; ++i) {
    Order o = all_users(inst);
    std::shuffle(o.begin(), o.end(), rng);
    orders.push_back(std::move(o));
  }
  return orders;
}

std::optional<std::vector<Route>> insert_all(const Instance& inst, const Order& order) {
  std::vector<Route> routes;
  for (int u : order)
    if (!insert_cheapest(inst, routes, u)) return std::nullopt;
  return routes;
}

}  // namespace

std::optional<Solution> construct_cheapest_insertion(const Instance& inst) {
  const std::vector<Order> orders = insertion_orders(inst);
  for (size_t i = 0; i < orders.size(); ++i) {
    auto routes = insert_all(inst, orders[i]);
    if (!routes) continue;
    std::erase_if(*routes, [](const Route& r) { return r.users.empty(); });
    std::sort(routes->begin(), routes->end(), [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
    Solution sol;
    sol.routes = std::move(*routes);
    sol.method = "insertion";
    sol.status = "feasible";
    sol.stats["order"] = static_cast<double>(i + 1);
    // Route feasibility was checked per insertion; cover and vehicle number
    // hold by construction. The evaluator has the last word all the same.
    if (evaluate(inst, sol).feasible) return sol;
  }
  return std::nullopt;
}

}  // namespace nctd
