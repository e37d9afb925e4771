#pragma once
// One scored plan as the tables a dispatcher reads (issue 14): a row per route
// and a row per stop, with the ids, names and notes of the day, the planned
// pickup, the window, and each user's ride. The HTML report, the CSV schedule
// and the GeoJSON export are all written from this view, so they agree with
// each other and with the evaluator (whose schedule they copy, never redo).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "core/instance.h"

namespace nctd::report {

struct StopRow {
  int route = 0;  // index into PlanView::routes
  int order = 0;  // 1-based position in the route
  int node = 0;   // the user's node (1..N)
  std::string user, name, notes;
  std::map<std::string, std::string> extra;  // the day's extra texts for the user (address, phone, ...)
  bool wheelchair = false;
  int seats = 1;
  double pickup = 0;  // the planned pickup (drop-off days: home arrival; the evaluator's schedule)
  double window_open = 0, window_close = 0;  // the allowed pickup window
  double requested = 0, arrive_by = 0;       // TS and TG (drop-off days: depart_after)
  bool requested_given = true;               // false: the day gives a window, no time (requested = its middle)
  double ride = 0;                           // minutes on board (the evaluator's, SPEC §8)
  std::optional<Point> location;
};

struct RouteRow {
  std::string vehicle;  // the vehicle's id ("" when the route names none)
  int vehicle_index = -1;
  int trip = 0;        // on a day with second trips (docs/PROBLEM.md): which trip of its vehicle (1, 2, ...); else 0
  std::string driver;  // the vehicle's driver, if the day names one
  std::map<std::string, std::string> extra;  // the vehicle's extra texts
  std::string seats;                         // "2W+4N", or "-" without a vehicle
  int users = 0;
  double leaves = 0, returns = 0;  // departure from and return to the facility
  double due = 0;  // the latest allowed return (min TG - beta); drop-off days: the earliest allowed departure
  // Second trips (docs/PROBLEM.md): when the vehicle's next trip must leave earlier than `due` allows, the latest
  // that trip may leave (then due = it less the turnaround); else -1.
  double next_trip_latest = -1;
  double turnaround = 0;
  double ot = 0, travel = 0, stay = 0;
};

struct PlanView {
  std::string day;               // the instance's name
  std::string date;              // its calendar date (YYYY-MM-DD), "" when the day has none
  bool dropoff = false;          // a drop-off day: stops are drop-offs, `due` the earliest departure
  std::vector<RouteRow> routes;  // the non-empty routes, in the plan's order
  std::vector<StopRow> stops;    // route by route, in visiting order
  std::vector<std::string> unused_vehicles;
  std::vector<int> unassigned;                             // the nodes of the users in no route
  std::vector<std::string> unassigned_ids;                 // their ids, aligned with unassigned
  std::vector<std::optional<Point>> unassigned_locations;  // their homes, aligned with unassigned
  double beta = 0;                                         // minutes to get users in: due = min arrive_by - beta
  std::optional<Point> facility;
  CoordKind coords = CoordKind::None;
};

PlanView plan_view(const Instance& inst, const Evaluation& ev);

// How the pages name a route's vehicle ("(no vehicle)" when it has none) and a stop's user ("name (id)", or the id).
std::string vehicle_label(const RouteRow& route);
std::string user_label(const StopRow& stop);

// The driver sheet's "be ready at" for a pick-up (docs/DISPATCH.md, Driver sheets): the promised pickup less
// `margin` minutes, never before the window opens, since no plan picks a user up before that.
double be_ready_at(const StopRow& stop, double margin);

// A route's time bound: the latest allowed return (min TG - beta), or on a
// drop-off day the earliest allowed departure (max depart_after).
double route_bound(const Instance& inst, const std::vector<int>& users);

}  // namespace nctd::report
