#pragma once
// A plan: which vehicle serves which users in which order. Pickup times and
// costs are not stored here; the Evaluator derives them (SPEC §3).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace nctd {

// Vehicle index for a route that no vehicle can take (e.g. a learned policy
// produced more routes than the fleet has). Always a violation.
inline constexpr int kNoVehicle = -1;

struct Route {
  int vehicle = kNoVehicle;  // index into Instance vehicles
  std::vector<int> users;    // node indices 1..N in visiting order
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
