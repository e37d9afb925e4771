#pragma once
// Cheapest feasible insertion: the paper's Algorithm 3 move (SPEC §4,
// post-processing) and a constructive heuristic built from it.
//
// Cost of inserting user u between a and b (a, b may be the facility, node 0)
// is the travel increase c(a,u) + c(u,b) - c(a,b); opening a new route [u]
// costs c(0,u) + c(u,0). Feasibility of every candidate route is decided by
// the one segment fold (core/route_segment.h: window, arrival, visiting) and
// the order-free rules (core/route_rules.h: seats; core/pairs.h: pairs), so
// this module holds no constraint logic of its own.
#include <optional>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::search {

struct InsertionOptions {
  // May a vehicle that serves nobody yet (absent from `routes`, or holding an
  // empty route there) be opened for the user? Algorithm 3 reinserts into the
  // kept routes only, so it passes false.
  bool allow_new_route = true;
};

// Inserts `user` (node 1..N, not already routed) at the cheapest position that
// keeps its route feasible: every position of every route in `routes` with a
// vehicle (before the first user, between users, after the last), plus, when
// opt.allow_new_route, a new route on an unused vehicle.
//
// Determinism: candidates are compared by cost; a candidate replaces the best
// so far only when cheaper by more than kTimeEps, and they are tried in the
// order routes (as listed) x positions (front to back), then a new route last.
// So ties go to the earliest listed route, then the earliest position, and an
// existing route beats opening a vehicle at equal cost. Among unused vehicles
// with room for the user the new route goes to the "smallest fitting" one:
// fewest wheelchair seats when the user walks (keeps wheelchair seats free),
// then fewest seats in total, then the lowest vehicle index. A new route fills
// an empty route of that vehicle if `routes` has one, else it is appended.
//
// Routes with vehicle kNoVehicle are never inserted into. Returns false and
// leaves `routes` unchanged when no feasible position exists.
bool insert_cheapest(const Instance& inst, std::vector<Route>& routes, int user, const InsertionOptions& opt = {});

// Builds a plan by inserting every user with insert_cheapest (new routes
// allowed). Strategies tried, in turn, until one covers everybody:
//   1. order by requested time TS ascending;
//   2. regret-2: repeatedly the user whose best option is furthest ahead of
//      its second best (a user with one option left goes first; ties by TS,
//      then node index), inserted at that best option;
//   3. order: "hard" users first (wheelchair users and members of
//      incompatible pairs), each group by TS ascending;
//   4. order: arrive_by TG ascending, then TS;
//   5. order: TS descending;
//   6-9. four fixed-seed random orders.
// Ties within an order are broken by node index. The returned plan has its
// routes sorted by vehicle index (empty ones dropped), method "insertion",
// stats["strategy"] = the 1-based number of the strategy that succeeded, and
// is feasible per nctd::evaluate (checked; never returned otherwise). nullopt
// when no strategy succeeds.
std::optional<Solution> construct_cheapest_insertion(const Instance& inst);

}  // namespace nctd::search
