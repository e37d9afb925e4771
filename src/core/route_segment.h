#pragma once
// The timed route rules of SPEC §2-3 as segments that merge in O(1)
// (docs/ARCHITECTURE.md point 2, after PyVRP's DurationSegment). One fold for the
// whole project: the evaluator computes every route's figures with it, and
// the search's SegmentModel (search/segment.h) merges the same segments when
// it scores moves, so the two cannot disagree on cost or timing.
//
// The search keeps its own arrays of the facility legs (compact, hot in
// cache) and adds incompatible-pair bitsets on top (search::Segment derives
// from RouteSegment), but it merges with RouteSegment::append and takes its
// figures from the route_timing/route_figures below: one formula.
//
// A segment covers the span from its first pickup to the end of its last
// task (the vehicle leaves the facility in time, SPEC §3):
//   duration        minimal length of that span (tasks + inner travel + the
//                   least waiting the windows force);
//   earliest_start  earliest first pickup that needs no extra waiting;
//   latest_start    latest first pickup that makes no user late;
//   time_warp       0 exactly when every window can be met; otherwise a
//                   positive measure of lateness.
// For a route whose windows can be met this gives exactly the min-waiting
// schedule's figures: stay = duration - inner travel (tasks + minimal
// waiting), return = earliest_start + duration + c(last, 0).
//
// Ride limits (SPEC §8 max_ride). The min-waiting schedule takes every pickup
// as late as the earliest end allows, which also gives every user the
// shortest ride any schedule of the sequence can (docs/DROPOFF.md proves
// it), so a sequence meets its limits iff that schedule does. That pickup is
// t_j = min over k >= j of (L_k - D(j,k)), with D(j,k) the tasks and travel
// from j's pickup to k's without waiting, L_k the window close l_k, and L_m
// the last pickup itself. So ride_j = return - t_j <= R_j holds for all j iff
//   D(j,m) + task_m + c(m,0) <= R_j        (ride_to_last below), and
//   return + D(j,k) - R_j - l_k <= 0       for all j <= k (ride_pairs),
// and three maxima merge in O(1) like the rest:
//   span         D(first, last);
//   ride_to_last max_j (D(j, last) - R_j);
//   close_reach  max_k (D(first, k) - l_k);
//   ride_pairs   max_{j<=k} (D(j,k) - R_j - l_k).
// Without limits (R = +inf) the two ride maxima are -inf and never bind.
#include <algorithm>
#include <limits>
#include <span>

#include "core/instance.h"
#include "core/objective.h"
#include "core/route_rules.h"
#include "core/tolerance.h"

namespace nctd {

struct RouteSegment {
  int first = 0;           // first user (0: empty segment)
  int last = 0;            // last user
  int size = 0;            // number of users
  int forbidden_arcs = 0;  // consecutive pairs that break the visiting restriction
  double travel = 0;       // travel between consecutive users inside
  double duration = 0;
  double time_warp = 0;
  double earliest_start = 0;
  double latest_start = 0;
  double min_arrive_by = std::numeric_limits<double>::infinity();
  SeatCount seats;
  double last_task = 0;
  double span = 0;
  double ride_to_last = -std::numeric_limits<double>::infinity();
  double close_reach = 0;
  double ride_pairs = -std::numeric_limits<double>::infinity();

  bool empty() const { return size == 0; }
  bool operator==(const RouteSegment&) const = default;

