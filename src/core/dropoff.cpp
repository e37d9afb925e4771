#include "core/dropoff.h"

#include <algorithm>

#include "core/clock.h"
#include "core/fmt_detail.h"

namespace nctd {

namespace {

using detail::fmtnum;

// A stop time on one side as the other side's (the map is its own inverse).
double mirror_time(const Instance& day, int user, double t) { return day.mirror_origin() - t - day.task(user); }

Route mirrored_route(const Instance& day, const Route& route) {
  Route out = route;
  std::reverse(out.users.begin(), out.users.end());
  std::reverse(out.pickups.begin(), out.pickups.end());
  for (size_t p = 0; p < out.pickups.size(); ++p) out.pickups[p] = mirror_time(day, out.users[p], out.pickups[p]);
  return out;
}

std::string clock(double t) { return format_clock(t, true); }

// The violation v found on the pick-up form, in drop-off words and times (the route's natural schedule s).
std::string dropoff_detail(const Instance& day, const Violation& v, const RouteResult& route) {
  const auto& users = route.users;
  const auto at = std::find(users.begin(), users.end(), v.user);
  const size_t p = static_cast<size_t>(at - users.begin());
  const bool on_route = v.user > 0 && at != users.end();
  const std::string who = v.user > 0 ? day.user_id(v.user) : "";
  switch (v.kind) {
    case ViolationKind::Window:
      // Late on the mirror is early here: the drop-offs after it force this one before its window opens.
      return "drop-off of " + who + (on_route ? " at " + clock(route.schedule.pickups[p]) : "") + " is " +
             fmtnum(v.amount) + " min before its window opens at " + clock(day.earliest(v.user)) +
             " (a given time, or forced by the later drop-offs' windows and travel)";
    case ViolationKind::Arrival:
      return "must leave the facility by " + clock(route.schedule.depart) + " to keep the drop-off windows, " +
             fmtnum(v.amount) + " min before " + who + " may depart (depart_after " + clock(day.depart_after(v.user)) +
             ")";
    case ViolationKind::Visiting: {
      // The mirror's arc a -> b is the drop-off arc b -> a.
      const int next = on_route && p + 1 < users.size() ? users[p + 1] : 0;
      return who + " -> " + (next > 0 ? day.user_id(next) : "?") +
             ": requested end-of-stop times too far apart for the visiting restriction (mirrored, docs/DROPOFF.md; " +
             fmtnum(v.amount) + " min over)";
    }
    case ViolationKind::GivenTime:
      return "given drop-off time of " + who + (on_route ? " (" + clock(route.schedule.pickups[p]) + ")" : "") +
             " cannot be kept: " + fmtnum(v.amount) +
             " min too late for its window or for the given time of the next drop-off";
    case ViolationKind::MaxRide:
      return "ride of " + who + " is " + (on_route ? fmtnum(route.schedule.rides[p]) : "?") + " min (leaves " +
             clock(route.schedule.depart) + ", home " + (on_route ? clock(route.schedule.pickups[p]) : "?") +
             "), over its limit of " + fmtnum(on_route ? route.schedule.rides[p] - v.amount : 0) + " min";
    default:  // seats, pairs, cover, vehicles: no times, the same words
      return v.detail;
  }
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
    if (r >= 0) v.detail = dropoff_detail(day, v, ev.routes[static_cast<size_t>(r)]);
  }
  return ev;
}

}  // namespace nctd
