#pragma once
// Problem parameters of docs/PROBLEM.md and the objective's weights, with the
// paper's defaults: the member initialisers below are the only place a
// default is written. core/param_fields.h names each field once (key, bound)
// for validation, the files and --weights.
#include <optional>

namespace nctd {

// How route costs add up to the plan's (docs/PROBLEM.md, docs/VRPTW.md): the
// paper's w_mean * MeanOT + w_max * MaxOT, or their plain sum (the VRPTW
// benchmarks' total distance).
enum class Aggregate { MeanMax, Total };

// The objective's weights. The instance file's `params` (w_travel, ...) are a
// day's own; a solve may override them (--weights, the service's "weights").
struct Weights {
  double travel = 0.9;   // w_t: on travel minutes
  double stay = 0.1;     // w_s: on stay minutes (waiting + tasks)
  double mean = 1;       // w_mean: on MeanOT = (1/NV) sum OT_k
  double max = 1;        // w_max: on MaxOT
  double deviation = 0;  // w_dev: on sum |t_j - TS_j| per route (docs/DEVIATION.md); 0: the paper's
  // docs/VRPTW.md: the plan's cost as the sum of route costs (w_mean, w_max unused), and a cost per used vehicle.
  Aggregate aggregate = Aggregate::MeanMax;
  double vehicle = 0;
  bool operator==(const Weights&) const = default;
};

struct Params {
  double alpha = 10;      // half-width of the default pickup window (min)
  double beta = 5;        // arrival buffer before the earliest TG on board (min)
  double gamma = 30;      // slack of the visiting restriction (min)
  double speed_kmh = 40;  // travel speed for coordinate-derived travel times
  Weights weights;        // the day's own objective
  // docs/PROBLEM.md: the longest ride (minutes on board) any user may have; a
  // user's own max_ride replaces it. Absent: no limit (the paper's default).
  std::optional<double> max_ride;
  // docs/PROBLEM.md "Multi-trip": how many trips one vehicle may make (1: the paper's one trip), and the least
  // minutes at the facility between a vehicle's return and its next departure.
  int max_trips = 1;
  double turnaround = 5;
  bool operator==(const Params&) const = default;
};

}  // namespace nctd