  // This segment followed by b, driving `edge` minutes from last to b.first;
  // arc_allowed: whether that arc keeps the visiting restriction (hot loops
  // that know it is allowed pass true).
  void append(const RouteSegment& b, double edge, bool arc_allowed) {
    if (b.empty()) return;
    if (empty()) {
      *this = b;
      return;
    }
    const double at_second = duration - time_warp + edge;
    const double diff_wait = std::max(b.earliest_start - at_second - latest_start, 0.0);
    const double diff_warp = std::max(earliest_start + at_second - b.latest_start, 0.0);
    last = b.last;
    size += b.size;
    // Sums in the order a + edge + b (floating point: one order everywhere).
    travel = travel + edge + b.travel;
    duration = duration + b.duration + edge + diff_wait;
    time_warp = time_warp + b.time_warp + diff_warp;
    earliest_start = std::max(b.earliest_start - at_second, earliest_start) - diff_wait;
    latest_start = std::min(b.latest_start - at_second, latest_start) + diff_warp;
    min_arrive_by = std::min(min_arrive_by, b.min_arrive_by);
    seats += b.seats;
    forbidden_arcs = forbidden_arcs + b.forbidden_arcs + (arc_allowed ? 0 : 1);
    const double link = last_task + edge;  // from the pickup at the old last user to b's first
    ride_pairs = std::max({ride_pairs, b.ride_pairs, ride_to_last + link + b.close_reach});
    ride_to_last = std::max(ride_to_last + link + b.span, b.ride_to_last);
    close_reach = std::max(close_reach, span + link + b.close_reach);
    span = span + link + b.span;
    last_task = b.last_task;
  }
};

// The segment of one user, and of a sequence merged left to right.
RouteSegment segment_of(const Instance& inst, int user);
RouteSegment segment_of(const Instance& inst, std::span<const int> users);
// One step of that fold: s followed by user (routes built one user at a
// time, e.g. the learned dispatcher's decoding, get the same bits).
void append_user(const Instance& inst, RouteSegment& s, int user);

// A route's figures from the segment of all its users.
struct RouteFigures {
  double travel = 0;                                          // facility legs included
  double stay = 0;                                            // tasks + minimal waiting
  double ot = 0;                                              // w_t * travel + w_s * stay; 0 for an empty route
  double return_time = 0;                                     // earliest return to the facility
  double deadline = std::numeric_limits<double>::infinity();  // min arrive_by on board - beta
  // window, arrival, visiting and ride limits (seats and pairs are checked apart)
  bool timing_feasible = true;
};
// ot is the min-waiting schedule's OT: with an objective that prices
// deviation (SPEC §8) a route's cost depends on its whole sequence, so
// route_figures refuses such an objective (InternalError) and callers take
// route_cost below.
RouteFigures route_figures(const Instance& inst, const Objective& objective, const RouteSegment& s);
// The same without the cost (ot stays 0): times and travel only; with a vehicle, within its shift.
RouteFigures route_timing(const Instance& inst, const RouteSegment& s, int vehicle = -1);

// The cost OT_k of a route that keeps its timing rules, given its timing
// figures (route_timing of its segment): w_t * travel + w_s * stay, and with
// a deviation weight that of the schedule core/deviation_schedule.h chooses.
// The evaluator's operating_time of the same route gives the same bits.
double route_cost(const Instance& inst, const Objective& objective, std::span<const int> users,
                  const RouteFigures& timing, const VehicleShift& shift = {});
// Sum of the users' tasks, in route order.
double route_tasks(const Instance& inst, std::span<const int> users);

// The formula behind both, given the facility legs leg_out = travel(0,
// s.first) and leg_back = travel(s.last, 0) (ignored for an empty segment):
// callers that keep their own copies of the legs pass them.
//
// With the vehicle's shift (docs/PROBLEM.md): the first pickup is at the
// earliest start or, when the shift begins later, shift.start + leg_out (the
// vehicle leaves when its shift begins; no cost counts time at the
// facility). Any first pickup up to latest_start keeps the segment's
// duration, so the return moves by as much; it must also be back by
// shift.end. Without a shift the figures are the bits they always were.
inline RouteFigures route_timing(const RouteSegment& s, double leg_out, double leg_back, double beta,
                                 const VehicleShift& shift = {}) {
  RouteFigures f;
  if (s.empty()) return f;
  f.travel = leg_out + s.travel + leg_back;
  f.stay = s.duration - s.travel;
  const double first = std::max(s.earliest_start, shift.start + leg_out);
  f.return_time = first + s.duration + leg_back;
  f.deadline = std::min(s.min_arrive_by - beta, shift.end);
  f.timing_feasible = s.time_warp <= kTimeEps && f.return_time <= f.deadline + kTimeEps && s.forbidden_arcs == 0 &&
                      s.ride_to_last + s.last_task + leg_back <= kTimeEps && f.return_time + s.ride_pairs <= kTimeEps &&
                      (first <= s.earliest_start || first <= s.latest_start + kTimeEps);
  return f;
}
// The latest the vehicle may leave the facility for this route and still keep its windows and ride limits and
// be back by min(deadline, the route's own arrival rule): the first pickup at most latest_start, and the return
// (first pickup + duration + leg back) in time, also for the ride pairs above. The chain of a vehicle's trips
// (docs/PROBLEM.md, Multi-trip) is read backward with it.
inline double latest_departure(const RouteSegment& s, double leg_out, double leg_back, double beta, double deadline) {
  const double due = std::min(deadline, s.min_arrive_by - beta);
  const double latest_first =
      std::min({s.latest_start, due - s.duration - leg_back, -s.ride_pairs - s.duration - leg_back});
  return latest_first - leg_out;
}
[[noreturn]] void refuse_priced_deviation(const char* who);
inline RouteFigures route_figures(const Objective& objective, const RouteSegment& s, double leg_out, double leg_back,
                                  double beta) {
  if (objective.prices_deviation()) refuse_priced_deviation("route_figures");
  RouteFigures f = route_timing(s, leg_out, leg_back, beta);
  if (!s.empty()) f.ot = objective.route_cost(f.travel, f.stay, 0);
  return f;
}

}  // namespace nctd
