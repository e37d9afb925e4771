#pragma once
// The weights as JSON, from the one field table (core/param_fields.h): a
// plan's and a service request's "weights" object by name ({"travel": 0.9,
// ...}), and the instance file's "params" by their keys (w_travel, ...).
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "core/params.h"
#include "io/json_fields.h"

namespace nctd::io {

enum class WeightKeys {
  Names,   // travel, stay, mean, max, deviation, vehicle, objective
  Params,  // w_travel, w_stay, w_mean, w_max, w_dev, vehicle_cost, objective
};

// The keys a weights object may hold, in the table's order.
std::vector<std::string_view> weight_keys(WeightKeys keys);
// Adds w to obj: the weights always written, the others when > 0, the
// aggregate when it is not the paper's (files without them read as before).
void write_weights(const Weights& w, WeightKeys keys, nlohmann::json& obj);
// The weights obj holds, over base; the aggregate's name is checked here, the
// numbers' bounds by validate_weights / validate_params (core/param_fields.h).
Weights read_weights(const ObjectReader& obj, WeightKeys keys, Weights base);

}  // namespace nctd::io
