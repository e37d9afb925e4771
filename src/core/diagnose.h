#pragma once
// Why an instance cannot be solved at all: users that no plan can serve and
// fleet-wide seat shortages, each with the numbers. A pre-flight check for
// solvers and the CLI; an empty answer does not prove feasibility.
#include <string>
#include <vector>

#include "core/instance.h"

namespace nctd {

struct Diagnosis {
  // "wheelchair_seats" / "normal_seats": no single vehicle has enough seats
  //   of the user's kind for their `seats`;
  // "too_far": even alone, picked up at the window opening, the user cannot
  //   reach the facility by arrive_by - beta;
  // "ride_limit": even alone, the user's ride (its task and the least time to
  //   the facility; on a drop-off day the least drive out) exceeds max_ride;
  // "shift": no vehicle with the user's seats can serve it alone within its
  //   shift, though a vehicle without one could;
  // "fleet_wheelchair_seats" / "fleet_normal_seats": the users of that kind
  //   need more seats than the whole fleet has (each vehicle makes one trip, or max_trips);
  // "conflict_clique": more users than vehicles that pairwise cannot share a
  //   vehicle (see vehicle_lower_bound), so each needs a vehicle of its own.
  std::string kind;
  int user = 0;         // node index, 0 for fleet-wide findings
  std::string message;  // human-readable, with the numbers
};

// A drop-off day is diagnosed on its pick-up form (docs/DROPOFF.md), its
// findings with times ("too_far", "ride_limit") told in drop-off words. The
// per-rule findings (seats, too_far, ride_limit) come from the route rules'
// table (core/route_check.h); the conflict clique is found here.
std::vector<Diagnosis> diagnose(const Instance& inst);

// A lower bound on the vehicles any feasible plan uses (with second trips, docs/PROBLEM.md: on its routes, which
// the fleet can give K x max_trips of): the larger of the seat
// bound (the fewest vehicles whose wheelchair seats, and separately whose
// normal seats, cover the users' demand) and the largest clique found of
// users that pairwise cannot share a vehicle: an incompatible pair; no vehicle
// with seats for both; or times no order of the two meets (the second cannot
// be reached before its window closes, or the pair cannot be back by the
// earlier deadline, even by the fastest chain of homes between them: an
// all-pairs shortest path, computed up to kConflictTimeUsers users; beyond,
// only the first two reasons count). The clique comes from a greedy search,
// so the bound is valid but not always the largest such clique.
inline constexpr int kConflictTimeUsers = 400;
struct VehicleBound {
  int vehicles = 0;
  std::string reason;       // what gives the bound, with the numbers
  std::vector<int> clique;  // the users of the clique (node indices), when it gives the bound
};
VehicleBound vehicle_lower_bound(const Instance& inst);

}  // namespace nctd
