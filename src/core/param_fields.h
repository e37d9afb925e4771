#pragma once
// One table of a day's parameters and the objective's weights: each field's
// key, member and bound, once (issue 32). Validation (here), the instance
// file's "params" (io/instance_json.cpp), the "weights" a plan records and a
// service request gives (io/weights_json.h), --weights (parse_weights) and
// their help all read it, so a new weight is a member in core/params.h and a
// row below. Defaults are the members' initialisers (Params{}, Weights{}).
#include <optional>
#include <string>
#include <string_view>

#include "core/params.h"

namespace nctd {

enum class Bound {
  Minutes,  // finite, in [0, limits::kMaxMinutes]
  Speed,    // finite, in [limits::kMinSpeedKmh, limits::kMaxSpeedKmh]
  Weight,   // finite, in [0, limits::kMaxWeight]
};

// Throws InputError(path, ...) unless v lies within the bound.
void require_within(double v, Bound bound, const std::string& path);

// The day's numbers other than weights (params.<key>).
struct ParamField {
  std::string_view key;
  double Params::*member;
  Bound bound;
};
inline constexpr ParamField kParamFields[] = {
    {"alpha", &Params::alpha, Bound::Minutes},
    {"beta", &Params::beta, Bound::Minutes},
    {"gamma", &Params::gamma, Bound::Minutes},
    {"speed_kmh", &Params::speed_kmh, Bound::Speed},
};

// The weights: `name` in --weights and in a "weights" object, `param_key` in
// the instance file's params. A weight that is not always written is left out
// of files while 0 (0: the paper's objective, which files then read as before).
struct WeightField {
  std::string_view name;
  std::string_view param_key;
  double Weights::*member;
  bool always_written;
  std::string_view meaning;
};
inline constexpr WeightField kWeightFields[] = {
    {"travel", "w_travel", &Weights::travel, true, "w_t, on a route's travel minutes"},
    {"stay", "w_stay", &Weights::stay, true, "w_s, on a route's stay minutes (waiting and tasks)"},
    {"mean", "w_mean", &Weights::mean, true, "on MeanOT, the mean route cost over the fleet"},
    {"max", "w_max", &Weights::max, true, "on MaxOT, the largest route cost"},
    {"deviation", "w_dev", &Weights::deviation, false, "on minutes between a pickup and its request"},
    {"vehicle", "vehicle_cost", &Weights::vehicle, false, "a cost per used vehicle"},
};

// The aggregate is the one weight that is a name: key "objective" both in
// params and in weights, "mean-max" (the paper's) or "total"; written only when total.
inline constexpr std::string_view kAggregateKey = "objective";
std::string_view aggregate_name(Aggregate a);
std::optional<Aggregate> aggregate_named(std::string_view name);

// The table's row for a member, and the keys of params / weights objects in order.
const WeightField& weight_field(double Weights::*member);
std::string weight_names();  // "travel, stay, mean, max, deviation, vehicle, objective"

// Throws InputError("weights.<name>", ...) for a weight out of its bound.
void validate_weights(const Weights& w);
// Throws InputError("params.<key>", ...) for a field out of its bound.
void validate_params(const Params& p);

}  // namespace nctd
