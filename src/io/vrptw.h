#pragma once
// The research benchmarks as days (`nctd import --format solomon|vrplib`,
// docs/VRPTW.md): Solomon's and Gehring-Homberger's VRPTW text files, and
// CVRPTW in VRPLIB form (LKH-3's NODE_COORD / DEMAND / TIME_WINDOW /
// SERVICE_TIME sections).
//
// A customer becomes a user `c<number>` (Solomon's customer number; in a
// VRPLIB file the customers numbered in node order without the depot, so with
// the depot at node 1 node 18 is customer c17, as in LKH-3's copies of
// Solomon's files) with an explicit
// window [ready, due] for the start of service, the service time as its
// task and the demand as seats; the fleet is the file's vehicle number, each
// vehicle with the capacity as normal seats. The depot's due date is every
// user's arrive_by (beta 0), the visiting restriction is off (gamma at
// nctd's limit), and the objective is the total distance (params.objective
// "total", w_travel 1, w_stay 0), or vehicles first and then distance.
//
// Travel is the Euclidean distance, one minute per unit (planar x/y, speed
// 60 km/h), exact by default; the DIMACS convention (truncated to one
// decimal) or a VRPLIB file's own EDGE_WEIGHT_TYPE (EUC_2D rounded, FLOOR_2D
// with its SCALE) give an explicit matrix instead.
#include <optional>
#include <string>
#include <vector>

#include "core/instance.h"

namespace nctd::io {

enum class VrptwFormat { Solomon, Vrplib };
// exact: sqrt(dx^2 + dy^2); dimacs: truncated to one decimal; file: what a
// VRPLIB file's EDGE_WEIGHT_TYPE says (Solomon files: exact).
enum class VrptwDistances { File, Exact, Dimacs };
enum class VrptwObjective { Distance, VehiclesThenDistance };

struct VrptwRequest {
  std::string path;
  VrptwFormat format = VrptwFormat::Solomon;
  VrptwDistances distances = VrptwDistances::File;
  VrptwObjective objective = VrptwObjective::Distance;
  std::optional<int> vehicles;  // replaces the file's vehicle number
  std::string name;             // default: the file's NAME (or its first line)
};

// The day, checked as every instance is. InputError naming the file and line
// of the first problem.
InstanceSpec import_vrptw(const VrptwRequest& request);

// The same from text (tests): `where` names it in errors.
InstanceSpec import_vrptw_text(const std::string& text, const std::string& where, const VrptwRequest& request);

}  // namespace nctd::io
