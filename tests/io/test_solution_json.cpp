// The solution file (SPEC §7): minimal and full forms, id errors with paths,
// the round trip, and the worked example's OT through the JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/solution_json.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

using nlohmann::json;

std::string data(const std::string& name) { return std::string(NCTD_TEST_DATA) + "/" + name; }

// The InputError's message, or "" when j is accepted.
std::string rejection(const json& j, const Instance& inst) {
  try {
    parse_solution(j, inst);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

json minimal(const std::string& routes) {
  return json::parse(R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": )" + routes + "}");
}

TEST(SolutionJson, WorkedExampleOtThroughFiles) {
  Instance inst = load_instance(data("worked_example.json"));
  Solution sol = parse_solution(
      minimal(R"([{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}])"), inst);
  Evaluation ev = evaluate(inst, sol);
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.ot, 31.9333, 1e-3);
  EXPECT_NEAR(ev.max_ot, 20.0, 1e-9);

  // The full form written for it carries the SPEC §3 schedule.
  json full = solution_to_json(inst, sol, ev);
  EXPECT_EQ(full["routes"][0]["vehicle"], "v1");
  EXPECT_EQ(full["routes"][0]["pickups"], json::parse("[474, 480]"));  // a 07:54, b 08:00
  EXPECT_EQ(full["routes"][0]["return"], json(491));                   // 08:11
  EXPECT_EQ(full["routes"][1]["pickups"], json::parse("[495, 510]"));  // c 08:15, d 08:30
  EXPECT_EQ(full["routes"][0]["rides"], json::parse("[17, 11]"));      // back 08:11
  EXPECT_EQ(full["routes"][1]["rides"], json::parse("[26, 11]"));      // back 08:41
  EXPECT_EQ(full["routes"][1]["stay"], json(11));
  // The same times as clocks, for people (issue 34); a plan carrying them reads back.
  EXPECT_EQ(full["routes"][0]["clock"]["pickups"], json::parse(R"(["07:54", "08:00"])"));
  EXPECT_EQ(full["routes"][0]["clock"]["return"], "08:11");
  EXPECT_EQ(full["routes"][1]["clock"]["pickups"], json::parse(R"(["08:15", "08:30"])"));
  EXPECT_EQ(parse_solution(full, inst).routes[0].users, sol.routes[0].users);
  EXPECT_NEAR(full["routes"][1]["ot"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(full["objective"]["ot"].get<double>(), 31.9333, 1e-3);
  EXPECT_NEAR(full["objective"]["weighted"].get<double>(), 31.9333, 1e-3);
  EXPECT_EQ(full["feasible"], true);
  EXPECT_TRUE(full["violations"].empty());
  EXPECT_TRUE(full["seed"].is_null());
  EXPECT_FALSE(full.contains("status"));
  EXPECT_FALSE(full.contains("stats"));
}

TEST(SolutionJson, LoadsFromFile) {
  Instance inst = load_instance(data("worked_example.json"));
  Solution sol = load_solution(data("worked_example_solution.json"), inst);
  ASSERT_EQ(sol.routes.size(), 3u);
  EXPECT_EQ(sol.routes[2].vehicle, 2);
  EXPECT_TRUE(sol.routes[2].users.empty());
  EXPECT_NEAR(evaluate(inst, sol).ot, 31.9333, 1e-3);
}

TEST(SolutionJson, FullFormRoundTrip) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    Instance inst = io::build_instance(testing::random_instance_spec(seed));
    Rng rng(seed);
    Solution sol = testing::random_solution(inst, rng);
    if (seed % 2) sol.routes.push_back({kNoVehicle, {}});  // a vehicle-less route
    sol.method = "random";
    if (seed % 3) sol.seed = seed * 1'000'003ULL;
    sol.runtime_ms = 12.5 * static_cast<double>(seed);
    if (seed % 4 == 0) {
      sol.status = Status::Feasible;
      sol.stats = {{"gap", 0.125}, {"nodes", 42}};
    }
    const Evaluation ev = evaluate(inst, sol);
    const json j = solution_to_json(inst, sol, ev);
    const Solution back = parse_solution(parse_json_text(j.dump(2)), inst);
    ASSERT_EQ(back.routes.size(), sol.routes.size());
    for (size_t r = 0; r < sol.routes.size(); ++r) {
      EXPECT_EQ(back.routes[r].vehicle, sol.routes[r].vehicle) << "seed " << seed;
      EXPECT_EQ(back.routes[r].users, sol.routes[r].users) << "seed " << seed;
      EXPECT_EQ(back.routes[r].pickups, ev.routes[r].schedule.pickups) << "seed " << seed;  // read as given
    }
    EXPECT_EQ(back.method, sol.method);
    EXPECT_EQ(back.seed, sol.seed);
    EXPECT_EQ(back.runtime_ms, sol.runtime_ms);
    EXPECT_EQ(back.status, sol.status);
    EXPECT_EQ(back.stats, sol.stats);
    // Re-evaluating what was read gives the same figures.
    const Evaluation again = evaluate(inst, back);
    EXPECT_EQ(again.ot, ev.ot);
    EXPECT_EQ(again.feasible, ev.feasible);
    EXPECT_EQ(j["violations"].size(), ev.violations.size());
  }
}

TEST(SolutionJson, ViolationsAreWrittenWithIds) {
  Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{1, {1, 2}}, {0, {3, 4}}};  // b (wheelchair) on v2, which has none
  const json j = solution_to_json(inst, sol, evaluate(inst, sol));
  EXPECT_EQ(j["feasible"], false);
  bool found = false;
  for (const json& v : j["violations"])
    if (v["kind"] == "capacity_wheelchair") {
      found = true;
      EXPECT_EQ(v["vehicle"], "v2");
      EXPECT_TRUE(v["user"].is_null() || v["user"].is_string());
      EXPECT_TRUE(v["amount"].is_number());
      EXPECT_TRUE(v["detail"].is_string());
    }
  EXPECT_TRUE(found) << j.dump(2);
}

