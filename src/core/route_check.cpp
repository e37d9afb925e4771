#include "core/route_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/clock.h"
#include "core/fmt_detail.h"
#include "core/pairs.h"
#include "core/route_rules.h"
#include "core/tolerance.h"

namespace nctd {

namespace {

using detail::fmtnum;

std::string clock(double t) { return format_clock(t, true); }

// "08:25", or "08:24:50" when the time is not a whole minute (so that two
// different times never print alike).
std::string clock_text(double minutes) {
  const bool whole = std::fabs(minutes - std::round(minutes)) < kTimeEps;
  return format_clock(minutes, !whole);
}

// Where violation v's user stands on the (mapped back) route, for the drop-off words.
struct OnRoute {
  size_t p = 0;
  bool found = false;
  std::string who;
};
OnRoute locate(const Instance& day, const Violation& v, const RouteResult& route) {
  const auto at = std::find(route.users.begin(), route.users.end(), v.user);
  return {static_cast<size_t>(at - route.users.begin()), v.user > 0 && at != route.users.end(),
          v.user > 0 ? day.user_id(v.user) : ""};
}

// --- Given times: none before its window opens, each reachable from the stop before.

bool check_given_times(const RouteUnderCheck& r, ViolationSink& sink) {
  if (!r.given_times) return false;
  const Instance& inst = r.inst;
  const auto& t = r.schedule.pickups;
  for (size_t p = 0; p < r.users.size(); ++p) {
    const int u = r.users[p];
    const double early = inst.earliest(u) - t[p];
    if (early > kTimeEps &&
        sink.report({ViolationKind::GivenTime, r.vehicle, u, early,
                     "given pickup of " + inst.user_id(u) + " at " + clock(t[p]) + " is " + fmtnum(early) +
                         " min before the window opens at " + clock(inst.earliest(u))}))
      return true;
    if (p == 0) continue;
    const int prev = r.users[p - 1];
    const double reach = t[p - 1] + inst.task(prev) + inst.travel(prev, u);
    if (reach - t[p] > kTimeEps &&
        sink.report({ViolationKind::GivenTime, r.vehicle, u, reach - t[p],
                     "given pickup of " + inst.user_id(u) + " at " + clock(t[p]) + " cannot be kept: leaving " +
                         inst.user_id(prev) + " (given " + clock(t[p - 1]) + ", task " + fmtnum(inst.task(prev)) +
                         " min) and " + fmtnum(inst.travel(prev, u)) + " min of travel reach it at " + clock(reach)}))
      return true;
  }
  return false;
}

std::string dropoff_given_times(const Instance& day, const Violation& v, const RouteResult& route) {
  const OnRoute at = locate(day, v, route);
  return "given drop-off time of " + at.who + (at.found ? " (" + clock(route.schedule.pickups[at.p]) + ")" : "") +
         " cannot be kept: " + fmtnum(v.amount) +
         " min too late for its window or for the given time of the next drop-off";
}

// --- Window (reported per user, from the forward pass or the given times).

bool check_window(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  const auto& t = r.schedule.pickups;
  for (size_t p = 0; p < r.users.size(); ++p) {
    const int u = r.users[p];
    const double late = t[p] - inst.latest(u);
    if (late > kTimeEps &&
        sink.report({ViolationKind::Window, r.vehicle, u, late,
                     std::string(r.given_times ? "given" : "earliest possible") + " pickup " + clock(t[p]) + " is " +
                         fmtnum(late) + " min after the window closes at " + clock(inst.latest(u))}))
      return true;
  }
  return false;
}

std::string dropoff_window(const Instance& day, const Violation& v, const RouteResult& route) {
  // Late on the mirror is early here: the drop-offs after it force this one before its window opens.
  const OnRoute at = locate(day, v, route);
  return "drop-off of " + at.who + (at.found ? " at " + clock(route.schedule.pickups[at.p]) : "") + " is " +
         fmtnum(v.amount) + " min before its window opens at " + clock(day.earliest(v.user)) +
         " (a given time, or forced by the later drop-offs' windows and travel)";
}

// --- Arrival: back at the facility by the earliest arrive_by on board, less beta.

bool check_arrival(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  double deadline = std::numeric_limits<double>::infinity();
  int tightest = 0;
  for (int u : r.users)
    if (inst.arrive_by(u) - inst.params().beta < deadline) {
      deadline = inst.arrive_by(u) - inst.params().beta;
      tightest = u;
    }
  const double back = r.schedule.return_time;
  return back > deadline + kTimeEps &&
         sink.report({ViolationKind::Arrival, r.vehicle, tightest, back - deadline,
                      "returns at " + clock(back) + ", " + fmtnum(back - deadline) + " min after " + clock(deadline) +
                          " (arrive_by of " + inst.user_id(tightest) + " minus beta)"});
}

std::string dropoff_arrival(const Instance& day, const Violation& v, const RouteResult& route) {
  const OnRoute at = locate(day, v, route);
  return "must leave the facility by " + clock(route.schedule.depart) + " to keep the drop-off windows, " +
         fmtnum(v.amount) + " min before " + at.who + " may depart (depart_after " + clock(day.depart_after(v.user)) +
         ")";
}

// No plan picks i up before the window opens or gets back faster than the
// least time home; sharing a vehicle only tightens the deadline.
void diagnose_too_far(const DiagnosisView& view, int i, std::vector<Diagnosis>& out) {
  const Instance& inst = view.inst;
  const double beta = inst.params().beta;
  const double pickup = inst.earliest(i);
  const double back = view.least_time_home[static_cast<size_t>(i)];
  const double arrival = pickup + inst.task(i) + back;
  const double deadline = inst.arrive_by(i) - beta;
  if (arrival <= deadline + kTimeEps) return;
  if (view.day.is_dropoff()) {  // docs/DROPOFF.md: the mirror's deadline is the depart_after
    const Instance& day = view.day;
    out.push_back({"too_far", i,
                   "user " + day.user_id(i) + ": even alone, leaving the facility at its depart_after " +
                       clock(day.depart_after(i)) + " and driving at least " + fmtnum(back) +
                       " min, it is home after its window closes at " + clock(day.latest(i))});
    return;
  }
  out.push_back({"too_far", i,
                 "user " + inst.user_id(i) + ": even alone, picked up at the window opening " + clock_text(pickup) +
                     ", task " + fmtnum(inst.task(i)) + " min and " + fmtnum(back) +
                     " min back reach the facility at " + clock_text(arrival) + ", after " + clock_text(deadline) +
                     " (arrive_by " + clock_text(inst.arrive_by(i)) + " - beta " + fmtnum(beta) + ")"});
}

// --- Ride limits (SPEC §8), from the schedule: the min-waiting one gives every user its shortest ride.

bool check_max_ride(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  if (!inst.has_ride_limits()) return false;
  const auto& t = r.schedule.pickups;
  const double back = r.schedule.return_time;
  for (size_t p = 0; p < r.users.size(); ++p) {
    const int u = r.users[p];
    const double ride = back - t[p];
    if (ride > inst.max_ride(u) + kTimeEps &&
        sink.report({ViolationKind::MaxRide, r.vehicle, u, ride - inst.max_ride(u),
                     "ride of " + inst.user_id(u) + " is " + fmtnum(ride) + " min (picked up " + clock(t[p]) +
                         ", at the facility " + clock(back) + "), over its limit of " + fmtnum(inst.max_ride(u)) +
                         " min"}))
      return true;
  }
  return false;
}

std::string dropoff_max_ride(const Instance& day, const Violation& v, const RouteResult& route) {
  const OnRoute at = locate(day, v, route);
  const auto& s = route.schedule;
  return "ride of " + at.who + " is " + (at.found ? fmtnum(s.rides[at.p]) : "?") + " min (leaves " + clock(s.depart) +
         ", home " + (at.found ? clock(s.pickups[at.p]) : "?") + "), over its limit of " +
         fmtnum(at.found ? s.rides[at.p] - v.amount : 0) + " min";
}

// The ride includes the user's own task and the way to the facility at the least.
void diagnose_ride_limit(const DiagnosisView& view, int i, std::vector<Diagnosis>& out) {
  const Instance& inst = view.inst;
  const double back = view.least_time_home[static_cast<size_t>(i)];
  const double shortest_ride = inst.task(i) + back;
  if (shortest_ride <= inst.max_ride(i) + kTimeEps) return;
  if (view.day.is_dropoff()) {  // the mirror's way to the facility is the drive out to the home
    out.push_back({"ride_limit", i,
                   "user " + view.day.user_id(i) + ": even driven straight home, the ride takes at least " +
                       fmtnum(back) + " min, over its max_ride of " + fmtnum(view.day.max_ride(i)) + " min"});
    return;
  }
  out.push_back({"ride_limit", i,
                 "user " + inst.user_id(i) + ": even alone, the ride (task " + fmtnum(inst.task(i)) + " min and " +
                     fmtnum(back) + " min to the facility) takes " + fmtnum(shortest_ride) +
                     " min, over its max_ride of " + fmtnum(inst.max_ride(i)) + " min"});
}

// --- Fixed vehicles (SPEC §8 Locks).

bool check_fixed_vehicle(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  if (!inst.has_fixed_vehicles()) return false;
  for (int u : r.users) {
    const int fixed = inst.fixed_vehicle(u);
    if (fixed >= 0 && fixed != r.vehicle &&
        sink.report({ViolationKind::FixedVehicle, r.vehicle, u, 1,
                     inst.user_id(u) + " must ride in " + inst.vehicle_id(fixed) + " (its fixed vehicle), not " +
                         r.vehicle_name}))
      return true;
  }
  return false;
}

// --- Vehicle shifts (docs/PROBLEM.md): leave the facility no earlier than the shift's start, be back by its end.

bool check_shift(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  if (!inst.has_shifts() || r.vehicle == kNoVehicle || r.users.empty()) return false;
  const VehicleShift& shift = inst.shift(r.vehicle);
  const double depart = r.schedule.pickups.front() - inst.travel(0, r.users.front());
  const double early = shift.start - depart;
  if (early > kTimeEps &&
      sink.report({ViolationKind::Shift, r.vehicle, r.users.front(), early,
                   r.vehicle_name + " would leave at " + clock(depart) + " to pick up " +
                       inst.user_id(r.users.front()) + " at " + clock(r.schedule.pickups.front()) + ", " +
                       fmtnum(early) + " min before its shift starts at " + clock(shift.start)}))
    return true;
  const double late = r.schedule.return_time - shift.end;
  return late > kTimeEps && sink.report({ViolationKind::Shift, r.vehicle, r.users.back(), late,
                                         r.vehicle_name + " returns at " + clock(r.schedule.return_time) + ", " +
                                             fmtnum(late) + " min after its shift ends at " + clock(shift.end)});
}

// No vehicle whose seats take i can serve it even alone within its shift, though a vehicle without a shift could.
void diagnose_shift(const DiagnosisView& view, int i, std::vector<Diagnosis>& out) {
  const Instance& inst = view.inst;
  if (!inst.has_shifts()) return;
  const int alone[] = {i};
  const RouteSegment seg = segment_of(inst, alone);
  if (!route_timing(inst, seg).timing_feasible) return;  // not the shifts: the arrival rule tells why
  std::string shifts;
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    if (!seats_fit(inst, seg.seats, k)) continue;
    if (route_timing(inst, seg, k).timing_feasible) return;
    const VehicleSpec& v = view.day.vehicle(k);
    shifts += (shifts.empty() ? "" : ", ") + v.id + " " + (v.available_from ? clock(*v.available_from) : "") + "-" +
              (v.available_until ? clock(*v.available_until) : "");
  }
  if (shifts.empty()) return;  // no vehicle has its seats: the seat rule tells it
  out.push_back({"shift", i,
                 "user " + view.day.user_id(i) +
                     ": no vehicle with the seats it needs can serve it, even alone, within its shift (" + shifts +
                     "); without shifts one could"});
}

// On the mirror, leaving early is returning late and the other way round (a facility time t is origin - t).
// Which end the mirror's violation is about, its words say (check_shift wrote them): amounts alone cannot tell
// a route that breaks both ends by as much.
std::string dropoff_shift(const Instance& day, const Violation& v, const RouteResult& route) {
  const VehicleSpec& vehicle = day.vehicle(route.vehicle);
  const auto& s = route.schedule;
  const bool mirror_left_early = v.detail.find(" would leave at ") != std::string::npos;
  if (!mirror_left_early && vehicle.available_from)
    return vehicle.id + " would leave at " + clock(s.depart) + ", " + fmtnum(v.amount) +
           " min before its shift starts at " + clock(*vehicle.available_from);
  if (mirror_left_early && vehicle.available_until)
    return vehicle.id + " returns at " + clock(s.return_time) + ", " + fmtnum(v.amount) +
           " min after its shift ends at " + clock(*vehicle.available_until);
  return v.detail;  // not reached: the mirror's shift ends are the day's, swapped
}

// --- Visiting restriction (SPEC §2): consecutive users' requested times close enough.

bool check_visiting(const RouteUnderCheck& r, ViolationSink& sink) {
  const Instance& inst = r.inst;
  for (size_t p = 1; p < r.users.size(); ++p) {
    const int a = r.users[p - 1], b = r.users[p];
    if (inst.arc_allowed(a, b)) continue;
    const double gap = std::fabs(inst.requested(b) - inst.requested(a));
    const double limit = inst.task(a) + inst.travel(a, b) + inst.params().gamma;
    if (sink.report({ViolationKind::Visiting, r.vehicle, b, gap - limit,
                     inst.user_id(a) + " -> " + inst.user_id(b) + ": requested times " + fmtnum(gap) +
                         " min apart, more than task + travel + gamma = " + fmtnum(limit)}))
      return true;
  }
  return false;
}

std::string dropoff_visiting(const Instance& day, const Violation& v, const RouteResult& route) {
  // The mirror's arc a -> b is the drop-off arc b -> a.
  const OnRoute at = locate(day, v, route);
  const int next = at.found && at.p + 1 < route.users.size() ? route.users[at.p + 1] : 0;
  return at.who + " -> " + (next > 0 ? day.user_id(next) : "?") +
         ": requested end-of-stop times too far apart for the visiting restriction (mirrored, docs/DROPOFF.md; " +
         fmtnum(v.amount) + " min over)";
}

// --- Seats, one rule per kind (a route without vehicle has no seats to check against).

bool check_seats_of_kind(const RouteUnderCheck& r, ViolationSink& sink, ViolationKind kind, int64_t need, int64_t has,
                         const char* seats) {
  return need > has && sink.report({kind, r.vehicle, 0, double(need - has),
                                    std::to_string(need) + " " + seats + " needed, " + r.vehicle_name + " has " +
                                        std::to_string(has)});
}

bool check_wheelchair_seats(const RouteUnderCheck& r, ViolationSink& sink) {
  return r.vehicle != kNoVehicle &&
         check_seats_of_kind(r, sink, ViolationKind::CapacityWheelchair, r.segment.seats.wheelchair,
                             r.inst.wheelchair_seats(r.vehicle), "wheelchair seats");
}

bool check_normal_seats(const RouteUnderCheck& r, ViolationSink& sink) {
  return r.vehicle != kNoVehicle && check_seats_of_kind(r, sink, ViolationKind::CapacityNormal, r.segment.seats.normal,
                                                        r.inst.normal_seats(r.vehicle), "normal seats");
}

// Seats of one kind (wheelchair or normal): the users needing them, and the
// vehicles offering them.
struct SeatKind {
  const char* user_kind;
  const char* fleet_kind;
  const char* words;  // for messages
  bool wheelchair;
  int (Instance::*seats_of_vehicle)(int) const;
};

void diagnose_seats(const Instance& inst, const SeatKind& sk, std::vector<Diagnosis>& out) {
  int largest = 0;
  int64_t fleet = 0;  // 64 bits: sums of validated seat counts cannot overflow
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    const int s = (inst.*sk.seats_of_vehicle)(k);
    largest = std::max(largest, s);
    fleet += s;
  }
  int64_t needed = 0;
  for (int i = 1; i <= inst.num_users(); ++i) {
    if (inst.wheelchair(i) != sk.wheelchair) continue;
    needed += inst.seats(i);
    if (inst.seats(i) > largest)
      out.push_back({sk.user_kind, i,
                     "user " + inst.user_id(i) + " needs " + std::to_string(inst.seats(i)) + " " + sk.words +
                         " seat(s), but no vehicle has more than " + std::to_string(largest)});
  }
  // With second trips (docs/PROBLEM.md) each seat may be used once per trip.
  const int trips = inst.max_trips();
  if (needed > fleet * trips)
    out.push_back({sk.fleet_kind, 0,
                   "the users need " + std::to_string(needed) + " " + sk.words + " seats in all, but the fleet has " +
                       std::to_string(fleet) +
                       (trips == 1 ? std::string(" (each vehicle makes one trip)")
                                   : " (" + std::to_string(fleet * trips) + " over its " + std::to_string(trips) +
                                         " trips per vehicle)")});
}

