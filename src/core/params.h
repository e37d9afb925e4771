#pragma once
// Problem parameters of SPEC §1 with the paper's defaults.
#include <optional>

namespace nctd {

// How route costs add up to the plan's (SPEC §8, docs/VRPTW.md): the paper's
// w_mean * MeanOT + w_max * MaxOT, or their plain sum (the VRPTW benchmarks'
// total distance).
enum class Aggregate { MeanMax, Total };

struct Params {
  double alpha = 10;      // half-width of the default pickup window (min)
  double beta = 5;        // arrival buffer before the earliest TG on board (min)
  double gamma = 30;      // slack of the visiting restriction (min)
  double speed_kmh = 40;  // travel speed for coordinate-derived travel times
  double w_travel = 0.9;
  double w_stay = 0.1;
  double w_mean = 1;
  double w_max = 1;
  // SPEC §8: on minutes of deviation from the requested pickups (docs/DEVIATION.md); 0, the paper's objective.
  double w_dev = 0;
  // docs/VRPTW.md: "objective": "total" sums the route costs; vehicle_cost is added to each used vehicle's.
  Aggregate aggregate = Aggregate::MeanMax;
  double vehicle_cost = 0;
  // SPEC §8: the longest ride (minutes on board) any user may have; a user's
  // own max_ride replaces it. Absent: no limit (the paper's default).
  std::optional<double> max_ride;
  bool operator==(const Params&) const = default;
};

}  // namespace nctd