TEST(SolutionJson, NullVehicleIsKNoVehicle) {
  Instance inst = testing::worked_example();
  Solution sol = parse_solution(minimal(R"([{"vehicle": null, "users": ["a", "b", "c", "d"]}])"), inst);
  ASSERT_EQ(sol.routes.size(), 1u);
  EXPECT_EQ(sol.routes[0].vehicle, kNoVehicle);
  EXPECT_EQ(sol.routes[0].users, (std::vector<int>{1, 2, 3, 4}));
  const json j = solution_to_json(inst, sol, evaluate(inst, sol));
  EXPECT_TRUE(j["routes"][0]["vehicle"].is_null());
}

TEST(SolutionJson, DuplicatesArePlanViolationsNotInputErrors) {
  Instance inst = testing::worked_example();
  Solution sol = parse_solution(minimal(R"([{"vehicle": "v1", "users": ["a", "a"]},
                                            {"vehicle": "v1", "users": ["b", "c", "d"]}])"),
                                inst);
  Evaluation ev = evaluate(inst, sol);
  EXPECT_FALSE(ev.feasible);
  bool duplicate = false, vehicle_twice = false;
  for (const Violation& v : ev.violations) {
    duplicate = duplicate || v.kind == ViolationKind::Duplicate;
    vehicle_twice = vehicle_twice || v.kind == ViolationKind::VehicleNumber;
  }
  EXPECT_TRUE(duplicate);
  EXPECT_TRUE(vehicle_twice);
}

TEST(SolutionJson, NonFiniteStatsSurviveAsNull) {
  Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{0, {1, 2, 3, 4}}};
  sol.stats = {{"gap", std::numeric_limits<double>::infinity()}, {"nodes", 3}};
  const json j = solution_to_json(inst, sol, evaluate(inst, sol));
  EXPECT_TRUE(j["stats"]["gap"].is_null());
  const Solution back = parse_solution(parse_json_text(j.dump()), inst);
  EXPECT_TRUE(std::isnan(back.stats.at("gap")));
  EXPECT_EQ(back.stats.at("nodes"), 3);
}

