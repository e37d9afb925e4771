// nctd export --format vroom|vrplib and import-solution --vroom (io/exchange.h): a day written for VROOM and
// VRPLIB tools holds the same problem (round trips through nctd's own VRPLIB reader; VROOM's fields checked one
// by one), days with rules a format cannot hold are refused by name, and a VROOM solution reads back as the plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/exchange.h"
#include "io/vrptw.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

const std::string kData = std::string(NCTD_TEST_DATA) + "/vrptw/";

Instance solomon_day(const std::string& file, VrptwDistances distances) {
  VrptwRequest r;
  r.path = kData + file;
  r.distances = distances;
  return build_instance(import_vrptw(r));
}

Instance read_back_vrplib(const std::string& text) {
  VrptwRequest r;
  r.format = VrptwFormat::Vrplib;
  return build_instance(import_vrptw_text(text, "exported.vrptw", r));
}

void expect_same_problem(const Instance& a, const Instance& b) {
  ASSERT_EQ(a.num_users(), b.num_users());
  ASSERT_EQ(a.num_vehicles(), b.num_vehicles());
  for (int i = 1; i <= a.num_users(); ++i) {
    EXPECT_EQ(a.user_id(i), b.user_id(i));
    // A window opening raised to the drive from the depot is read back as that drive from the written matrix,
    // which the planar provider computed in its own order of operations: equal to an ulp.
    EXPECT_DOUBLE_EQ(a.earliest(i), b.earliest(i)) << a.user_id(i);
    EXPECT_EQ(a.latest(i), b.latest(i)) << a.user_id(i);
    EXPECT_EQ(a.task(i), b.task(i)) << a.user_id(i);
    EXPECT_EQ(a.seats(i), b.seats(i)) << a.user_id(i);
    EXPECT_EQ(a.arrive_by(i) - a.params().beta, b.arrive_by(i) - b.params().beta) << a.user_id(i);
  }
  for (int k = 0; k < a.num_vehicles(); ++k) EXPECT_EQ(a.normal_seats(k), b.normal_seats(k));
  for (int i = 0; i <= a.num_users(); ++i)
    for (int j = 0; j <= a.num_users(); ++j)
      if (i != j) {
        ASSERT_EQ(a.travel(i, j), b.travel(i, j)) << i << " -> " << j;  // written exactly
      }
}

TEST(ExportVrplib, SolomonDaysRoundTripThroughVrplibExactly) {
  for (VrptwDistances d : {VrptwDistances::Exact, VrptwDistances::Dimacs})
    for (const char* file : {"C101.txt", "R101.txt"}) {
      const Instance day = solomon_day(file, d);
      EXPECT_TRUE(export_limits(day, ExchangeFormat::Vrplib).empty()) << file;
      const std::string text = vrplib_text(day);
      EXPECT_NE(text.find("EDGE_WEIGHT_TYPE : EXPLICIT"), std::string::npos);
      const Instance back = read_back_vrplib(text);
      expect_same_problem(day, back);
      // The same plan scores the same.
      Solution plan;
      plan.routes = {{0, {5, 3}}};
      EXPECT_EQ(evaluate(day, plan).objective, evaluate(back, plan).objective) << file;
    }
}

TEST(ExportVrplib, RefusesWhatItCannotHoldByNameAndWritesItWhenLossy) {
  const Instance day = testing::worked_example();  // a wheelchair user, a mixed fleet
  try {
    vrplib_text(day);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const char* part : {"wheelchair users", "mixed fleet", "--lossy"})
      EXPECT_NE(what.find(part), std::string::npos) << what;
  }
  const std::string text = vrplib_text(day, /*lossy=*/true);
  const Instance back = read_back_vrplib(text);
  EXPECT_EQ(back.num_users(), day.num_users());
  EXPECT_EQ(back.travel(1, 2), day.travel(1, 2));
  EXPECT_EQ(back.earliest(2), day.earliest(2));
}

