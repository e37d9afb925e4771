#pragma once
// A day for other routing tools (`nctd export --format vroom|vrplib DAY`, issue 16, docs/VRPTW.md "Exchange"), and
// a VROOM solution back as a plan (`nctd import-solution --vroom`), so that nctd, VROOM, LKH-3, PyVRP or HGS can
// run on identical data and every plan is scored by nctd's evaluator.
//
// VROOM input JSON: a job per user (location_index into matrices.car.durations, service = task, pickup =
// [normal seats, wheelchair seats], time_windows = [[earliest, latest]], skills = [k + 1] for a user fixed to
// vehicle k), a vehicle per vehicle (start and end at the facility, capacity [normal, wheelchair], time_window
// [0, arrive_by - beta], skills [k + 1], costs.fixed = the vehicle cost). Times are whole seconds (VROOM's unit):
// minutes times 60, rounded so that a plan VROOM keeps is one nctd keeps (travel, tasks and openings up,
// closings down).
//
// VRPLIB CVRPTW (the layout LKH-3 reads, and `nctd import --format vrplib` reads it back): node 1 the facility, node
// i + 1 user i, EDGE_WEIGHT_TYPE EXPLICIT / FULL_MATRIX with the day's travel minutes written exactly, DEMAND
// the seats, TIME_WINDOW [earliest, latest], SERVICE_TIME the task, the depot's window [0, arrive_by - beta],
// CAPACITY the one seat count of the fleet.
//
// What a format cannot hold (incompatible pairs, a binding visiting restriction, different arrive_by, ride
// limits, drop-off days; for VRPLIB also wheelchairs, a mixed fleet and fixed vehicles) is listed by
// export_limits; the export refuses such a day unless asked to leave them out. Neither format holds nctd's
// objective: both tools minimise total travel (VROOM: plus the fixed vehicle cost).
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::io {

enum class ExchangeFormat { Vroom, Vrplib };

// What of the day the format cannot hold, one line each ("3 incompatible pairs", ...); empty: the file is the
// day's whole problem but for the objective.
std::vector<std::string> export_limits(const Instance& inst, ExchangeFormat format);

// What the file holds but another tool may read differently, one line each (nothing is left out): times that
// are not whole seconds (VROOM: rounded the safe way), fractional or asymmetric VRPLIB weights (tools that
// read integer weights, LKH-3 among them, round them; some assume a symmetric matrix).
std::vector<std::string> export_notes(const Instance& inst, ExchangeFormat format);

// The file's text. InputError("--format", ...) listing export_limits unless lossy is set; with lossy those
// rules are left out (the lines are what the caller tells its user). A drop-off day is refused either way.
std::string vroom_input_json(const Instance& inst, bool lossy = false);
std::string vrplib_text(const Instance& inst, bool lossy = false);

// A VROOM solution (its output JSON: routes[].vehicle, routes[].steps[] with "type": "job" and "id") for a day
// exported by vroom_input_json: job i is user i, vehicle k + 1 vehicle k. Unassigned jobs are left out of the
// plan (the evaluator reports them). InputError naming the JSON path for an unknown job or vehicle, a job
// served twice, a vehicle with two routes, or a file that is not VROOM's output. `cost` is VROOM's
// summary.cost (seconds) when given.
struct VroomSolution {
  Solution plan;
  std::optional<double> cost;
  int unassigned = 0;
};
VroomSolution parse_vroom_solution(const std::string& text, const std::string& where, const Instance& inst);

}  // namespace nctd::io