TEST(SolutionJson, EmptyRouteReturnIsNull) {
  Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{0, {}}};
  const json j = solution_to_json(inst, sol, evaluate(inst, sol));
  EXPECT_TRUE(j["routes"][0]["return"].is_null());
  EXPECT_TRUE(j["routes"][0]["pickups"].empty());
  EXPECT_EQ(parse_solution(j, inst).routes, sol.routes);  // no times: none given
}

struct BadSolution {
  const char* name;
  const char* json_text;
  const char* expected;
};

const BadSolution kBadSolutions[] = {
    {"unknown_user", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": ["a"]}, {"vehicle": "v2", "users": ["c", "d", "u99"]}]})",
     "routes[1].users[2]: unknown user id \"u99\""},
    {"unknown_vehicle", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "car9", "users": ["a"]}]})",
     "routes[0].vehicle: unknown vehicle id \"car9\""},
    {"other_instance", R"({"format": "nctd-solution/1", "instance": "sakai-sim-20-0001", "routes": []})",
     "instance: the solution is for instance \"sakai-sim-20-0001\", not \"worked-example\""},
    {"instance_missing", R"({"format": "nctd-solution/1", "routes": []})", "instance: required"},
    {"format_wrong", R"({"format": "nctd-instance/1", "instance": "worked-example", "routes": []})",
     "format: expected \"nctd-solution/1\""},
    {"format_missing", R"({"instance": "worked-example", "routes": []})", "format: required"},
    {"routes_missing", R"({"format": "nctd-solution/1", "instance": "worked-example"})", "routes: required"},
    {"routes_not_array", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": {}})",
     "routes: expected an array"},
    {"unknown_key_top", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [], "rutes": 1})",
     "unknown key \"rutes\""},
    {"unknown_key_route", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": ["a"], "car": 1}]})",
     "routes[0]: unknown key \"car\""},
    {"vehicle_missing", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"users": ["a"]}]})",
     "routes[0].vehicle: required"},
    {"vehicle_not_string", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": 1, "users": ["a"]}]})",
     "routes[0].vehicle: expected a string, got number 1"},
    {"users_not_array", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": "a"}]})",
     "routes[0].users: expected an array"},
    {"user_not_string", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": ["a", 2]}]})",
     "routes[0].users[1]: expected a string, got number 2"},
    {"seed_negative", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [], "seed": -1})",
     "seed: expected a non-negative integer or null"},
    {"seed_fraction", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [], "seed": 1.5})",
     "seed: expected a non-negative integer or null"},
    {"stats_not_numbers", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [],
        "stats": {"gap": "small"}})",
     "stats.gap: expected a number"},
    {"runtime_not_number", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [],
        "runtime_ms": "fast"})",
     "runtime_ms: expected a number"},
    {"pickups_count", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": ["a", "b"], "pickups": ["07:54"]}]})",
     "routes[0].pickups: gives 1 times for 2 users"},
    {"pickup_not_time", R"({"format": "nctd-solution/1", "instance": "worked-example", "routes": [
        {"vehicle": "v1", "users": ["a", "b"], "pickups": ["07:54", "soon"]}]})",
     "routes[0].pickups[1]"},
};

class BadSolutionTest : public ::testing::TestWithParam<BadSolution> {};

TEST_P(BadSolutionTest, RejectedWithPath) {
  const std::string msg = rejection(json::parse(GetParam().json_text), testing::worked_example());
  EXPECT_NE(msg.find(GetParam().expected), std::string::npos) << "message: \"" << msg << "\"";
}

INSTANTIATE_TEST_SUITE_P(Cases, BadSolutionTest, ::testing::ValuesIn(kBadSolutions),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SolutionJson, LoadErrorNamesTheFile) {
  Instance inst = load_instance(data("latlng_small.json"));
  try {
    load_solution(data("worked_example_solution.json"), inst);  // for another instance
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "instance");
    EXPECT_NE(std::string(e.what()).find("worked_example_solution.json"), std::string::npos) << e.what();
  }
}

TEST(SolutionJson, MismatchedEvaluationIsAnInternalError) {
  Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{0, {1}}};
  EXPECT_THROW(solution_to_json(inst, sol, Evaluation{}), InternalError);
}

}  // namespace
}  // namespace nctd::io