TEST(ExportVrplib, TheReaderRefusesBrokenExplicitMatrices) {
  const std::string good = vrplib_text(solomon_day("C101.txt", VrptwDistances::Dimacs));
  auto error_of = [](const std::string& text) {
    try {
      read_back_vrplib(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const size_t row = good.find("EDGE_WEIGHT_SECTION\n") + 20;
  const size_t row_end = good.find('\n', row);
  EXPECT_NE(error_of(good.substr(0, row) + good.substr(row_end + 1)).find("EDGE_WEIGHT_SECTION has"),
            std::string::npos);
  std::string negative = good;
  negative.replace(row, 1, "-");
  EXPECT_NE(error_of(negative).find("edge weight"), std::string::npos) << error_of(negative);
  std::string format = good;
  format.replace(format.find("FULL_MATRIX"), 11, "LOWER_ROW");
  EXPECT_NE(error_of(format).find("EDGE_WEIGHT_FORMAT LOWER_ROW is not supported"), std::string::npos);
  std::string dimension = good;
  dimension.replace(dimension.find("DIMENSION : 101"), 15, "DIMENSION : 102");
  EXPECT_NE(error_of(dimension).find("DIMENSION"), std::string::npos) << error_of(dimension);
  VrptwRequest r;
  r.format = VrptwFormat::Vrplib;
  r.distances = VrptwDistances::Dimacs;
  EXPECT_THROW(import_vrptw_text(good, "x", r), InputError);  // the file's matrix is the distance
}

TEST(ExportVroom, EveryJobVehicleAndDurationIsTheDaysInSeconds) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.incompatible = {{"a", "c"}};
  const Instance day = build_instance(spec);
  const std::vector<std::string> limits = export_limits(day, ExchangeFormat::Vroom);
  ASSERT_FALSE(limits.empty());
  EXPECT_EQ(limits.front(), "incompatible pairs (1)");
  try {
    vroom_input_json(day);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("incompatible pairs (1)"), std::string::npos) << e.what();
  }
  const nlohmann::json j = nlohmann::json::parse(vroom_input_json(day, /*lossy=*/true));
  ASSERT_EQ(j["jobs"].size(), static_cast<size_t>(day.num_users()));
  ASSERT_EQ(j["vehicles"].size(), static_cast<size_t>(day.num_vehicles()));
  for (int i = 1; i <= day.num_users(); ++i) {
    const nlohmann::json& job = j["jobs"][i - 1];
    EXPECT_EQ(job["id"], i);
    EXPECT_EQ(job["description"], day.user_id(i));
    EXPECT_EQ(job["location_index"], i);
    EXPECT_EQ(job["service"], std::llround(day.task(i) * 60));
    EXPECT_EQ(job["time_windows"][0][0], std::llround(day.earliest(i) * 60));
    EXPECT_EQ(job["time_windows"][0][1], std::llround(day.latest(i) * 60));
    const int seats = day.seats(i);
    EXPECT_EQ(job["pickup"], day.wheelchair(i) ? nlohmann::json({0, seats}) : nlohmann::json({seats, 0}));
  }
  for (int k = 0; k < day.num_vehicles(); ++k) {
    const nlohmann::json& v = j["vehicles"][k];
    EXPECT_EQ(v["id"], k + 1);
    EXPECT_EQ(v["capacity"], nlohmann::json({day.normal_seats(k), day.wheelchair_seats(k)}));
    EXPECT_EQ(v["start_index"], 0);
    EXPECT_EQ(v["end_index"], 0);
    EXPECT_EQ(v["time_window"][1], std::llround((day.arrive_by(1) - day.params().beta) * 60));
  }
  const nlohmann::json& m = j["matrices"]["car"]["durations"];
  for (int a = 0; a <= day.num_users(); ++a)
    for (int b = 0; b <= day.num_users(); ++b) {
      EXPECT_EQ(m[a][b], a == b ? 0 : std::llround(day.travel(a, b) * 60));
    }
}

// Times that are not whole seconds are rounded so that VROOM's plans keep nctd's rules: travel, tasks and
// openings up, closings down; with different arrive_by (--lossy) the facility closes at the earliest.
TEST(ExportVroom, RoundsTheSafeWayAndClosesAtTheEarliestArrival) {
  InstanceSpec spec = testing::worked_example_spec();
  (*spec.travel_minutes)[1][2] = 4.0001;        // 240.006 s: 241
  spec.users[0].window = {480.0001, 489.9999};  // 28800.006 s .. 29399.994 s
  spec.users[0].task = 2.5;                     // 150 s exactly
  spec.users[3].arrive_by = 530;
  const Instance day = build_instance(spec);
  const std::vector<std::string> limits = export_limits(day, ExchangeFormat::Vroom);
  EXPECT_NE(std::find(limits.begin(), limits.end(), "different arrive_by times (only one facility closing time)"),
            limits.end());
  const nlohmann::json j = nlohmann::json::parse(vroom_input_json(day, /*lossy=*/true));
  EXPECT_EQ(j["matrices"]["car"]["durations"][1][2], 241);
  EXPECT_EQ(j["matrices"]["car"]["durations"][2][1], 240);
  EXPECT_EQ(j["jobs"][0]["time_windows"][0][0], 28801);
  EXPECT_EQ(j["jobs"][0]["time_windows"][0][1], 29399);
  EXPECT_EQ(j["jobs"][0]["service"], 150);
  EXPECT_EQ(j["vehicles"][0]["time_window"][1], (530 - 5) * 60);  // the earliest arrive_by, less beta
  EXPECT_FALSE(export_notes(day, ExchangeFormat::Vroom).empty());
  const std::vector<std::string> vrplib = export_notes(day, ExchangeFormat::Vrplib);
  ASSERT_EQ(vrplib.size(), 2u);  // fractional and asymmetric
}

TEST(ExportVroom, ADropoffDayIsRefusedEvenWhenLossy) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.direction = Direction::Dropoff;
  for (UserSpec& u : spec.users) {
    u.depart_after = 600;
    u.pickup = 660;
    u.arrive_by = 0;
  }
  const Instance day = build_instance(spec);
  for (bool lossy : {false, true}) {
    EXPECT_THROW(vroom_input_json(day, lossy), InputError);
    EXPECT_THROW(vrplib_text(day, lossy), InputError);
  }
}

