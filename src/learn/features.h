#pragma once
// The policy's inputs (SPEC §4, paper sec. 4.1 and 5.2), computed by one
// function that training and inference share.
//
// Per node i (row 0 the facility, then the users in instance order):
//   x, y   east-west and north-south distance from the day's minimum corner
//          (smallest latitude and longitude over the facility and users),
//          divided by the larger extent d_max; for lat/lng days Karney's
//          geodesic on WGS84 (io::point_distance_km), as the paper; for x/y
//          days the planar differences. All 0 when every point coincides.
//   wheel  1 for a wheelchair user
//   TS, TG requested pickup and arrive_by, as (t - day start) / horizon, the
//          horizon being day end - day start (Instance::day_start/day_end:
//          the earliest window opening and the latest arrive_by)
//   task   task minutes / horizon
// The facility's wheel, TS, TG and task are 0 (the paper gives it a
// location only). The incompatibility rows inc_i (paper: N-dimensional
// binary vectors) are a separate (N+1) x (N+1) matrix, row and column 0 (the
// facility) zero, so that a model can embed them at its own width.
// Days given by travel_minutes only have no coordinates: refused.
#include <vector>

#include "core/instance.h"
#include "learn/decode_state.h"

namespace nctd::learn {

// Names the feature definition below (what each column is and how it is
// scaled). A model file records the one it was trained with; a model made
// with another is refused, as its inputs would mean something else.
inline constexpr const char* kFeaturesVersion = "nctd-features/1";

struct Features {
  static constexpr int kPerNode = 6;  // x, y, wheel, TS, TG, task
  int num_nodes = 0;                  // N + 1
  std::vector<float> node;            // num_nodes x kPerNode, row-major
  std::vector<float> incompatible;    // num_nodes x num_nodes, 0/1
  double extent_km = 0;               // d_max
  double day_start = 0, horizon = 1;  // minutes
  float at(int node_index, int feature) const { return node[static_cast<size_t>(node_index) * kPerNode + feature]; }
  // A time of the day on the features' scale.
  double scaled_time(double minutes) const { return (minutes - day_start) / horizon; }
};

Features node_features(const Instance& inst);

// The decoder's state part of the context h_c. The first kPaperSize are the
// paper's: user^W, user^N, curtime (scaled like TS), vc^1, vc^2. The fleet-
// aware rest (issue 33, for days of other fleets and tightness) adds:
//   5 slack: (deadline on board - curtime) / horizon, clipped to [-1, 1]; 1
//     with nobody on board (when the route must turn back)
//   6, 7 the open vehicle's wheelchair / normal seats over the fleet's
//     largest (0 beyond the fleet): what this route can still take
//   8 seats after it: tanh(seats of the vehicles after the open one / users
//     left - 1); -1 when none is left (whether closing now strands anyone)
// A model reads the first PolicyConfig::state_width of them. inc^board is
// DecodeState::incompatible_on_board().
struct DecodeContext {
  static constexpr int kPaperSize = 5;
  static constexpr int kSize = 9;
  float values[kSize] = {};
};
DecodeContext decode_context(const Features& f, const DecodeState& s);

}  // namespace nctd::learn
