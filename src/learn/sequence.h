#pragma once
// A plan written as one visiting sequence, the form the policy network of
// SPEC §4 decodes and is trained on: user indices 1..N (instance order), each
// route closed by 0, routes in vehicle order. The decoder opens vehicles in
// instance order and may not return to the facility right after leaving it,
// so a sequence cannot hold an empty route: its R routes are driven by
// vehicles 0..R-1, and vehicles R.. stay unused.
//
// A solver's plan may use any vehicles (vehicle 3 but not vehicle 1). Since
// a route's OT does not depend on the vehicle that drives it (only the seats
// do), in_vehicle_order moves the routes onto vehicles 0..R-1 without
// changing the objective, when the seats allow it.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::learn {

// The order in which a plan's routes are written (docs/LABELS.md, "The
// sequence"). The decoder learns the first user of each route from this
// order, so it matters for training:
//   FirstPickup  routes by the minute of their first pickup (the evaluator's
//                schedule), ties by the first user's index: the canonical
//                order, independent of which vehicles the labeller happened
//                to use; vehicles are matched afterwards (below).
//   PlanVehicles the plan's own vehicle order (label sets made before the
//                canonical order; a labeller's arbitrary order).
enum class RouteOrder { FirstPickup, PlanVehicles };
const char* route_order_name(RouteOrder order);  // "first-pickup", "plan-vehicles"
std::optional<RouteOrder> parse_route_order(std::string_view name);

// The plan's non-empty routes on vehicles 0..R-1, route r on vehicle r, or
// nullopt when no assignment of the R routes to those R vehicles fits every
// route's seats (or R exceeds the fleet). Deterministic: the routes are
// ranked by `order`; vehicle 0 takes the first ranked route that fits its
// seats and still leaves a complete assignment for the others, then vehicle
// 1, and so on. So on a fleet whose vehicles all seat every route the
// routes are exactly in rank order, and with PlanVehicles a plan already on
// vehicles 0..R-1 keeps its assignment. Provenance is copied; the caller
// re-evaluates (the objective is unchanged up to summation order).
std::optional<Solution> in_vehicle_order(const Instance& inst, const Solution& plan,
                                         RouteOrder order = RouteOrder::FirstPickup);

// The sequence of a plan whose route r is on vehicle r (in_vehicle_order's
// result): each route's users, then 0. InternalError for any other plan.
std::vector<int> plan_to_sequence(const Solution& plan);

// The inverse: route r of the sequence on vehicle r; routes beyond the fleet
// get kNoVehicle (a plan the evaluator then rejects for vehicle number, as a
// decoder's over-long output must be). InputError naming the position
// ("sequence[4]") when an entry is not in 0..N, a user appears twice, a 0
// closes an empty route (at the start, or right after another 0), or the
// last route is not closed; InputError("sequence") naming the first user
// that never appears.
Solution sequence_to_plan(const Instance& inst, std::span<const int> sequence);

}  // namespace nctd::learn
