#include "core/diagnose.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/evaluator.h"
#include "core/pairs.h"
#include "core/route_check.h"
#include "core/tolerance.h"

namespace nctd {

namespace {

// Least time from each node back to the facility over allowed arcs, with the
// task times of homes passed on the way (Dijkstra towards node 0, dense). An
// explicit matrix need not obey the triangle inequality, so the direct leg
// is not always the fastest way home.
std::vector<double> least_time_home(const Instance& inst) {
  const int nodes = inst.num_nodes();
  std::vector<double> d(nodes, std::numeric_limits<double>::infinity());
  std::vector<bool> done(nodes, false);
  d[0] = 0;
  for (int round = 0; round < nodes; ++round) {
    int k = -1;
    for (int v = 0; v < nodes; ++v)
      if (!done[v] && (k < 0 || d[v] < d[k])) k = v;
    if (k < 0 || !std::isfinite(d[k])) break;
    done[k] = true;
    const double via = k == 0 ? 0.0 : inst.task(k) + d[k];  // reaching k means serving it
    for (int j = 1; j < nodes; ++j)
      if (!done[j] && j != k && inst.arc_allowed(j, k)) d[j] = std::min(d[j], inst.travel(j, k) + via);
  }
  return d;
}

// Fewest vehicles (largest first) whose seats of one kind cover the users' demand of that kind.
int seat_bound(const Instance& inst, bool wheelchair, int64_t& demand) {
  demand = 0;
  for (int i = 1; i <= inst.num_users(); ++i)
    if (inst.wheelchair(i) == wheelchair) demand += inst.seats(i);
  std::vector<int> seats;
  for (int k = 0; k < inst.num_vehicles(); ++k)
    seats.push_back(wheelchair ? inst.wheelchair_seats(k) : inst.normal_seats(k));
  std::sort(seats.rbegin(), seats.rend());
  int64_t covered = 0;
  int used = 0;
  for (int s : seats) {
    if (covered >= demand) break;
    covered += s;
    ++used;
  }
  return covered >= demand ? used : inst.num_vehicles() + 1;  // more than the fleet: fleet_*_seats says why
}

// conflict[i][j]: users i and j can never ride in the same vehicle (vehicle_lower_bound's three reasons).
std::vector<std::vector<bool>> sharing_conflicts(const Instance& inst) {
  const int n = inst.num_users();
  std::vector<std::vector<bool>> conflict(n + 1, std::vector<bool>(n + 1, false));
  auto need = [&](int i, bool wheel) { return inst.wheelchair(i) == wheel ? inst.seats(i) : 0; };
  for (int i = 1; i <= n; ++i)
    for (int j = i + 1; j <= n; ++j) {
      bool seats = false;
      for (int k = 0; k < inst.num_vehicles() && !seats; ++k)
        seats = inst.wheelchair_seats(k) >= need(i, true) + need(j, true) &&
                inst.normal_seats(k) >= need(i, false) + need(j, false);
      conflict[i][j] = conflict[j][i] = conflicts(inst, i, j) || !seats;
    }
  if (n > kConflictTimeUsers) return conflict;
  // Least time from leaving i (its task done) to arriving at j, through any chain of homes (their tasks
  // included), over allowed arcs: Floyd-Warshall on the users.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n + 1, std::vector<double>(n + 1, inf));
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j)
      if (i != j && inst.arc_allowed(i, j)) d[i][j] = inst.travel(i, j);
  for (int m = 1; m <= n; ++m)
    for (int i = 1; i <= n; ++i) {
      if (!std::isfinite(d[i][m])) continue;
      const double via = d[i][m] + inst.task(m);
      for (int j = 1; j <= n; ++j)
        if (via + d[m][j] < d[i][j]) d[i][j] = via + d[m][j];
    }
  const std::vector<double> home = least_time_home(inst);
  const double beta = inst.params().beta;
  // Can a route pick i up before j? j reached no sooner than the window of i opens plus the chain, and then
  // back home by the earlier of the two deadlines.
  auto before = [&](int i, int j) {
    const double reach = inst.earliest(i) + inst.task(i) + d[i][j];
    if (!std::isfinite(reach) || reach > inst.latest(j) + kTimeEps) return false;
    const double back = std::max(reach, inst.earliest(j)) + inst.task(j) + home[j];
    return back <= std::min(inst.arrive_by(i), inst.arrive_by(j)) - beta + kTimeEps;
  };
  for (int i = 1; i <= n; ++i)
    for (int j = i + 1; j <= n; ++j)
      if (!conflict[i][j] && !before(i, j) && !before(j, i)) conflict[i][j] = conflict[j][i] = true;
  return conflict;
}

// A large clique of the conflict graph: grown greedily from each user, most conflicts first. Users no vehicle
// can serve even alone conflict with everybody; they have their own findings and are left out.
std::vector<int> conflict_clique(const Instance& inst, const std::vector<std::vector<bool>>& conflict) {
  const int n = static_cast<int>(conflict.size()) - 1;
  std::vector<int> degree(n + 1, 0), order;
  for (int i = 1; i <= n; ++i) {
    const int alone[] = {i};
    bool servable = false;
    for (int k = 0; k < inst.num_vehicles() && !servable; ++k) servable = route_feasible(inst, k, alone);
    if (!servable) continue;
    for (int j = 1; j <= n; ++j) degree[i] += conflict[i][j];
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return degree[a] > degree[b]; });
  std::vector<int> best;
  for (int start : order) {
    if (degree[start] + 1 <= static_cast<int>(best.size())) break;  // sorted: no later start can do better
    std::vector<int> clique = {start};
    for (int v : order)
      if (v != start && degree[v] > 0 &&
          std::all_of(clique.begin(), clique.end(), [&](int c) { return conflict[v][c]; }))
        clique.push_back(v);
    if (clique.size() > best.size()) best = std::move(clique);
  }
  return best;
}

}  // namespace