TEST(ExportVroom, ASolomonDayHasNothingLeftOut) {
  const Instance day = solomon_day("C101.txt", VrptwDistances::Dimacs);
  EXPECT_TRUE(export_limits(day, ExchangeFormat::Vroom).empty());
  const nlohmann::json j = nlohmann::json::parse(vroom_input_json(day));
  EXPECT_EQ(j["jobs"].size(), 100u);
  // DIMACS distances are tenths of a minute: whole seconds hold them exactly.
  EXPECT_EQ(j["matrices"]["car"]["durations"][0][5], 151 * 6);  // 15.1 min
}

// VROOM's output for the plan, as VROOM writes it.
std::string vroom_output(const Solution& plan, int unassigned_job = 0) {
  nlohmann::json routes = nlohmann::json::array();
  for (const Route& r : plan.routes) {
    nlohmann::json steps = nlohmann::json::array({{{"type", "start"}, {"location_index", 0}}});
    for (int u : r.users) steps.push_back({{"type", "job"}, {"id", u}, {"job", u}, {"location_index", u}});
    steps.push_back({{"type", "end"}, {"location_index", 0}});
    routes.push_back({{"vehicle", r.vehicle + 1}, {"cost", 100}, {"steps", steps}});
  }
  nlohmann::json out = {{"code", 0}, {"summary", {{"cost", 1234}}}, {"routes", routes}};
  out["unassigned"] = nlohmann::json::array();
  if (unassigned_job) out["unassigned"].push_back({{"id", unassigned_job}});
  return out.dump();
}

TEST(ImportVroomSolution, AVroomOutputReadsBackAsThePlan) {
  const Instance day = testing::worked_example();
  Solution plan;
  plan.routes = {{0, {2, 1}}, {2, {3, 4}}};
  const VroomSolution back = parse_vroom_solution(vroom_output(plan), "vroom.json", day);
  EXPECT_EQ(back.plan.routes, plan.routes);
  EXPECT_EQ(back.cost, 1234);
  EXPECT_EQ(back.plan.method, "vroom-import");
  // An unassigned job is left out of the plan, and the evaluator says so.
  Solution partial;
  partial.routes = {{0, {2, 1}}, {2, {3}}};
  const VroomSolution p = parse_vroom_solution(vroom_output(partial, 4), "vroom.json", day);
  EXPECT_EQ(p.unassigned, 1);
  EXPECT_FALSE(evaluate(day, p.plan).feasible);
}

TEST(ImportVroomSolution, RefusesUnknownJobsAndVehiclesAndRepeats) {
  const Instance day = testing::worked_example();
  auto error_of = [&](const Solution& plan) {
    try {
      parse_vroom_solution(vroom_output(plan), "vroom.json", day);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Solution s;
  s.routes = {{0, {2, 9}}};
  EXPECT_NE(error_of(s).find("routes[0].steps[2].id: no job 9"), std::string::npos) << error_of(s);
  s.routes = {{0, {2, 1}}, {1, {1}}};
  EXPECT_NE(error_of(s).find("served twice"), std::string::npos) << error_of(s);
  s.routes = {{0, {2}}, {0, {1}}};
  EXPECT_NE(error_of(s).find("two routes"), std::string::npos) << error_of(s);
  s.routes = {{7, {2}}};
  EXPECT_NE(error_of(s).find("no vehicle 8"), std::string::npos) << error_of(s);
  // VROOM's own error output has no routes: its message is passed on.
  try {
    parse_vroom_solution(R"({"code": 2, "error": "Invalid vehicles."})", "v.json", day);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("VROOM reported an error (code 2): \"Invalid vehicles.\""), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_vroom_solution(R"({"routes": [{"vehicle": 1, "steps": [{"type": 3}]}]})", "v", day),
               InputError);  // not an internal error
  EXPECT_THROW(parse_vroom_solution("{\"jobs\": []}", "v", day), InputError);
  EXPECT_THROW(parse_vroom_solution("not json", "v", day), InputError);
}

}  // namespace
}  // namespace nctd::io
