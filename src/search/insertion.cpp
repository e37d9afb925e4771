#include "search/insertion.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "core/evaluator.h"
#include "core/pairs.h"
#include "core/rng.h"
#include "core/route_rules.h"
#include "core/route_segment.h"
#include "core/tolerance.h"

namespace nctd::search {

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
// take u; the segment fold decides each position.
bool could_take(const Instance& inst, int vehicle, const std::vector<int>& users, int u) {
  if (conflicts(inst, u, users)) return false;
  return seats_fit(inst, seats_of(inst, users) + seats_of(inst, u), vehicle);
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

// The unused vehicle for a route [u]: the one free-vehicle rule
// (core/route_rules.h). Timing does not depend on the vehicle, so [u] is
// checked once, on the vehicle chosen.
int pick_new_vehicle(const Instance& inst, const std::vector<Route>& routes, int u) {
  const std::vector<int> unused = unused_vehicles(inst, routes);
  std::vector<bool> free(inst.num_vehicles(), false);
  for (int k : unused) free[k] = true;
  const int single[] = {u};
  // On a day with shifts the preferred vehicle is the one whose shift can take u (the rule's order otherwise).
  const int k = pick_free_vehicle(inst, seats_of(inst, u), [&](int v) {
    return free[v] && (!inst.has_shifts() || route_feasible(inst, v, single));
  });
  return k != kNoVehicle && route_feasible(inst, k, single) ? k : kNoVehicle;
}

double new_route_cost(const Instance& inst, int u) { return inst.travel(0, u) + inst.travel(u, 0); }

struct Placement {
  double cost;
  int pos;
};

// The cheapest feasible position of u in route, among those cheaper than
// bound by more than kTimeEps (so ties keep the earlier position); nullopt if
// none. Each position is decided in O(1) by the segment fold
// (core/route_segment.h) of prefix + u + suffix, the same merge the search
// scores its moves with; seats and pairs are order-free and checked once.
std::optional<Placement> cheapest_in_route(const Instance& inst, const Route& route, int u, double bound,
                                           std::vector<RouteSegment>& suffix) {
  if (route.vehicle == kNoVehicle || route.users.empty()) return std::nullopt;
  if (!could_take(inst, route.vehicle, route.users, u) || has_conflict(inst, route.users))
    return std::nullopt;  // a route already breaking the pairs rule: no insertion repairs it
  const std::vector<int>& users = route.users;
  const size_t m = users.size();
  suffix.assign(m + 1, RouteSegment{});  // suffix[p] = users[p..m)
  for (size_t p = m; p-- > 0;) {
    RouteSegment s = segment_of(inst, users[p]);
    if (p + 1 < m)
      s.append(suffix[p + 1], inst.travel(users[p], users[p + 1]), inst.arc_allowed(users[p], users[p + 1]));
    suffix[p] = s;
  }
  const RouteSegment node = segment_of(inst, u);
  std::optional<Placement> best;
  RouteSegment prefix;  // users[0..pos)
  for (size_t pos = 0; pos <= m; ++pos) {
    if (pos > 0) {
      const int prev = users[pos - 1];
      prefix.append(segment_of(inst, prev), pos > 1 ? inst.travel(users[pos - 2], prev) : 0.0,
                    pos == 1 || inst.arc_allowed(users[pos - 2], prev));
    }
    const double cost = insertion_cost(inst, users, pos, u);
    if (cost >= bound - kTimeEps) continue;  // cannot win: skip the feasibility check
    RouteSegment trial = prefix;
    trial.append(node, pos > 0 ? inst.travel(users[pos - 1], u) : 0.0, pos == 0 || inst.arc_allowed(users[pos - 1], u));
    if (pos < m) trial.append(suffix[pos], inst.travel(u, users[pos]), inst.arc_allowed(u, users[pos]));
    if (!route_timing(inst, trial, route.vehicle).timing_feasible) continue;
    best = Placement{cost, static_cast<int>(pos)};
    bound = cost;
  }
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
  std::vector<RouteSegment> suffix_buffer;
  for (size_t r = 0; r < routes.size(); ++r)
    if (const auto p = cheapest_in_route(inst, routes[r], user, best.cost, suffix_buffer))
      best = {p->cost, static_cast<int>(r), p->pos, kNoVehicle};
  if (opt.allow_new_route) {
    const double cost = new_route_cost(inst, user);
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
  auto hard = [&](int u) { return inst.wheelchair(u) || has_partners(inst, u); };
  std::vector<Order> orders;
  orders.push_back(sorted_by(inst, [&](int u) { return inst.requested(u); }));
  orders.push_back(sorted_by(inst, [&](int u) { return std::make_pair(!hard(u), inst.requested(u)); }));
  orders.push_back(sorted_by(inst, [&](int u) { return std::make_pair(inst.arrive_by(u), inst.requested(u)); }));
  orders.push_back(sorted_by(inst, [&](int u) { return -inst.requested(u); }));
  constexpr int kRandomOrders = 4;
  Rng rng(0x5eed);  // fixed: the heuristic is deterministic
  for (int i = 0; i < kRandomOrders; ++i) {
    Order o = all_users(inst);
    rng.shuffle(o);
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

// Regret-2 insertion: repeatedly insert the user whose best option (a route,
// or a new route when a free vehicle fits) is most ahead of its second best
// (a user with a single option first), at that best option; ties by TS, then
// node index. Per-route costs are cached and recomputed only for the route
// that changed.
std::optional<std::vector<Route>> insert_by_regret(const Instance& inst) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int n = inst.num_users();
  std::vector<std::vector<bool>> fits_alone(n + 1, std::vector<bool>(inst.num_vehicles()));
  for (int u = 1; u <= n; ++u)
    for (int k = 0; k < inst.num_vehicles(); ++k) {
      const int single[] = {u};
      fits_alone[u][k] = route_feasible(inst, k, single);
    }
  std::vector<Route> routes;
  std::vector<bool> vehicle_used(inst.num_vehicles(), false), pending(n + 1, true);
  std::vector<std::vector<std::optional<Placement>>> in_route(n + 1);  // [user][route]
  std::vector<RouteSegment> suffix_buffer;
  int dirty = -1;  // route changed by the last insertion
  for (int step = 0; step < n; ++step) {
    int chosen = 0;
    double chosen_regret = -1;
    for (int u = 1; u <= n; ++u) {
      if (!pending[u]) continue;
      auto& cache = in_route[u];
      while (cache.size() < routes.size())
        cache.push_back(cheapest_in_route(inst, routes[cache.size()], u, kInf, suffix_buffer));
      if (dirty >= 0) cache[dirty] = cheapest_in_route(inst, routes[dirty], u, kInf, suffix_buffer);
      double best = kInf, second = kInf;
      auto consider = [&](double c) {
        if (c < best)
          second = std::exchange(best, c);
        else if (c < second)
          second = c;
      };
      for (const auto& p : cache)
        if (p) consider(p->cost);
      for (int k = 0; k < inst.num_vehicles(); ++k)
        if (!vehicle_used[k] && fits_alone[u][k]) {
          consider(new_route_cost(inst, u));
          break;
        }
      if (best == kInf) return std::nullopt;  // u fits nowhere any more
      const double regret = second - best;    // kInf when u has a single option
      const bool tie = regret == chosen_regret || std::fabs(regret - chosen_regret) <= kTimeEps;
      if ((!tie && regret > chosen_regret) || (tie && inst.requested(u) < inst.requested(chosen))) {
        chosen = u;
        chosen_regret = regret;
      }
    }
    // Apply the chosen user's best option exactly as insert_cheapest would.
    const size_t before = routes.size();
    if (!insert_cheapest(inst, routes, chosen)) return std::nullopt;
    pending[chosen] = false;
    const auto r = static_cast<size_t>(
        std::ranges::find_if(routes, [&](const Route& route) { return std::ranges::count(route.users, chosen) == 1; }) -
        routes.begin());
    vehicle_used[routes[r].vehicle] = true;
    dirty = r < before ? static_cast<int>(r) : -1;  // a new route is cached lazily above
  }
  return routes;
}

}  // namespace

std::optional<Solution> construct_cheapest_insertion(const Instance& inst) {
  // Strategies in the order tried (insertion.h): a user order each, with the
  // regret insertion second.
  const std::vector<Order> orders = insertion_orders(inst);
  std::vector<std::function<std::optional<std::vector<Route>>()>> strategies;
  strategies.emplace_back([&] { return insert_all(inst, orders[0]); });
  strategies.emplace_back([&] { return insert_by_regret(inst); });
  for (size_t i = 1; i < orders.size(); ++i) strategies.emplace_back([&, i] { return insert_all(inst, orders[i]); });
  for (size_t i = 0; i < strategies.size(); ++i) {
    auto routes = strategies[i]();
    if (!routes) continue;
    std::erase_if(*routes, [](const Route& r) { return r.users.empty(); });
    std::sort(routes->begin(), routes->end(), [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
    Solution sol;
    sol.routes = std::move(*routes);
    sol.method = "insertion";
    sol.status = Status::Feasible;
    sol.stats["strategy"] = static_cast<double>(i + 1);
    // Route feasibility was checked per insertion; cover and vehicle number
    // hold by construction. The evaluator has the last word all the same.
    if (evaluate(inst, sol).feasible) return sol;
  }
  return std::nullopt;
}

}  // namespace nctd::search