VehicleBound vehicle_lower_bound(const Instance& inst) {
  if (inst.is_dropoff()) return vehicle_lower_bound(inst.pickup_form());  // the same users and seats
  VehicleBound b;
  if (inst.num_users() == 0) {
    b.reason = "no users";
    return b;
  }
  int64_t wheel_demand = 0, normal_demand = 0;
  const int wheel = seat_bound(inst, true, wheel_demand), normal = seat_bound(inst, false, normal_demand);
  std::vector<int> clique = conflict_clique(inst, sharing_conflicts(inst));
  b.vehicles = std::max({wheel, normal, static_cast<int>(clique.size())});
  if (static_cast<int>(clique.size()) == b.vehicles) {
    std::string names;
    for (int u : clique) names += (names.empty() ? "" : ", ") + inst.user_id(u);
    b.reason = std::to_string(clique.size()) + " users pairwise cannot share a " +
               (inst.multi_trip() ? "trip" : "vehicle") + " (" + names + ")";
    b.clique = std::move(clique);
  } else {
    const bool by_wheel = wheel >= normal;
    const int64_t demand = by_wheel ? wheel_demand : normal_demand;
    const int vehicles = by_wheel ? wheel : normal;
    b.reason = std::to_string(demand) + (by_wheel ? " wheelchair" : " normal") + " seats are needed, " +
               (vehicles > inst.num_vehicles() * inst.max_trips()
                    ? std::string("more than the whole fleet has")
                    : "the largest vehicles first give them in " + std::to_string(vehicles));
  }
  return b;
}

std::vector<Diagnosis> diagnose(const Instance& day) {
  // A drop-off day is diagnosed on its pick-up form, the findings with times told in drop-off words by their
  // rules (docs/DROPOFF.md).
  const Instance& inst = day.is_dropoff() ? day.pickup_form() : day;
  const std::vector<double> home = least_time_home(inst);
  const DiagnosisView view{day, inst, home};
  std::vector<Diagnosis> out;
  // Each route rule's findings no plan can avoid (core/route_check.h): over the fleet, then user by user.
  for (const RouteRule& rule : route_rules())
    if (rule.diagnose_fleet) rule.diagnose_fleet(view, out);
  for (int i = 1; i <= inst.num_users(); ++i)
    for (const RouteRule& rule : route_rules())
      if (rule.diagnose_user) rule.diagnose_user(view, i, out);
  const VehicleBound bound = vehicle_lower_bound(inst);
  // Routes, not vehicles, are what such users cannot share: with second trips the fleet drives K x max_trips.
  const int routes = inst.num_vehicles() * inst.max_trips();
  if (static_cast<int>(bound.clique.size()) > routes)
    out.push_back({"conflict_clique", 0,
                   bound.reason + ": each needs a " + (inst.multi_trip() ? "trip" : "vehicle") +
                       " of its own, but the fleet has " + std::to_string(inst.num_vehicles()) +
                       (inst.multi_trip() ? " vehicles of " + std::to_string(inst.max_trips()) + " trips" : "")});
  return out;
}

}  // namespace nctd
