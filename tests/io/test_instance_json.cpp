// The instance file (SPEC §7): every broken fixture is rejected with its JSON
// path, the good fixtures load, and spec -> JSON -> spec is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

using nlohmann::json;

std::string data(const std::string& name) { return std::string(NCTD_TEST_DATA) + "/" + name; }

// Broken fixture (tests/data/broken/<file>.json) -> what the message must say:
// the JSON path and the start of the rule.
struct Broken {
  const char* file;
  const char* expected;
};

const Broken kBroken[] = {
    // JSON text
    {"malformed_json", "malformed JSON at line 16, column 17: syntax error"},
    {"truncated", "malformed JSON at line"},
    {"empty_file", "malformed JSON at line 1"},
    {"duplicate_key", "users[1]: duplicate key \"pickup\""},
    {"number_overflow", "users[0].task: number overflow parsing '1e999'"},
    {"not_an_object", "expected a JSON object, got array"},
    // format and top level
    {"format_missing", "format: required (\"nctd-instance/1\")"},
    {"format_wrong", "format: expected \"nctd-instance/1\", got string \"nctd-solution/1\""},
    {"format_not_string", "format: expected \"nctd-instance/1\", got number 1"},
    {"name_missing", "name: required"},
    {"name_not_string", "name: expected a string, got array"},
    {"unknown_key_top", "unknown key \"travel_minute\""},
    {"unknown_key_user", "users[2]: unknown key \"pikcup\""},
    {"unknown_key_vehicle", "vehicles[1]: unknown key \"seats\""},
    {"unknown_key_params", "params: unknown key \"alpah\""},
    {"unknown_key_facility", "facility: unknown key \"z\""},
    {"users_missing", "users: required"},
    {"users_not_array", "users: expected an array, got object"},
    {"users_empty", "users: must list at least one user"},
    {"vehicles_missing", "vehicles: required"},
    {"vehicles_empty", "vehicles: must list at least one vehicle"},
    {"user_not_object", "users[1]: expected an object, got string \"b\""},
    {"vehicle_not_object", "vehicles[0]: expected an object, got number 3"},
    // ids
    {"user_id_missing", "users[0].id: required"},
    {"user_id_not_string", "users[0].id: expected a string, got number 7"},
    {"user_id_empty", "users[1].id: must be a non-empty string"},
    {"duplicate_user_id", "users[2].id: duplicate id \"a\""},
    {"vehicle_id_missing", "vehicles[1].id: required"},
    {"duplicate_vehicle_id", "vehicles[1].id: duplicate id \"v1\""},
    {"user_name_not_string", "users[0].name: expected a string"},
    // incompatible pairs
    {"incompatible_unknown_id", "incompatible[1][1]: unknown user id \"u99\""},
    {"incompatible_self", "incompatible[0]: a user cannot be incompatible with itself"},
    {"incompatible_not_pair", "incompatible[1]: expected a pair of user ids"},
    {"incompatible_not_string", "incompatible[0][0]: expected a string, got number 1"},
    {"incompatible_not_array", "incompatible: expected an array"},
    // numbers
    {"task_negative", "users[1].task: must be >= 0, got -1"},
    {"task_missing", "users[1].task: required"},
    {"task_nan_string", "users[0].task: expected a number, got string \"NaN\""},
    {"task_null", "users[2].task: expected a number, got null"},
    {"pickup_negative", "users[0].pickup: must be >= 0, got -5"},
    {"arrive_by_missing", "users[2].arrive_by: required"},
    {"arrive_by_before_pickup", "users[1].arrive_by: 08:05 is before pickup 08:10"},
    {"travel_negative", "travel_minutes[1][2]: must be >= 0, got -4"},
    {"travel_nan_string", "travel_minutes[0][1]: expected a number, got string \"NaN\""},
    {"param_negative", "params.beta: must be >= 0, got -5"},
    {"param_not_number", "params.alpha: expected a number, got string \"10\""},
    {"param_speed_zero", "params.speed_kmh: must be a speed in [0.001, 10000] km/h, got 0"},
    // numbers within nctd's limits (core/limits.h): finite is not enough
    {"speed_denormal", "params.speed_kmh: must be a speed in [0.001, 10000] km/h, got 9.99989e-321"},
    {"param_time_too_large", "params.gamma: must be at most 1000000 minutes (nctd's limit), got 1e+30"},
    {"param_weight_too_large", "params.w_max: must be a finite number in [0, 1000000], got 1e+300"},
    {"pickup_too_large", "users[0].pickup: must be at most 1000000 minutes (nctd's limit), got 1e+50"},
    {"arrive_by_too_large", "users[2].arrive_by: must be at most 1000000 minutes (nctd's limit), got 1e+07"},
    {"task_too_large", "users[1].task: must be at most 1000000 minutes (nctd's limit), got 2e+06"},
    {"window_too_large", "users[0].window: latest must be at most 1000000 minutes (nctd's limit), got 1e+300"},
    {"travel_too_large", "travel_minutes[2][1]: must be at most 1000000 minutes (nctd's limit), got 1e+300"},
    {"planar_coordinate_huge", "users[3].x: must be a finite number in [-100000, 100000] km, got 1e+308"},
    {"planar_facility_huge", "facility.y: must be a finite number in [-100000, 100000] km, got -1e+308"},
    {"travel_time_too_long",
     "facility -> users[1] (\"b\"): travel time of 8.48528e+09 minutes (141421 km at params.speed_kmh 0.001) "
     "exceeds nctd's limit of 1000000 minutes"},
    {"params_not_object", "params: expected an object, got array"},
    // times
    {"bad_hhmm", "users[2].pickup: \"8:7\" is not HH:MM"},
    {"bad_hhmm_minutes", "users[0].arrive_by: \"08:75\" is not HH:MM"},
    {"bad_hhmm_text", "users[1].pickup: \"eight\" is not HH:MM"},
    {"time_wrong_type", "users[0].pickup: expected a time (minutes or \"HH:MM\"), got boolean"},
    {"pickup_and_window_missing", "users[1].pickup: required (or give a window)"},
    {"window_latest_before_earliest", "users[0].window: latest 07:50 is before earliest 08:10"},
    {"window_not_pair", "users[2].window: expected [earliest, latest], got array of 1"},
    {"window_bad_time", "users[0].window[1]: \"8h10\" is not HH:MM"},
    // integers and booleans
    {"seats_not_integer", "users[0].seats: expected an integer, got number 2.5"},
    {"seats_zero", "users[1].seats: must be an integer in [1, 10000], got 0"},
    {"seats_string", "users[0].seats: expected an integer, got string \"2\""},
    {"seats_too_large", "users[0].seats: integer 10000000000 is out of range"},
    {"vehicle_seats_not_integer", "vehicles[1].wheelchair_seats: expected an integer, got number 1.5"},
    {"vehicle_seats_negative", "vehicles[0].normal_seats: must be an integer in [0, 10000], got -2"},
    {"vehicle_seats_missing", "vehicles[0].normal_seats: required"},
    {"wheelchair_not_bool", "users[0].wheelchair: expected true or false, got number 1"},
    // locations
    {"mixed_coords_user", "users[1]: has x/y but facility has lat/lng"},
    {"mixed_coords_point", "facility: mixes lat/lng with x/y"},
    {"lat_without_lng", "users[2].lng: required together with lat"},
    {"latitude_out_of_range", "users[0].lat: must be a latitude in [-90, 90], got 96.4"},
    {"coordinate_not_number", "users[0].x: expected a number, got string \"1 km\""},
    {"location_missing", "users[1]: missing location"},
    {"facility_missing", "facility: missing location"},
    {"facility_not_object", "facility: expected an object, got array"},
    {"facility_empty", "facility: needs lat/lng or x/y"},
    {"no_locations_no_matrix", "facility: locations are required"},
    // travel matrix
    {"matrix_wrong_rows", "travel_minutes: has 3 rows, expected 4"},
    {"matrix_wrong_columns", "travel_minutes[2]: has 3 columns, expected 4"},
    {"matrix_not_array", "travel_minutes: expected an array, got number 5"},
    {"matrix_row_not_array", "travel_minutes[1]: expected an array, got object"},
};

