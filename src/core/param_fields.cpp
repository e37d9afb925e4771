#include "core/param_fields.h"

#include <cmath>
#include <iterator>
#include <sstream>

#include "core/errors.h"
#include "core/limits.h"

namespace nctd {

namespace {

// A member added to Params or Weights without its row below stops the build here: the counts are the table's.
[[maybe_unused]] void every_member_has_a_row() {
  [[maybe_unused]] auto [travel, stay, mean, max, deviation, aggregate, vehicle] = Weights{};
  static_assert(std::size(kWeightFields) + 1 == 7, "a row per number of Weights, and the aggregate");
  [[maybe_unused]] auto [alpha, beta, gamma, speed_kmh, weights, max_ride, max_trips, turnaround] = Params{};
  static_assert(std::size(kParamFields) + 4 == 8,
                "a row per number of Params, besides weights, max_ride and the trips (written only when used)");
}

}  // namespace

void require_within(double v, Bound bound, const std::string& path) {
  std::ostringstream os;  // 1e+50 stays short, as the input wrote it
  os << v;
  const std::string got = os.str();
  switch (bound) {
    case Bound::Minutes:
      if (!std::isfinite(v)) throw InputError(path, "must be a finite number, got " + got);
      if (v < 0) throw InputError(path, "must be >= 0, got " + got);
      if (v > limits::kMaxMinutes) throw InputError(path, limits::above_max_minutes(got));
      return;
    case Bound::Speed:
      if (!std::isfinite(v) || v < limits::kMinSpeedKmh || v > limits::kMaxSpeedKmh)
        throw InputError(path, "must be a speed in " +
                                   limits::range_text(limits::kMinSpeedKmh, limits::kMaxSpeedKmh, "km/h") + ", got " +
                                   got);
      return;
    case Bound::Weight:
      if (!std::isfinite(v) || v < 0 || v > limits::kMaxWeight)
        throw InputError(path,
                         "must be a finite number in " + limits::range_text(0, limits::kMaxWeight) + ", got " + got);
      return;
  }
}

std::string_view aggregate_name(Aggregate a) { return a == Aggregate::Total ? "total" : "mean-max"; }

std::optional<Aggregate> aggregate_named(std::string_view name) {
  if (name == "mean-max") return Aggregate::MeanMax;
  if (name == "total") return Aggregate::Total;
  return std::nullopt;
}

const WeightField& weight_field(double Weights::*member) {
  for (const WeightField& f : kWeightFields)
    if (f.member == member) return f;
  throw InternalError("weight_field: a Weights member without a row in kWeightFields");
}

std::string weight_names() {
  std::string names;
  for (const WeightField& f : kWeightFields) names += std::string(f.name) + ", ";
  return names + std::string(kAggregateKey);
}

void validate_weights(const Weights& w) {
  for (const WeightField& f : kWeightFields)
    require_within(w.*f.member, Bound::Weight, "weights." + std::string(f.name));
}

void validate_params(const Params& p) {
  for (const ParamField& f : kParamFields) require_within(p.*f.member, f.bound, "params." + std::string(f.key));
  for (const WeightField& f : kWeightFields)
    require_within(p.weights.*f.member, Bound::Weight, "params." + std::string(f.param_key));
  if (p.max_ride) require_within(*p.max_ride, Bound::Minutes, "params.max_ride");
  if (p.max_trips < 1 || p.max_trips > limits::kMaxTrips)
    throw InputError("params.max_trips", "must be a whole number of trips in 1.." + std::to_string(limits::kMaxTrips) +
                                             ", got " + std::to_string(p.max_trips));
  require_within(p.turnaround, Bound::Minutes, "params.turnaround");
}

}  // namespace nctd
