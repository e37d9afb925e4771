#include "core/route_segment.h"

#include "core/deviation_schedule.h"
#include "core/errors.h"

namespace nctd {

void refuse_priced_deviation(const char* who) {
  throw InternalError(std::string(who) +
                      ": the objective prices deviation, so a route's cost needs its sequence (route_cost)");
}

double route_tasks(const Instance& inst, std::span<const int> users) {
  double tasks = 0;
  for (int u : users) tasks += inst.task(u);
  return tasks;
}

double route_cost(const Instance& inst, const Objective& objective, std::span<const int> users,
                  const RouteFigures& timing, const VehicleShift& shift) {
  if (users.empty()) return 0;
  if (!objective.prices_deviation()) return objective.route_cost(timing.travel, timing.stay, 0);
  const Weights& w = objective.weights();
  const DeviationChoice d = deviation_schedule(inst, w.stay, w.deviation, users, nullptr, shift);
  return objective.route_cost(timing.travel, route_tasks(inst, users) + d.waiting, d.deviation);
}

RouteSegment segment_of(const Instance& inst, int u) {
  RouteSegment s;
  s.first = s.last = u;
  s.size = 1;
  s.duration = inst.task(u);
  s.earliest_start = inst.earliest(u);
  s.latest_start = inst.latest(u);
  s.min_arrive_by = inst.arrive_by(u);
  s.seats = seats_of(inst, u);
  s.last_task = inst.task(u);
  s.ride_to_last = -inst.max_ride(u);
  s.close_reach = -inst.latest(u);
  s.ride_pairs = -inst.max_ride(u) - inst.latest(u);
  return s;
}

void append_user(const Instance& inst, RouteSegment& s, int u) {
  const bool first = s.empty();
  s.append(segment_of(inst, u), first ? 0.0 : inst.travel(s.last, u), first || inst.arc_allowed(s.last, u));
}

RouteSegment segment_of(const Instance& inst, std::span<const int> users) {
  inst.require_pickup_form("the segment fold");
  RouteSegment s;
  for (int u : users) append_user(inst, s, u);
  return s;
}

RouteFigures route_figures(const Instance& inst, const Objective& objective, const RouteSegment& s) {
  return route_figures(objective, s, inst.travel(0, s.first), inst.travel(s.last, 0), inst.params().beta);
}

RouteFigures route_timing(const Instance& inst, const RouteSegment& s, int vehicle) {
  return route_timing(s, inst.travel(0, s.first), inst.travel(s.last, 0), inst.params().beta, inst.shift(vehicle));
}

}  // namespace nctd
