#include "core/evaluator.h"

#include <algorithm>
#include <cmath>

#include "core/clock.h"
#include "core/deviation_schedule.h"
#include "core/dropoff.h"
#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/pairs.h"
#include "core/route_check.h"
#include "core/route_rules.h"
#include "core/route_segment.h"
#include "core/tolerance.h"

namespace nctd {

RouteSchedule min_wait_schedule(const Instance& inst, std::span<const int> users, const VehicleShift& shift) {
  RouteSchedule s;
  const size_t m = users.size();
  if (m == 0) return s;
  // A shift that begins late delays the first pickup, unless that makes a user late: then the day's earliest
  // times, whose departure before the shift is the violation to report (check_shift), not a window.
  const RouteSegment segment = segment_of(inst, users);
  const double shift_first = shift.start + inst.travel(0, users[0]);
  const bool within_shift = shift_first <= inst.earliest(users[0]) ||
                            (segment.time_warp <= kTimeEps && shift_first <= segment.latest_start + kTimeEps);
  s.pickups.resize(m);
  // Forward pass: earliest possible pickups.
  double t = within_shift ? std::max(inst.earliest(users[0]), shift_first) : inst.earliest(users[0]);
  for (size_t p = 0; p < m; ++p) {
    const int u = users[p];
    if (p > 0) t = std::max(inst.earliest(u), t + inst.task(users[p - 1]) + inst.travel(users[p - 1], u));
    s.pickups[p] = t;
    s.window_excess += std::max(0.0, t - inst.latest(u));
  }
  // Backward pass: latest pickups that still end at the earliest last pickup.
  if (s.window_excess <= kTimeEps) {
    for (size_t p = m - 1; p-- > 0;) {
      const int u = users[p];
      s.pickups[p] = std::min(inst.latest(u), s.pickups[p + 1] - inst.task(u) - inst.travel(u, users[p + 1]));
    }
  }
  const RouteFigures f =
      route_timing(segment, inst.travel(0, users[0]), inst.travel(users.back(), 0), inst.params().beta,
                   within_shift ? VehicleShift{shift.start, VehicleShift{}.end} : VehicleShift{});
  s.travel = f.travel;
  s.stay = f.stay;
  s.return_time = f.return_time;
  double tasks = 0;
  for (int u : users) tasks += inst.task(u);
  s.waiting = std::max(0.0, f.stay - tasks);
  s.deviation = deviation_of(inst, users, s.pickups);
  return s;
}

RouteSchedule route_schedule(const Instance& inst, const Objective& objective, std::span<const int> users,
                             const VehicleShift& shift) {
  RouteSchedule s = min_wait_schedule(inst, users, shift);
  if (!objective.prices_deviation() || users.empty()) return s;
  const RouteSegment segment = segment_of(inst, users);
  const RouteFigures timing =
      route_timing(segment, inst.travel(0, users[0]), inst.travel(users.back(), 0), inst.params().beta, shift);
  if (!timing.timing_feasible) return s;
  const DeviationChoice d =
      deviation_schedule(inst, objective.weights().stay, objective.weights().deviation, users, &s.pickups, shift);
  s.waiting = d.waiting;
  s.stay = route_tasks(inst, users) + d.waiting;
  s.deviation = d.deviation;
  s.return_time = s.pickups.back() + inst.task(users.back()) + inst.travel(users.back(), 0);
  return s;
}

double operating_time(const Objective& objective, const RouteSchedule& s) {
  return objective.route_cost(s.travel, s.stay, s.deviation);
}

const char* to_string(ViolationKind kind) {
  if (const RouteRule* rule = route_rule(kind)) return rule->name;  // a route kind: named by its rule
  switch (kind) {
    case ViolationKind::Uncovered:
      return "uncovered";
    case ViolationKind::Duplicate:
      return "duplicate";
    case ViolationKind::VehicleNumber:
      return "vehicle_number";
    case ViolationKind::Turnaround:
      return "turnaround";
    default:
      return "unknown";
  }
}

RouteSchedule fixed_schedule(const Instance& inst, std::span<const int> users, std::span<const double> pickups) {
  RouteSchedule s;
  s.pickups.assign(pickups.begin(), pickups.end());
  if (users.empty()) return s;
  double tasks = 0;
  for (size_t p = 0; p < users.size(); ++p) {
    const int u = users[p];
    tasks += inst.task(u);
    s.window_excess += std::max(0.0, pickups[p] - inst.latest(u));
    if (p == 0) {
      s.travel += inst.travel(0, u);  // the vehicle leaves so as to arrive at the first given time
      continue;
    }
    const int prev = users[p - 1];
    s.travel += inst.travel(prev, u);
    s.waiting += std::max(0.0, pickups[p] - (pickups[p - 1] + inst.task(prev) + inst.travel(prev, u)));
  }
  s.travel += inst.travel(users.back(), 0);
  s.stay = s.waiting + tasks;
  s.return_time = pickups.back() + inst.task(users.back()) + inst.travel(users.back(), 0);
  s.deviation = deviation_of(inst, users, s.pickups);
  return s;
}

bool route_feasible(const Instance& inst, int vehicle, std::span<const int> users) {
  if (users.empty()) return true;
  if (inst.is_dropoff()) {  // the same route on the pick-up form: reversed
    const std::vector<int> reversed(users.rbegin(), users.rend());
    return route_feasible(inst.pickup_form(), vehicle, reversed);
  }
  if (vehicle == kNoVehicle) return false;
  // The segment fold decides timing exactly as the search does; seats and
  // pairs are order-free.
  const RouteSegment seg = segment_of(inst, users);
  return route_timing(inst, seg, vehicle).timing_feasible && seats_fit(inst, seg.seats, vehicle) &&
         !has_conflict(inst, users);
}

Evaluation evaluate(const Instance& inst, const Solution& sol) { return evaluate(inst, sol, Objective::of(inst)); }

namespace {

using detail::fmtnum;
std::string clock(double t) { return format_clock(t, true); }

// docs/PROBLEM.md "Multi-trip": a vehicle's next trip leaves no earlier than its last return plus the turnaround.
void check_turnaround(const Instance& inst, const RouteResult& trip, double last_return, std::vector<Violation>& out) {
  const double ready = last_return + inst.turnaround();
  const double early = ready - trip.schedule.depart;
  if (early <= kTimeEps) return;
  const std::string& id = inst.vehicle_id(trip.vehicle);
  out.push_back({ViolationKind::Turnaround, trip.vehicle, trip.users.front(), early,
                 id + "'s trip " + std::to_string(trip.trip) + " would leave at " + clock(trip.schedule.depart) + ", " +
                     fmtnum(early) + " min before " + id + " is back from trip " + std::to_string(trip.trip - 1) +
                     " (" + clock(last_return) + ") plus the turnaround of " + fmtnum(inst.turnaround()) + " min"});
}

}  // namespace

void refuse_unpriced_trip_weights(const Instance& inst, const Objective& objective) {
  if (!inst.multi_trip()) return;
  // A deviation-priced schedule may return later than the min-waiting one, which the chain of trips is defined
  // on; a cost per used vehicle would be charged per trip. Neither is defined for second trips yet.
  if (objective.prices_deviation())
    throw InputError("params.max_trips",
                     "a deviation weight (w_dev, --weights deviation=) is not priced with "
                     "second trips yet; give w_dev 0 or params.max_trips 1");
  if (objective.weights().vehicle > 0)
    throw InputError("params.max_trips",
                     "a cost per used vehicle (vehicle_cost) is not priced with second trips "
                     "yet (it would be charged per trip); give vehicle_cost 0 or "
                     "params.max_trips 1");
}

Evaluation evaluate(const Instance& inst, const Solution& sol, const Objective& objective) {
  if (inst.is_dropoff()) return evaluate_dropoff(inst, sol, objective);
  refuse_unpriced_trip_weights(inst, objective);
  Evaluation ev;
  ev.weights = objective.weights();
  const int n = inst.num_users();
  std::vector<int> seen(n + 1, 0);
  std::vector<int> routes_of_vehicle(inst.num_vehicles(), 0);
  // Multi-trip: per vehicle, the return of its last trip so far (plan order) and the sum of its trips' OT.
  std::vector<double> last_return(inst.num_vehicles(), 0), vehicle_ot(inst.num_vehicles(), 0);
  double sum_ot = 0;
  for (const Route& r : sol.routes) {
    for (int u : r.users)
      if (u < 1 || u > n) throw InternalError("route holds node " + std::to_string(u) + ", not a user index");
    if (r.vehicle != kNoVehicle && (r.vehicle < 0 || r.vehicle >= inst.num_vehicles()))
      throw InternalError("route names vehicle index " + std::to_string(r.vehicle));
    RouteResult rr;
    rr.vehicle = r.vehicle;
    rr.users = r.users;
    if (!r.pickups.empty() && r.pickups.size() != r.users.size())
      throw InternalError("route gives " + std::to_string(r.pickups.size()) + " pickup times for " +
                          std::to_string(r.users.size()) + " users");
    const bool has_vehicle = r.vehicle != kNoVehicle && !r.users.empty();
    if (has_vehicle) rr.trip = ++routes_of_vehicle[r.vehicle];
    // A later trip is delayed, like a late shift, to leave after the last return plus the turnaround when its
    // rules allow (windows, arrival, ride limits); else it keeps the day's times and check_turnaround reports it.
    VehicleShift shift = inst.shift(r.vehicle);
    const bool later_trip = inst.multi_trip() && rr.trip > 1;
    if (later_trip) {
      VehicleShift chained = shift;
      chained.start = std::max(shift.start, last_return[r.vehicle] + inst.turnaround());
      if (route_timing(segment_of(inst, r.users), inst.travel(0, r.users.front()), inst.travel(r.users.back(), 0),
                       inst.params().beta, chained)
              .timing_feasible)
        shift = chained;
    }
    rr.schedule = route_schedule(inst, objective, r.users, shift);
    // Given times that are the objective's own schedule (what nctd writes) score as computed, so a written
    // plan reads back to the same figures; any other given times are held fixed.
    bool given_times = false;
    for (size_t p = 0; p < r.pickups.size(); ++p)
      given_times = given_times || std::fabs(r.pickups[p] - rr.schedule.pickups[p]) > kTimeEps;
    if (given_times) rr.schedule = fixed_schedule(inst, r.users, r.pickups);
    rr.ot = r.users.empty() ? 0.0 : operating_time(objective, rr.schedule);
    if (!r.users.empty()) rr.schedule.depart = rr.schedule.pickups.front() - inst.travel(0, r.users.front());
    for (double t : rr.schedule.pickups) rr.schedule.rides.push_back(rr.schedule.return_time - t);
    check_route(inst, r.vehicle, r.users, rr.schedule, given_times, &ev.violations);  // core/route_check.h
    if (later_trip && rr.trip <= inst.max_trips()) check_turnaround(inst, rr, last_return[r.vehicle], ev.violations);
    if (!r.users.empty()) {
      if (rr.trip <= 1) ++ev.vehicles_used;  // a vehicle's second trip uses no other vehicle
      if (r.vehicle == kNoVehicle)
        ev.violations.push_back({ViolationKind::VehicleNumber, kNoVehicle, 0, 1,
                                 "a route with " + std::to_string(r.users.size()) +
                                     " users has no vehicle (the fleet has " + std::to_string(inst.num_vehicles()) +
                                     ")"});
    }
    // An empty route is an unused vehicle (SPEC §2), so it never clashes.
    if (has_vehicle && rr.trip == inst.max_trips() + 1)
      ev.violations.push_back({ViolationKind::VehicleNumber, r.vehicle, 0, 1,
                               inst.multi_trip()
                                   ? "vehicle " + inst.vehicle_id(r.vehicle) + " is given more than " +
                                         std::to_string(inst.max_trips()) + " routes (params.max_trips)"
                                   : "vehicle " + inst.vehicle_id(r.vehicle) + " is given more than one route"});
    for (int u : r.users)
      if (++seen[u] == 2)
        ev.violations.push_back(
            {ViolationKind::Duplicate, r.vehicle, u, 1, "user " + inst.user_id(u) + " is visited more than once"});
    sum_ot += rr.ot;
    ev.deviation += rr.schedule.deviation;
    if (has_vehicle) {
      last_return[r.vehicle] = rr.schedule.return_time;
      vehicle_ot[r.vehicle] += rr.ot;  // OT_k sums a vehicle's trips (SPEC §8); one trip: the route's own
      ev.max_ot = std::max(ev.max_ot, vehicle_ot[r.vehicle]);
    } else {
      ev.max_ot = std::max(ev.max_ot, rr.ot);
    }
    ev.routes.push_back(std::move(rr));
  }
  for (int u = 1; u <= n; ++u)
    if (seen[u] == 0)
      ev.violations.push_back(
          {ViolationKind::Uncovered, kNoVehicle, u, 1, "user " + inst.user_id(u) + " is in no route"});
  ev.mean_ot = sum_ot / inst.num_vehicles();
  ev.ot = ev.mean_ot + ev.max_ot;
  ev.objective = objective.plan_cost(sum_ot, ev.max_ot, inst.num_vehicles());
  ev.feasible = ev.violations.empty();
  return ev;
}

}  // namespace nctd
