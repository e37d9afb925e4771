// The one field table of params and weights (core/param_fields.h): every row drives validation, the instance
// file's params, a "weights" object and --weights alike, so a row added there works everywhere at once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/instance.h"
#include "core/limits.h"
#include "core/objective.h"
#include "core/param_fields.h"
#include "io/instance_json.h"
#include "io/weights_json.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using nlohmann::json;

// The InputError's path, or "" when nothing was thrown.
template <class F>
std::string path_thrown(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.path();
  }
  return "";
}

TEST(ParamFields, EveryParamAndWeightRoundTripsThroughTheInstanceFile) {
  for (const ParamField& f : kParamFields) {
    InstanceSpec s = testing::worked_example_spec();
    s.params.*f.member = f.bound == Bound::Speed ? 33.25 : 7.75;
    EXPECT_EQ(io::parse_instance(io::instance_to_json(s)).params, s.params) << f.key;
  }
  for (const WeightField& f : kWeightFields) {
    InstanceSpec s = testing::worked_example_spec();
    s.params.weights.*f.member = 0.375;
    const json j = io::instance_to_json(s);
    EXPECT_EQ(j["params"][std::string(f.param_key)], 0.375) << f.name;
    EXPECT_EQ(io::parse_instance(j).params, s.params) << f.name;
  }
  InstanceSpec s = testing::worked_example_spec();
  s.params.weights.aggregate = Aggregate::Total;
  const json j = io::instance_to_json(s);
  EXPECT_EQ(j["params"]["objective"], "total");
  EXPECT_EQ(io::parse_instance(j).params, s.params);
}

TEST(ParamFields, WeightsLeftAtZeroAreLeftOutOfFilesAsThePapersObjectiveWasWritten) {
  const json params = io::instance_to_json(testing::worked_example_spec())["params"];
  for (const WeightField& f : kWeightFields)
    EXPECT_EQ(params.contains(std::string(f.param_key)), f.always_written) << f.name;
  EXPECT_FALSE(params.contains("objective"));
  EXPECT_EQ(format_weights(Weights{}), "travel=0.9,stay=0.1,mean=1,max=1");
}

TEST(ParamFields, AFieldOutOfItsBoundIsRefusedNamingItsKeyWhereverItComesFrom) {
  for (const ParamField& f : kParamFields) {
    InstanceSpec s = testing::worked_example_spec();
    s.params.*f.member = -1;
    EXPECT_EQ(path_thrown([&] { validate_spec(s); }), "params." + std::string(f.key));
  }
  for (const WeightField& f : kWeightFields) {
    for (double bad : {-0.5, 2e6, std::numeric_limits<double>::quiet_NaN()}) {
      InstanceSpec s = testing::worked_example_spec();
      s.params.weights.*f.member = bad;
      EXPECT_EQ(path_thrown([&] { validate_spec(s); }), "params." + std::string(f.param_key)) << bad;
      Weights w;
      w.*f.member = bad;
      EXPECT_EQ(path_thrown([&] { Objective{w}; }), "weights." + std::string(f.name)) << bad;
      EXPECT_EQ(path_thrown([&] { parse_weights(std::string(f.name) + "=" + std::to_string(bad), Weights{}); }),
                "--weights")
          << bad;
    }
  }
  // Within the bound, nothing is refused.
  InstanceSpec s = testing::worked_example_spec();
  s.params.weights.vehicle = limits::kMaxWeight;
  EXPECT_EQ(path_thrown([&] { validate_spec(s); }), "");
}

TEST(ParamFields, WeightsParseAndFormatByTheTablesNames) {
  for (const WeightField& f : kWeightFields) {
    const Weights w = parse_weights(std::string(f.name) + "=0.625", Weights{});
    EXPECT_EQ(w.*f.member, 0.625) << f.name;
    EXPECT_EQ(parse_weights(format_weights(w), Weights{}), w) << format_weights(w);
    // A "weights" object (a plan's, a service request's) by the same names.
    json obj = json::object();
    io::write_weights(w, io::WeightKeys::Names, obj);
    EXPECT_EQ(obj[std::string(f.name)], 0.625);
    EXPECT_EQ(io::read_weights(io::ObjectReader(obj, "weights", io::weight_keys(io::WeightKeys::Names)),
                               io::WeightKeys::Names, Weights{}),
              w);
  }
  const Weights total = parse_weights("objective=total,vehicle=100", Weights{});
  EXPECT_EQ(total.aggregate, Aggregate::Total);
  EXPECT_EQ(parse_weights(format_weights(total), Weights{}), total);
  EXPECT_EQ(path_thrown([] { parse_weights("speed=1", Weights{}); }), "--weights");
  EXPECT_EQ(path_thrown([] { parse_weights("travel=1,travel=2", Weights{}); }), "--weights");
  json bad = {{"objective", "median"}};
  EXPECT_EQ(path_thrown([&] {
              io::read_weights(io::ObjectReader(bad, "weights", io::weight_keys(io::WeightKeys::Names)),
                               io::WeightKeys::Names, Weights{});
            }),
            "weights.objective");
}

TEST(ParamFields, TheHelpOfWeightsNamesEveryRow) {
  const std::string names = weight_names();
  for (const WeightField& f : kWeightFields) EXPECT_NE(names.find(f.name), std::string::npos) << f.name;
  EXPECT_NE(names.find("objective"), std::string::npos);
  EXPECT_EQ(&weight_field(&Weights::deviation), &kWeightFields[4]);
  EXPECT_EQ(weight_field(&Weights::vehicle).param_key, "vehicle_cost");
}

}  // namespace
}  // namespace nctd