class BrokenInstance : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenInstance, RejectedWithPathAndRule) {
  const std::string file = data(std::string("broken/") + GetParam().file + ".json");
  try {
    load_instance(file);
    FAIL() << file << " was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(GetParam().expected), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << "the file is not named: " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BrokenInstance, ::testing::ValuesIn(kBroken),
                         [](const auto& info) { return std::string(info.param.file); });

// Every file in broken/ has a row above, so none is left untested.
TEST(BrokenInstance, EveryFixtureIsInTheTable) {
  std::set<std::string> listed, present;
  for (const Broken& b : kBroken) listed.insert(b.file);
  for (const auto& entry : std::filesystem::directory_iterator(data("broken")))
    if (entry.path().extension() == ".json") present.insert(entry.path().stem().string());
  EXPECT_EQ(listed, present);
  EXPECT_EQ(listed.size(), std::size(kBroken)) << "a file is listed twice";
}

TEST(InstanceJson, MissingFileNamesIt) {
  try {
    load_instance(data("no_such_file.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), data("no_such_file.json"));
  }
}

TEST(InstanceJson, WorkedExampleFileIsTheSpecExample) {
  Instance inst = load_instance(data("worked_example.json"));
  EXPECT_EQ(inst.spec(), testing::worked_example_spec());
}

TEST(InstanceJson, LatLngFixture) {
  Instance inst = load_instance(data("latlng_small.json"));
  EXPECT_EQ(inst.coords(), CoordKind::LatLng);
  ASSERT_EQ(inst.num_users(), 4);
  EXPECT_EQ(inst.user(1).name, "Sato");
  EXPECT_DOUBLE_EQ(inst.requested(3), 515);  // a time given in minutes
  EXPECT_DOUBLE_EQ(inst.arrive_by(3), 570);
  EXPECT_DOUBLE_EQ(inst.requested(1), 510);  // "08:30"
  EXPECT_DOUBLE_EQ(inst.task(4), 2.5);
  EXPECT_FALSE(inst.wheelchair(4));  // wheelchair defaults to false
  EXPECT_TRUE(inst.incompatible(1, 3));
  // u01 is 0.0105 deg north (x 110.95 km/deg) and 0.0066 deg east (x 89.66
  // km/deg at 36.39N) of the facility: about 1.307 km, 1.960 min at 40 km/h.
  EXPECT_NEAR(inst.travel(0, 1), 1.960, 0.01);
  EXPECT_DOUBLE_EQ(inst.travel(0, 1), inst.travel(1, 0));
}

TEST(InstanceJson, PlanarFixtureWithWindowsSeatsAndPartialParams) {
  Instance inst = load_instance(data("planar_small.json"));
  EXPECT_EQ(inst.coords(), CoordKind::Planar);
  EXPECT_DOUBLE_EQ(inst.params().beta, 10);
  EXPECT_DOUBLE_EQ(inst.params().speed_kmh, 30);
  EXPECT_DOUBLE_EQ(inst.params().alpha, 10);  // default kept
  EXPECT_DOUBLE_EQ(inst.travel(0, 1), 10);    // 5 km at 30 km/h
  EXPECT_DOUBLE_EQ(inst.earliest(2), 480);
  EXPECT_DOUBLE_EQ(inst.latest(2), 510);
  EXPECT_DOUBLE_EQ(inst.requested(2), 495);  // window midpoint, no pickup
  EXPECT_EQ(inst.seats(2), 2);
  EXPECT_DOUBLE_EQ(inst.requested(3), 500);  // pickup kept, window overrides alpha
  EXPECT_DOUBLE_EQ(inst.earliest(3), 490);
  EXPECT_DOUBLE_EQ(inst.latest(3), 515);
  EXPECT_EQ(inst.seats(1), 1);
}

TEST(InstanceJson, NoTravelMatrixNoLocationsIsFineWithMatrix) {
  // worked_example.json has no facility and no locations at all.
  EXPECT_EQ(load_instance(data("worked_example.json")).coords(), CoordKind::None);
}

TEST(InstanceJson, WholeMinuteTimesAreWrittenAsClock) {
  InstanceSpec s = testing::worked_example_spec();
  s.users[0].pickup = 480.5;          // not a whole minute: stays a number
  s.users[1].window = {{470, 3000}};  // 3000 is past 48h: a number
  json j = instance_to_json(s);
  EXPECT_EQ(j["users"][0]["pickup"], json(480.5));
  EXPECT_EQ(j["users"][0]["arrive_by"], json("09:00"));
  EXPECT_EQ(j["users"][1]["window"], json::parse(R"(["07:50", 3000])"));
  EXPECT_EQ(j["users"][0]["task"], json(2));  // whole numbers as integers
  EXPECT_FALSE(j["users"][0].contains("seats"));
  EXPECT_EQ(parse_instance(j), s);
}

TEST(InstanceJson, WorkedExampleRoundTrip) {
  const InstanceSpec s = testing::worked_example_spec();
  EXPECT_EQ(parse_instance(instance_to_json(s)), s);
  // ... and through the text, as a file would carry it.
  EXPECT_EQ(parse_instance(parse_json_text(instance_to_json(s).dump(2))), s);
}

// Random specs, varied to use every optional field and both coordinate kinds.
InstanceSpec varied_random_spec(uint64_t seed) {
  testing::RandomInstanceOptions opt;
  opt.users = 3 + static_cast<int>(seed % 6);
  InstanceSpec s = testing::random_instance_spec(seed, opt);
  std::mt19937_64 rng(seed * 7919 + 1);
  std::uniform_real_distribution<double> unit(0, 1);
  for (UserSpec& u : s.users) {
    if (unit(rng) < 0.3) u.name = "name of " + u.id;
    if (unit(rng) < 0.3) u.seats = 2;
    if (unit(rng) < 0.3) *u.pickup += unit(rng);  // fractional minutes
    if (unit(rng) < 0.3) u.window = {{*u.pickup - 15, *u.pickup + 5.25}};
    if (u.window && unit(rng) < 0.5) u.pickup.reset();
  }
  if (seed % 3 == 1) {  // lat/lng around Maebashi
    s.coords = CoordKind::LatLng;
    s.facility = Point{36.3895, 139.0634};
    for (UserSpec& u : s.users) u.location = Point{36.3 + unit(rng) * 0.2, 139.0 + unit(rng) * 0.2};
  }
  if (seed % 3 == 2) {  // explicit asymmetric matrix, no locations
    s.coords = CoordKind::None;
    s.facility.reset();
    const size_t n = s.users.size() + 1;
    std::vector<std::vector<double>> m(n, std::vector<double>(n, 0));
    for (size_t r = 0; r < n; ++r)
      for (size_t c = 0; c < n; ++c) m[r][c] = r == c ? 0 : unit(rng) * 20;
    s.travel_minutes = m;
    for (UserSpec& u : s.users) u.location.reset();
  }
  s.params.beta = 5 + std::floor(unit(rng) * 5);
  s.params.weights.travel = unit(rng);
  return s;
}

TEST(InstanceJson, RandomSpecsRoundTripExactly) {
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const InstanceSpec s = varied_random_spec(seed);
    const std::string text = instance_to_json(s).dump();
    EXPECT_EQ(parse_instance(parse_json_text(text)), s) << "seed " << seed << ": " << text;
  }
}

TEST(InstanceJson, RoundTripOfValidSpecsGivesEqualInstances) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const InstanceSpec s = varied_random_spec(seed);
    const Instance a = build_instance(s), b = build_instance(parse_instance(instance_to_json(s)));
    for (int i = 0; i < a.num_nodes(); ++i)
      for (int j = 0; j < a.num_nodes(); ++j) ASSERT_EQ(a.travel(i, j), b.travel(i, j));
  }
}

TEST(InstanceJson, IncompatibleAndParamsAreOptional) {
  json j = instance_to_json(testing::worked_example_spec());
  j.erase("incompatible");
  j.erase("params");
  InstanceSpec s = parse_instance(j);
  EXPECT_TRUE(s.incompatible.empty());
  EXPECT_EQ(s.params, Params{});
}

TEST(InstanceJson, IntegralFloatIsAnInteger) {
  json j = instance_to_json(testing::worked_example_spec());
  j["vehicles"][0]["normal_seats"] = 2.0;
  EXPECT_EQ(parse_instance(j).vehicles[0].normal_seats, 2);
}

TEST(InstanceJson, FormatIsCheckedBeforeUnknownKeys) {
  // A solution file given as an instance says so, not "unknown key routes".
  json j = json::parse(R"({"format": "nctd-solution/1", "instance": "x", "routes": []})");
  try {
    parse_instance(j);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "format");
  }
}

}  // namespace
}  // namespace nctd::io
