#include "core/dropoff.h"

#include <algorithm>

#include "core/route_check.h"

namespace nctd {

namespace {

// A stop time on one side as the other side's (the map is its own inverse).
double mirror_time(const Instance& day, int user, double t) { return day.mirror_origin() - t - day.task(user); }

Route mirrored_route(const Instance& day, const Route& route) {
  Route out = route;
  std::reverse(out.users.begin(), out.users.end());
  std::reverse(out.pickups.begin(), out.pickups.end());
  for (size_t p = 0; p < out.pickups.size(); ++p) out.pickups[p] = mirror_time(day, out.users[p], out.pickups[p]);
  return out;
}

}  // namespace

Route to_pickup_form(const Instance& day, const Route& route) { return mirrored_route(day, route); }
Route from_pickup_form(const Instance& day, const Route& route) { return mirrored_route(day, route); }

Solution to_pickup_form(const Instance& day, Solution plan) {
  for (Route& r : plan.routes) r = mirrored_route(day, r);
  return plan;
}
Solution from_pickup_form(const Instance& day, Solution plan) { return to_pickup_form(day, std::move(plan)); }

Evaluation evaluate_dropoff(const Instance& day, const Solution& plan, const Objective& objective) {
  const Instance& mirror = day.pickup_form();
  Evaluation ev = evaluate(mirror, to_pickup_form(day, plan), objective);
  std::vector<int> route_of_user(static_cast<size_t>(day.num_nodes()), -1);
  for (size_t r = 0; r < ev.routes.size(); ++r) {
    RouteResult& rr = ev.routes[r];
    RouteSchedule& s = rr.schedule;
    std::reverse(rr.users.begin(), rr.users.end());
    std::reverse(s.pickups.begin(), s.pickups.end());
    for (size_t p = 0; p < s.pickups.size(); ++p) s.pickups[p] = mirror_time(day, rr.users[p], s.pickups[p]);
    if (!rr.users.empty()) {
      const double mirror_depart = s.depart, mirror_return = s.return_time;
      s.depart = day.mirror_origin() - mirror_return;
      s.return_time = day.mirror_origin() - mirror_depart;
    }
    s.rides.clear();
    for (double d : s.pickups) s.rides.push_back(d - s.depart);
    for (int u : rr.users) route_of_user[static_cast<size_t>(u)] = static_cast<int>(r);
  }
  for (Violation& v : ev.violations) {
    const int r = v.user > 0 ? route_of_user[static_cast<size_t>(v.user)] : -1;
    // Each rule's own drop-off words (core/route_check.h); seats, pairs, cover, vehicles keep theirs.
    const RouteRule* rule = route_rule(v.kind);
    if (r >= 0 && rule && rule->dropoff_detail)
      v.detail = rule->dropoff_detail(day, v, ev.routes[static_cast<size_t>(r)]);
  }
  return ev;
}

}  // namespace nctd
