#pragma once
// The paper's post-processing (sec. 4.2, Algorithm 3), reusable by the learned
// dispatcher: when a plan has more routes than vehicles, drop the routes with
// the fewest users and re-insert their users one at a time at the cheapest
// feasible position by travel increase (insert_cheapest, existing routes only).
//
// Vehicles for the surviving routes (the paper leaves this implicit because
// its routes are vehicles in instance order): a route keeps the vehicle it
// names when that vehicle is valid, not claimed by an earlier route and has
// the seats; the others get vehicles by a bipartite matching over "has the
// seats" (augmenting paths, vehicles tried in index order, which may move a
// kept vehicle to another route when that is the only way to seat everyone).
// A surviving route that no matching can seat is dissolved and its users are
// re-inserted like those of the dropped routes (beyond the paper, which never
// meets this case). Routes are never otherwise changed: a route that breaks a
// time constraint stays broken (Algorithm 3 checks only the inserted users),
// so callers judge the result with nctd::evaluate.
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::search {

struct RepairResult {
  std::vector<Route> routes;  // the repaired plan (complete only when ok)
  bool ok = false;            // every removed user found a feasible position
  int dropped_routes = 0;     // routes removed for the vehicle number (plus dissolved ones)
  int reinserted_users = 0;   // users re-inserted successfully
  int failed_user = 0;        // the first user with no feasible position (node index), 0 if none
};

// Empty routes are ignored. With at most NV non-empty routes that all get a
// vehicle, the routes are returned as given (Algorithm 3, line 3).
RepairResult repair_vehicle_number(const Instance& inst, std::vector<Route> routes);

}  // namespace nctd::search
