#pragma once
// The single source of truth for cost and feasibility (SPEC §2–3). Every
// solver's output is scored here; no self-reported cost is trusted.
#include <span>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"

namespace nctd {

// The min-waiting schedule of one user sequence (SPEC §3). The pickup times
// come from two passes: earliest feasible last pickup (forward), then each
// pickup as late as that end allows (backward), which keeps the first users'
// ride short; when a window cannot be met, pickups are the forward (earliest
// possible, late) times. The figures (travel, stay, return) come from the one
// segment fold (core/route_segment.h) that the search scores moves with; for
// a route whose windows can be met the two agree exactly (tested). For a route
// that is late somewhere (a Window violation) the pickups are the forward
// pass's and the figures the segment's, where lateness is time warp (PyVRP's
// term) rather than waiting, so the pickups' gaps need not add up to stay.
struct RouteSchedule {
  std::vector<double> pickups;
  double return_time = 0;    // arrival back at the facility (earliest, from the segment)
  double travel = 0;         // facility legs included
  double waiting = 0;        // sum of minimal waiting before pickups (first user: 0)
  double stay = 0;           // waiting + tasks
  double window_excess = 0;  // sum over users of lateness past the window (forward pass)
  double deviation = 0;      // sum over users of |pickup - requested| (SPEC §8)
  // Set by evaluate(): when the vehicle leaves the facility, and each user's
  // ride in minutes (SPEC §8: pick-up days from the pickup to the return, drop-off
  // days from the departure to the drop-off), in the order of the users.
  double depart = 0;
  std::vector<double> rides;
};
// Within the vehicle's shift when the route's windows can be kept that way
// (the first pickup no earlier than shift.start + the way out); else the
// day's own earliest times, and the route check reports the shift.
RouteSchedule min_wait_schedule(const Instance& inst, std::span<const int> users, const VehicleShift& shift = {});

// The schedule the objective chooses: the min-waiting one, or, when it prices
// deviation from the requested pickups (SPEC §8, docs/DEVIATION.md) and the
// route keeps its rules, the one minimising w_s * stay + w_dev * deviation
// (core/deviation_schedule.h); the return is then its last pickup's. A route
// that breaks a rule keeps the min-waiting pickups for its violations.
RouteSchedule route_schedule(const Instance& inst, const Objective& objective, std::span<const int> users,
                             const VehicleShift& shift = {});

// The schedule of a route whose pickup times are given (Route::pickups): the
// vehicle arrives at each home at its given time, waiting there when early;
// travel and tasks as always, waiting = the gaps before each given time, the
// return = last pickup + task + the leg home. Times it cannot keep are the
// evaluator's GivenTime violations, not corrected here. (evaluate() uses it
// only when the given times differ from the min-waiting schedule's: times a
// plan file carries from nctd itself score exactly as computed.)
RouteSchedule fixed_schedule(const Instance& inst, std::span<const int> users, std::span<const double> pickups);

// OT_k = w_t * travel + w_s * stay (+ w_dev * deviation, SPEC §8).
double operating_time(const Objective& objective, const RouteSchedule& s);

// A route's kinds are checked by the table of route rules
// (core/route_check.h), in its order; the plan-level ones (cover,
// duplicates, vehicle number) by evaluate() itself.
enum class ViolationKind {
  Window,              // pickup cannot be inside the window
  Arrival,             // return later than min TG - beta on board
  Visiting,            // consecutive users break the visiting restriction
  CapacityWheelchair,  // more wheelchair seats needed than the vehicle has
  CapacityNormal,      // more normal seats needed than the vehicle has
  Incompatible,        // an incompatible pair shares the route
  Uncovered,           // a user is in no route
  Duplicate,           // a user appears more than once
  VehicleNumber,       // a route has no vehicle, or a vehicle has two routes
  GivenTime,           // a given pickup time is before the window opens or cannot be reached in time
  MaxRide,             // a user's ride is longer than its max_ride (SPEC §8)
  FixedVehicle,        // a user fixed to one vehicle rides in another (SPEC §8 Locks)
  Shift,               // the vehicle leaves before its shift starts or returns after it ends (docs/PROBLEM.md)
  Turnaround,          // a vehicle's next trip leaves before its last one is back plus the turnaround (Multi-trip)
};
const char* to_string(ViolationKind kind);

struct Violation {
  ViolationKind kind;
  int vehicle = kNoVehicle;  // vehicle index, or kNoVehicle
  int user = 0;              // node index, 0 when not about one user
  double amount = 0;         // minutes late / seats over / count
  std::string detail;        // human-readable, with the numbers
};

struct RouteResult {
  int vehicle = kNoVehicle;
  // docs/PROBLEM.md "Multi-trip": the route's place among its vehicle's routes with users, in plan order (1: its
  // first trip; 0: an empty route or one without a vehicle).
  int trip = 0;
  std::vector<int> users;
  RouteSchedule schedule;
  double ot = 0;
};

struct Evaluation {
  std::vector<RouteResult> routes;  // in the solution's order
  double mean_ot = 0;               // (1/NV) sum OT_k over all NV vehicles
  double max_ot = 0;                // max over vehicles of OT_k (a vehicle's trips summed, Multi-trip)
  double ot = 0;                    // mean_ot + max_ot (the paper's reported OT)
  double objective = 0;             // w_mean * mean_ot + w_max * max_ot (what solvers minimise)
  double deviation = 0;             // sum over routed users of |pickup - requested| (minutes; SPEC §8)
  Weights weights;                  // the weights it was scored with
  int vehicles_used = 0;
  bool feasible = true;
  std::vector<Violation> violations;
};

// Scored with the instance's own weights, or with the given objective. A
// drop-off day's plan (routes in drop-off order, times at the homes) is scored
// on the day's pick-up form (core/dropoff.h) and its figures mapped back, so
// the schedule holds drop-off times, depart the latest departure, and the
// violations speak of drop-offs.
Evaluation evaluate(const Instance& inst, const Solution& sol);
// Throws InputError (params.max_trips) on a day with second trips for the weights not defined with them yet: a
// deviation weight and a cost per used vehicle (docs/PROBLEM.md, Multi-trip). evaluate() and solve() call it.
void refuse_unpriced_trip_weights(const Instance& inst, const Objective& objective);
Evaluation evaluate(const Instance& inst, const Solution& sol, const Objective& objective);

// True when the route alone satisfies window, arrival, visiting, capacity,
// incompatibility and the vehicle's shift (cover and vehicle number are
// plan-level). For heuristics.
bool route_feasible(const Instance& inst, int vehicle, std::span<const int> users);

}  // namespace nctd
