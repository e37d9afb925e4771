#include "io/weights_json.h"

#include <string>

#include "core/errors.h"
#include "core/param_fields.h"

namespace nctd::io {

namespace {

std::string_view key_of(const WeightField& f, WeightKeys keys) {
  return keys == WeightKeys::Names ? f.name : f.param_key;
}

}  // namespace

std::vector<std::string_view> weight_keys(WeightKeys keys) {
  std::vector<std::string_view> out;
  for (const WeightField& f : kWeightFields) out.push_back(key_of(f, keys));
  out.push_back(kAggregateKey);
  return out;
}

void write_weights(const Weights& w, WeightKeys keys, nlohmann::json& obj) {
  for (const WeightField& f : kWeightFields)
    if (f.always_written || w.*f.member > 0) obj[std::string(key_of(f, keys))] = number_value(w.*f.member);
  if (w.aggregate != Aggregate::MeanMax) obj[std::string(kAggregateKey)] = std::string(aggregate_name(w.aggregate));
}

Weights read_weights(const ObjectReader& obj, WeightKeys keys, Weights base) {
  for (const WeightField& f : kWeightFields)
    if (const nlohmann::json* v = obj.find(key_of(f, keys)))
      base.*f.member = read_number(*v, obj.path_of(key_of(f, keys)));
  if (const nlohmann::json* v = obj.find(kAggregateKey)) {  // docs/VRPTW.md
    const std::string path = obj.path_of(kAggregateKey), name = read_string(*v, path);
    const std::optional<Aggregate> a = aggregate_named(name);
    if (!a) throw InputError(path, "must be \"mean-max\" (the paper's) or \"total\", got \"" + name + "\"");
    base.aggregate = *a;
  }
  return base;
}

}  // namespace nctd::io
