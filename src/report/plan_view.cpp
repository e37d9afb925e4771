#include "report/plan_view.h"

#include <fmt/core.h>

#include <algorithm>
#include <limits>

#include "core/route_segment.h"

namespace nctd::report {

double route_bound(const Instance& inst, const std::vector<int>& users) {
  double bound = inst.is_dropoff() ? 0.0 : std::numeric_limits<double>::infinity();
  for (int u : users)
    bound = inst.is_dropoff() ? std::max(bound, inst.depart_after(u)) : std::min(bound, inst.arrive_by(u));
  return inst.is_dropoff() ? bound : bound - inst.params().beta;
}

std::string vehicle_label(const RouteRow& route) {
  if (route.vehicle.empty()) return "(no vehicle)";
  return route.trip > 0 ? route.vehicle + " trip " + std::to_string(route.trip) : route.vehicle;
}

std::string user_label(const StopRow& stop) {
  return stop.name.empty() ? stop.user : stop.name + " (" + stop.user + ")";
}

double be_ready_at(const StopRow& stop, double margin) {
  return std::max(stop.pickup - margin, std::min(stop.window_open, stop.pickup));
}

namespace {

// Second trips: read each vehicle's trips backward (docs/PROBLEM.md, Multi-trip): a trip must be back in time for
// the next one to leave by its latest departure, less the turnaround. Where that is earlier than the trip's own
// deadline, it is the deadline the sheet and the timeline show.
void chain_due_times(const Instance& inst, const std::vector<std::vector<int>>& users, std::vector<RouteRow>& rows) {
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    double deadline = inst.shift(k).end, next_latest = -1;
    for (size_t r = rows.size(); r-- > 0;) {
      if (rows[r].vehicle_index != k) continue;
      const double chained = deadline;
      if (next_latest >= 0 && chained < rows[r].due) {
        rows[r].due = chained;
        rows[r].next_trip_latest = next_latest;
        rows[r].turnaround = inst.turnaround();
      }
      const RouteSegment seg = segment_of(inst, users[r]);
      next_latest =
          latest_departure(seg, inst.travel(0, seg.first), inst.travel(seg.last, 0), inst.params().beta, deadline);
      deadline = next_latest - inst.turnaround();
    }
  }
}

}  // namespace

PlanView plan_view(const Instance& inst, const Evaluation& ev) {
  PlanView v;
  v.day = inst.name();
  v.date = inst.spec().date;
  v.dropoff = inst.is_dropoff();
  v.facility = inst.spec().facility;
  v.coords = inst.coords();
  std::vector<bool> used(static_cast<size_t>(inst.num_vehicles()), false);
  std::vector<bool> served(static_cast<size_t>(inst.num_nodes()), false);
  std::vector<std::vector<int>> route_users;  // per row of v.routes
  for (const RouteResult& r : ev.routes) {
    if (r.users.empty()) continue;
    const RouteSchedule& s = r.schedule;
    RouteRow row;
    row.vehicle_index = r.vehicle;
    if (inst.multi_trip()) row.trip = r.trip;
    if (r.vehicle != kNoVehicle) {
      used[static_cast<size_t>(r.vehicle)] = true;
      row.vehicle = inst.vehicle_id(r.vehicle);
      row.driver = inst.vehicle(r.vehicle).driver;
      row.extra = inst.vehicle(r.vehicle).extra;
      row.seats = fmt::format("{}W+{}N", inst.wheelchair_seats(r.vehicle), inst.normal_seats(r.vehicle));
    } else {
      row.seats = "-";
    }
    row.users = static_cast<int>(r.users.size());
    row.leaves = s.depart;
    row.returns = s.return_time;
    row.due = route_bound(inst, r.users);
    row.ot = r.ot;
    row.travel = s.travel;
    row.stay = s.stay;
    const int route = static_cast<int>(v.routes.size());
    v.routes.push_back(row);
    route_users.push_back(r.users);
    for (size_t p = 0; p < r.users.size(); ++p) {
      const int u = r.users[p];
      served[static_cast<size_t>(u)] = true;
      const UserSpec& spec = inst.user(u);
      StopRow stop;
      stop.route = route;
      stop.order = static_cast<int>(p) + 1;
      stop.node = u;
      stop.user = spec.id;
      stop.name = spec.name;
      stop.notes = spec.notes;
      stop.extra = spec.extra;
      stop.wheelchair = spec.wheelchair;
      stop.seats = spec.seats;
      stop.pickup = s.pickups[p];
      stop.window_open = inst.earliest(u);
      stop.window_close = inst.latest(u);
      stop.requested = inst.requested(u);
      stop.requested_given = spec.pickup.has_value();
      stop.arrive_by = v.dropoff ? inst.depart_after(u) : inst.arrive_by(u);
      stop.ride = s.rides[p];
      stop.location = spec.location;
      v.stops.push_back(std::move(stop));
    }
  }
  if (inst.multi_trip()) chain_due_times(inst, route_users, v.routes);
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (!used[static_cast<size_t>(k)]) v.unused_vehicles.push_back(inst.vehicle_id(k));
  for (int u = 1; u <= inst.num_users(); ++u)
    if (!served[static_cast<size_t>(u)]) {
      v.unassigned.push_back(u);
      v.unassigned_ids.push_back(inst.user_id(u));
      v.unassigned_locations.push_back(inst.user(u).location);
    }
  v.beta = inst.params().beta;
  return v;
}

}  // namespace nctd::report
