#pragma once
// Re-plans that do not relabel (issue 34, "stable re-plans"): a route's cost
// does not depend on which vehicle drives it, only whether the vehicle seats it
// and, on a day with shifts, when the vehicle may leave. So a re-optimised
// plan may put an unchanged route on another vehicle (car3's route, the same
// minutes, as car5's) and every user on it would count as moved, need a new
// sheet and a call. keep_vehicles gives the unlocked routes the vehicles that
// leave the fewest users to call (a user keeps the vehicle and the time within
// call_minutes), then the most users on their vehicle, by a minimum-cost
// assignment over the routes and the vehicles no locked route holds, where a
// route may take a vehicle only if it seats it and (with shifts) has the same
// shift as the route's own: the objective and every time stay as they were.
#include <map>
#include <string>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/solution.h"

namespace nctd::engine {

// earlier: user id -> where and when they were served before (absent: new
// or unserved). Locked routes keep their vehicle. Returns the plan with
// its unlocked routes' vehicles permuted (ties keep the plan's own), after
// checking that the evaluator scores it exactly as the plan; the plan itself
// when nothing would change.
struct EarlierStop {
  std::string vehicle;  // vehicle id
  double time = 0;      // the stop's minute
};
Solution keep_vehicles(const Instance& day, const Solution& plan, const std::map<std::string, EarlierStop>& earlier,
                       const Objective& objective, double call_minutes);

}  // namespace nctd::engine
