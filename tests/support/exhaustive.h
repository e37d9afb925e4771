#pragma once
// Test-only exact solver by enumeration (N <= 6): every partition of the
// users into at most K routes, every order of each route, every assignment of
// routes to distinct vehicles, scored with nctd::evaluate. Independent of the
// MILP, so the two can check each other.
#include <optional>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::testing {

struct ExhaustiveResult {
  std::optional<Solution> best;  // nullopt when no plan is feasible
  double objective = 0;          // evaluate(best).objective
  long plans_scored = 0;         // partition x assignment combinations evaluated
};

// use_all_vehicles: only plans that give every vehicle a non-empty route (the
// paper's MILP form). Throws std::invalid_argument for more than 6 users.
ExhaustiveResult solve_exhaustive(const Instance& inst, bool use_all_vehicles = false);

// The same for a day with second trips (params.max_trips > 1, docs/PROBLEM.md "Multi-trip"), N <= 5: every
// partition into at most K * max_trips routes, every assignment of routes to vehicles with at most max_trips
// each, every order of each route and of each vehicle's trips (a route's cheapest order need not be the one
// that lets the next trip leave in time), scored with nctd::evaluate. Throws std::invalid_argument beyond 5.
ExhaustiveResult solve_exhaustive_trips(const Instance& inst);

}  // namespace nctd::testing
