#pragma once
// A plan: which vehicle serves which users in which order. Costs are not
// stored here; the Evaluator derives them (SPEC §3), and the pickup times too
// unless a route carries times promised to its users.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace nctd {

// Vehicle index for a route that no vehicle can take (e.g. a learned policy
// produced more routes than the fleet has). Always a violation.
inline constexpr int kNoVehicle = -1;

struct Route {
  // Routes are written {vehicle, users} (or {vehicle, users, pickups});
  // the lock is set by name where it is given.
  Route() = default;
  Route(int vehicle_index, std::vector<int> route_users, std::vector<double> given_pickups = {})
      : vehicle(vehicle_index), users(std::move(route_users)), pickups(std::move(given_pickups)) {}

  int vehicle = kNoVehicle;  // index into Instance vehicles
  std::vector<int> users;    // node indices 1..N in visiting order
  // Pickup times promised to the route's users (minutes, one per user; on a
  // drop-off day the times they are promised home, the file's "dropoffs"), or
  // empty. Given, the evaluator holds them fixed (a time told to a user is
  // never silently moved) and reports any it cannot keep; empty, it computes
  // the min-waiting schedule. Solvers build routes without them.
  std::vector<double> pickups;
  // Marked "locked": true in a plan given to `solve --lock`: kept as it is.
  bool locked = false;
  // Marked "locked": "vehicle": its users stay in its vehicle, in any order
  // and with any others (each becomes a user with that vehicle fixed, SPEC §8).
  bool locked_to_vehicle = false;
  bool operator==(const Route&) const = default;
};

struct Solution {
  std::vector<Route> routes;
  // Provenance, written to the solution file.
  std::string method;
  std::optional<uint64_t> seed;
  double runtime_ms = 0;
  // How the producing run ended (absent for a hand-written plan) and
  // solver-specific figures (e.g. MILP "best_bound", "gap", "nodes").
  std::optional<Status> status;
  std::map<std::string, double> stats;
};

}  // namespace nctd
