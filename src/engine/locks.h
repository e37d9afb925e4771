#pragma once
// `solve --lock PLAN` (issue 14, SPEC §8 "Locks"): the routes a given plan
// marks `"locked": true` are kept as they are (vehicle, users, order, given
// pickup times), and the method plans the rest of the day: the users and
// vehicles no locked route holds, as a day of their own (the same travel
// times, pairs among the remaining users, the same params), with the
// objective's fixed part set to the locked routes' OT, so that the method
// minimises the whole plan's cost (the mean over every vehicle, the max with
// the locked routes'). The plan it finds is mapped back and joined to the
// locked routes; solve() scores the whole plan on the whole day.
#include <optional>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"

namespace nctd::engine {

struct LockedDay {
  std::vector<Route> locked;      // the kept routes, on the whole day's indices
  std::optional<Instance> rest;   // the day left to plan (none when the locks serve everybody)
  std::vector<int> user_of_rest;  // node in rest -> node in the whole day (index 0: the facility)
  std::vector<int> vehicle_of_rest;
  Objective objective;  // the request's objective with the locked routes as its fixed part
  int whole_users = 0, whole_vehicles = 0;
};

// A locked empty route holds its vehicle back (unused, OT 0).
// InputError("--lock", ...) for a locked route without a vehicle, a vehicle
// or user locked twice, a locked route the evaluator rejects (its first
// violation), or locks that hold every vehicle while users remain.
LockedDay lock_routes(const Instance& inst, const std::vector<Route>& routes, const Objective& objective);

// A plan of the rest (or none) as a plan of the whole day: its routes mapped
// back, the locked routes first.
Solution join_locked(const LockedDay& day, const Solution& rest);

// A plan of the whole day (a warm start) restricted to the rest: locked users
// dropped; a route on a locked vehicle keeps its other users without a
// vehicle (the methods' repair gives them one).
Solution restrict_to_rest(const LockedDay& day, const Solution& whole);

}  // namespace nctd::engine
