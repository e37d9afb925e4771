#pragma once
// `nctd replan DAY PLAN --cancel u07 --add u21.json --now 08:20` (issue 14):
// the morning changed; keep what has happened or is under way, re-plan the
// rest with few changes, and say what changed.
//
// - Under way: a route whose vehicle has left the facility by `now`
//   (depart <= now). It is kept as it is (vehicle, order, its times), locked;
//   a cancelled user it has not reached yet is taken off it, the others keep
//   their times. Cancelling a user already picked up (its stop time <= now)
//   is an error.
// - The rest: the users of routes not yet under way and the added users, on
//   the vehicles no route under way holds. Nobody can be reached before a
//   vehicle leaving now gets there, so each of their windows opens no earlier
//   than now + c(0, i) for this plan (a user whose window closes before that
//   is an error naming it).
// - Few changes: the plan that keeps every route not yet under way as it was
//   (same vehicle, order and times), the cancelled users taken off and the
//   added ones inserted where they cost least, is the default. A re-optimised
//   plan (the method, warm-started from it) first gets back, route by route,
//   the vehicles its users had (engine/stable_vehicles.h: relabelling is no
//   change); it replaces the kept plan only when it lowers the objective by
//   at least min_gain (a fraction), when objective + change_cost x (users
//   to call) is lower too, and when it calls at most max_changes users; when
//   the first plan cannot take every added user, the re-optimised one is taken.
// - A user is to be called when their vehicle changes or their time moves by
//   call_minutes or more (added users too: they learn their time).
// - The new day (the old one less the cancelled users, plus the added ones,
//   its own windows) is what the plan is for; every route of the plan carries
//   its times, so that the evaluator holds them on that day.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/solution.h"
#include "engine/solve.h"

namespace nctd::engine {

struct ReplanRequest {
  std::vector<std::string> cancel;  // user ids
  std::vector<UserSpec> add;        // new users, in the day's own form
  double now = 0;                   // minutes
  double min_gain = 0.02;           // the re-optimised plan must beat the few-changes one by this fraction
  double change_cost = 0.5;         // objective units a re-optimised plan must save per extra user to call
  std::optional<int> max_changes;   // at most this many users to call (added users aside), when set
  double call_minutes = 5;          // a time moved by this much is told to the user
  SolveRequest solve;               // method and options of the re-optimisation (its lock and warm start are set here)
  // With added users on a day whose times come from a road table: the new day's matrix (the CLI reads the
  // id-keyed --travel-table again for the new day's ids, io/travel_table.h). Empty: only the default provider's
  // times can cover added users.
  std::function<TravelMatrix(const InstanceSpec& new_day)> new_day_travel;
};

struct PlanChange {
  // "cancelled", "added", "moved" (other vehicle), "retimed" (same vehicle, the time moved by half a minute or more)
  std::string kind;
  std::string user;
  std::string from_vehicle, to_vehicle;   // "" where none
  double from_time = 0, to_time = 0;      // stop times (pickup, or drop-off on a drop-off day)
  bool has_from = false, has_to = false;  // whether the times apply
  bool call = false;                      // the user must be told: moved, added, or retimed by call_minutes or more
};

struct ReplanResult {
  std::optional<Instance>
      day;        // the new day (its travel times: the old day's, plus the default provider's for added users)
  Solution plan;  // for the new day: the routes under way locked, every route with its times
  Evaluation evaluation;
  std::vector<PlanChange> changes;
  int routes_under_way = 0, users_kept = 0;  // users_kept: served before and after at the same vehicle and minute
  bool reoptimised = false;                  // whether the re-optimised plan replaced the few-changes one
  std::optional<double> few_changes_objective, reoptimised_objective;
  // Users each candidate would have to call (moved, or retimed by call_minutes or more; added users aside).
  std::optional<int> few_changes_calls, reoptimised_calls;
  std::vector<std::string> notes;
};

// InputError naming the option (--cancel, --add, --now) for: an unknown or
// already picked-up cancelled user, an added id the day has, a user no
// vehicle leaving now can still reach in its window, a day whose travel
// times are a fixed matrix (added users have no rows in it), a plan the
// evaluator rejects on the old day.
ReplanResult replan(const Instance& old_day, const Solution& old_plan, const ReplanRequest& request);

}  // namespace nctd::engine
