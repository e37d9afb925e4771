#include "core/route_segment.h"

#include "core/tolerance.h"

namespace nctd {

RouteSegment segment_of(const Instance& inst, int u) {
  RouteSegment s;
  s.first = s.last = u;
  s.size = 1;
  s.duration = inst.task(u);
  s.earliest_start = inst.earliest(u);
  s.latest_start = inst.latest(u);
  s.min_arrive_by = inst.arrive_by(u);
  s.seats = seats_of(inst, u);
  return s;
}

RouteSegment segment_of(const Instance& inst, std::span<const int> users) {
  RouteSegment s;
  for (int u : users) {
    const bool first = s.empty();
    s.append(segment_of(inst, u), first ? 0.0 : inst.travel(s.last, u), first || inst.arc_allowed(s.last, u));
  }
  return s;
}

RouteFigures route_figures(const Instance& inst, const Objective& objective, const RouteSegment& s) {
  RouteFigures f = route_timing(inst, s);
  if (!s.empty()) f.ot = objective.route_cost(f.travel, f.stay);
  return f;
}

RouteFigures route_timing(const Instance& inst, const RouteSegment& s) {
  RouteFigures f;
  if (s.empty()) return f;
  f.travel = inst.travel(0, s.first) + s.travel + inst.travel(s.last, 0);
  f.stay = s.duration - s.travel;
  f.return_time = s.earliest_start + s.duration + inst.travel(s.last, 0);
  f.deadline = s.min_arrive_by - inst.params().beta;
  f.timing_feasible = s.time_warp <= kTimeEps && f.return_time <= f.deadline + kTimeEps && s.forbidden_arcs == 0;
  return f;
}

}  // namespace nctd