void diagnose_wheelchair_seats(const DiagnosisView& view, std::vector<Diagnosis>& out) {
  diagnose_seats(view.inst,
                 {"wheelchair_seats", "fleet_wheelchair_seats", "wheelchair", true, &Instance::wheelchair_seats}, out);
}
void diagnose_normal_seats(const DiagnosisView& view, std::vector<Diagnosis>& out) {
  diagnose_seats(view.inst, {"normal_seats", "fleet_normal_seats", "normal", false, &Instance::normal_seats}, out);
}

// --- Incompatible pairs (core/pairs.h), once per pair, at the later user.

bool check_pairs(const RouteUnderCheck& r, ViolationSink& sink) {
  return for_each_conflict(r.inst, r.users, [&](size_t p, size_t q) {
    return sink.report({ViolationKind::Incompatible, r.vehicle, r.users[q], 1,
                        r.inst.user_id(r.users[p]) + " and " + r.inst.user_id(r.users[q]) + " must not ride together"});
  });
}

// The table. Its order is the order of the evaluator's violations within a
// route (plans and tests compare them).
const RouteRule kRouteRules[] = {
    {.kind = ViolationKind::GivenTime,
     .name = "given_time",
     .check = check_given_times,
     .dropoff_detail = dropoff_given_times},
    {.kind = ViolationKind::Window, .name = "window", .check = check_window, .dropoff_detail = dropoff_window},
    {.kind = ViolationKind::Arrival,
     .name = "arrival",
     .check = check_arrival,
     .dropoff_detail = dropoff_arrival,
     .diagnose_user = diagnose_too_far},
    {.kind = ViolationKind::MaxRide,
     .name = "max_ride",
     .check = check_max_ride,
     .dropoff_detail = dropoff_max_ride,
     .diagnose_user = diagnose_ride_limit},
    {.kind = ViolationKind::FixedVehicle, .name = "fixed_vehicle", .check = check_fixed_vehicle},
    {.kind = ViolationKind::Shift,
     .name = "shift",
     .check = check_shift,
     .dropoff_detail = dropoff_shift,
     .diagnose_user = diagnose_shift},
    {.kind = ViolationKind::Visiting, .name = "visiting", .check = check_visiting, .dropoff_detail = dropoff_visiting},
    {.kind = ViolationKind::CapacityWheelchair,
     .name = "capacity_wheelchair",
     .check = check_wheelchair_seats,
     .diagnose_fleet = diagnose_wheelchair_seats},
    {.kind = ViolationKind::CapacityNormal,
     .name = "capacity_normal",
     .check = check_normal_seats,
     .diagnose_fleet = diagnose_normal_seats},
    {.kind = ViolationKind::Incompatible, .name = "incompatible", .check = check_pairs},
};

}  // namespace

std::span<const RouteRule> route_rules() { return kRouteRules; }

const RouteRule* route_rule(ViolationKind kind) {
  for (const RouteRule& rule : kRouteRules)
    if (rule.kind == kind) return &rule;
  return nullptr;
}

bool check_route(const Instance& inst, int vehicle, std::span<const int> users, const RouteSchedule& schedule,
                 bool given_times, std::vector<Violation>* out) {
  if (users.empty()) return true;
  const std::string name = vehicle == kNoVehicle ? "(no vehicle)" : inst.vehicle_id(vehicle);
  const RouteSegment segment = segment_of(inst, users);
  const RouteUnderCheck route{inst, vehicle, users, schedule, segment, given_times, name};
  ViolationSink sink(out);
  for (const RouteRule& rule : kRouteRules)
    if (rule.check(route, sink)) return false;
  return sink.ok();
}

}  // namespace nctd
