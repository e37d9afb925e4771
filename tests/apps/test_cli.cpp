// End-to-end tests of the nctd binary: exit codes, messages, files written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>
#include <vector>

#include "support/cli_run.h"
#include "support/temp_dir.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using nctd::testing::CliRun;
using nctd::testing::run_command;

CliRun run(const std::string& args) { return run_command(std::string(NCTD_BINARY) + " " + args); }

// run() with environment assignments in front and a bound on the time, so a
// command that hangs (reading a FIFO) fails the test (exit 124) instead of
// stalling it.
CliRun run_bounded(const std::string& args, const std::string& env = "") {
  return nctd::testing::run_nctd(args, 20, env);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = std::make_unique<nctd::testing::TempDir>(std::string("cli-") +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
    dir_ = tmp_->path;
  }
  void TearDown() override { tmp_.reset(); }
  std::string write(const std::string& name, const std::string& text) { return tmp_->write(name, text); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string worked_example() {
    return write("day.json", R"({"format": "nctd-instance/1", "name": "worked-example",
      "users": [
        {"id": "a", "pickup": "08:00", "arrive_by": "09:00", "task": 2, "wheelchair": false},
        {"id": "b", "pickup": "08:10", "arrive_by": "09:00", "task": 3, "wheelchair": true},
        {"id": "c", "pickup": "08:05", "arrive_by": "09:00", "task": 2, "wheelchair": false},
        {"id": "d", "pickup": "08:40", "arrive_by": "09:00", "task": 1, "wheelchair": false}],
      "vehicles": [{"id": "v1", "wheelchair_seats": 1, "normal_seats": 2},
                   {"id": "v2", "wheelchair_seats": 0, "normal_seats": 3},
                   {"id": "v3", "wheelchair_seats": 0, "normal_seats": 2}],
      "travel_minutes": [[0,5,8,6,10],[5,0,4,9,12],[8,4,0,7,6],[6,9,7,0,5],[10,12,6,5,0]]})");
  }
  std::unique_ptr<nctd::testing::TempDir> tmp_;
  fs::path dir_;
};

TEST_F(Cli, EvaluateFeasiblePlanExitsZeroAndWritesFullSolution) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}]})");
  CliRun r = run("evaluate " + day + " " + plan + " -o " + path("scored.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("07:54"), std::string::npos) << r.out;  // a's pickup
  EXPECT_NE(r.out.find("OT 31.933"), std::string::npos) << r.out;
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("scored.json")));
  EXPECT_NEAR(j["objective"]["ot"].get<double>(), 31.9333333, 1e-6);
  EXPECT_TRUE(j["feasible"].get<bool>());
}

TEST_F(Cli, EvaluateInfeasiblePlanExitsOneAndNamesTheViolation) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v2", "users": ["a", "b"]}, {"vehicle": "v1", "users": ["c", "d"]}]})");
  CliRun r = run("evaluate " + day + " " + plan);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("capacity_wheelchair"), std::string::npos) << r.out;
}

TEST_F(Cli, BadInputExitsTwoNamesThePathAndWritesNothing) {
  const std::string day = write("bad.json", R"({"format": "nctd-instance/1", "name": "x",
      "facility": {"x": 0, "y": 0},
      "users": [{"id": "u1", "x": 1, "y": 1, "pickup": "8:7", "arrive_by": "09:00", "task": 1, "wheelchair": false}],
      "vehicles": [{"id": "v", "wheelchair_seats": 0, "normal_seats": 1}]})");
  CliRun r = run("solve " + day + " -o " + path("out.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("users[0].pickup"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.json")));
  r = run("evaluate " + path("missing.json") + " " + path("also-missing.json"));
  EXPECT_EQ(r.code, 2) << r.out;
}

// Without --method the default runs (hgs), named in the plan; an empty
// --method is refused rather than taken for the default; a fallback to
// search that then refuses an option says why search ran.
TEST_F(Cli, TheDefaultMethodIsNamedAndAnEmptyMethodIsRefused) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --time-limit 0.2 -q -o " + path("plan.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(nctd::testing::read_file(path("plan.json")))["method"], "hgs");
  r = run("solve " + day + " --method '' -o " + path("empty.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--method"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("empty.json")));
  r = run("solve " + day + " --allow-unassigned --threads 2 --time-limit 0.2 -o " + path("partial.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--allow-unassigned"), std::string::npos) << r.out;  // why search ran
}

TEST_F(Cli, SolveInsertionPrintsScheduleAndWritesPlan) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --method insertion -o " + path("plan.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("[wheelchair]"), std::string::npos) << r.out;
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["method"], "insertion");
  // The written plan re-evaluates to the same objective.
  CliRun again = run("evaluate " + day + " " + path("plan.json") + " -o " + path("re.json"));
  EXPECT_EQ(again.code, 0) << again.out;
  auto k = nlohmann::json::parse(nctd::testing::read_file(path("re.json")));
  EXPECT_NEAR(j["objective"]["ot"].get<double>(), k["objective"]["ot"].get<double>(), 1e-9);
}

// docs/PROBLEM.md "Multi-trip" on the bundled example: one vehicle, four users, three seats. check counts routes,
// not vehicles; solve (search, the default there) prints and writes each trip; a method without trips is refused.
TEST_F(Cli, ASecondTripDayIsCheckedSolvedAndWrittenTripByTrip) {
  const std::string day = std::string(NCTD_SOURCE_DIR) + "/examples/second-trip.json";
  const CliRun check = run("check " + day);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("routes needed: at least 2 of 2 (1 vehicles x 2 trips;"), std::string::npos) << check.out;
  const CliRun solved = run("solve " + day + " --max-iterations 300 -o " + path("plan.json"));
  ASSERT_EQ(solved.code, 0) << solved.out;
  EXPECT_NE(solved.out.find("v1 trip 2 (1W+2N)"), std::string::npos) << solved.out;
  EXPECT_NE(solved.out.find("(vehicles used 1/1)"), std::string::npos) << solved.out;
  const auto j = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  ASSERT_EQ(j["routes"].size(), 2u);
  EXPECT_EQ(j["routes"][0]["trip"], 1);
  EXPECT_EQ(j["routes"][1]["trip"], 2);
  EXPECT_EQ(j["method"], "search");
  const CliRun again = run("evaluate " + day + " " + path("plan.json"));
  EXPECT_EQ(again.code, 0) << again.out;
  const CliRun hgs = run("solve " + day + " --method hgs -o " + path("hgs.json"));
  EXPECT_EQ(hgs.code, 2) << hgs.out;
  EXPECT_NE(hgs.out.find("params.max_trips: --method hgs plans one trip per vehicle"), std::string::npos) << hgs.out;
  EXPECT_FALSE(fs::exists(path("hgs.json")));
  const CliRun vroom = run("export " + day + " --format vroom -o " + path("v.json"));
  EXPECT_EQ(vroom.code, 2) << vroom.out;
  EXPECT_NE(vroom.out.find("second trips (params.max_trips 2)"), std::string::npos) << vroom.out;
  const CliRun sheet = run("report " + day + " " + path("plan.json") + " -o " + path("page.html"));
  EXPECT_EQ(sheet.code, 0) << sheet.out;
  EXPECT_NE(nctd::testing::read_file(path("page.html")).find("trip 2 must leave by"), std::string::npos);
}

TEST_F(Cli, EvolutionaryMethodsWriteTheirFrontAsJsonOrCsvAndEveryPlanEvaluates) {
  const std::string day = worked_example();
  for (const std::string method : {"nsga2 --generations 30", "moead --evaluations 2000"}) {
    const std::string args = "solve " + day + " --method " + method + " --population 20 --runs 2 --seed 3 ";
    CliRun r = run(args + "--front " + path("front.json") + " -o " + path("plan.json"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("iteration"), std::string::npos) << r.out;  // progress on stderr
    const nlohmann::json front = nlohmann::json::parse(nctd::testing::read_file(path("front.json")));
    EXPECT_EQ(front["format"], "nctd-front/1");
    ASSERT_GE(front["plans"].size(), 1u);
    const double reported = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")))["objective"]["ot"];
    double best = 1e300, last_mean = -1;
    for (const nlohmann::json& plan : front["plans"]) {  // each one a feasible solution file, MeanOT increasing
      std::ofstream(path("entry.json")) << plan.dump();
      EXPECT_EQ(run("evaluate " + day + " " + path("entry.json")).code, 0) << plan.dump();
      EXPECT_GT(plan["objective"]["mean_ot"].get<double>(), last_mean);
      last_mean = plan["objective"]["mean_ot"];
      best = std::min(best, plan["objective"]["ot"].get<double>());
    }
    EXPECT_NEAR(best, reported, 1e-9);  // the reported plan is the front's best by the objective
    // CSV for any other name; the same front for the same seed.
    ASSERT_EQ(run(args + "-q --front " + path("front.csv")).code, 0);
    const std::string csv = nctd::testing::read_file(path("front.csv"));
    EXPECT_EQ(csv.rfind("mean_ot,max_ot,objective,plan\n", 0), 0u) << csv;
    EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), front["plans"].size() + 1) << csv;
    ASSERT_EQ(run(args + "-q --front " + path("again.json")).code, 0);
    EXPECT_EQ(nctd::testing::read_file(path("again.json")), nctd::testing::read_file(path("front.json")));
    // Best of the runs: --runs 2 --seed 3 reports the better of seeds 3 and 4 alone.
    double single = 1e300;
    for (const char* seed : {"3", "4"}) {
      CliRun one = run("solve " + day + " --method " + method + " --population 20 --seed " + seed + " -q -o " +
                       path("one.json"));
      if (one.code != 0) continue;
      single = std::min(
          single, nlohmann::json::parse(nctd::testing::read_file(path("one.json")))["objective"]["ot"].get<double>());
    }
    EXPECT_NEAR(reported, single, 1e-9);
  }
}

TEST_F(Cli, AnEvolutionaryMethodWithoutAFeasiblePlanExitsFourWithAnEmptyFront) {
  // One two-seat vehicle for three users: no plan exists.
  const std::string day = write("tight.json", R"({"format": "nctd-instance/1", "name": "tight",
      "users": [
        {"id": "a", "pickup": "08:00", "arrive_by": "09:00", "task": 2, "wheelchair": false},
        {"id": "c", "pickup": "08:05", "arrive_by": "09:00", "task": 2, "wheelchair": false},
        {"id": "d", "pickup": "08:40", "arrive_by": "09:00", "task": 1, "wheelchair": false}],
      "vehicles": [{"id": "v3", "wheelchair_seats": 0, "normal_seats": 2}],
      "travel_minutes": [[0,5,6,10],[5,0,9,12],[6,9,0,5],[10,12,5,0]]})");
  CliRun r = run("solve " + day + " --method nsga2 --generations 10 --population 10 --front " + path("f.csv") + " -o " +
                 path("plan.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("no feasible plan"), std::string::npos) << r.out;
  EXPECT_EQ(nctd::testing::read_file(path("f.csv")), "mean_ot,max_ot,objective,plan\n");
  EXPECT_FALSE(fs::exists(path("plan.json")));
}

TEST_F(Cli, ExactProvesADayAndKeepsStdoutForTheJson) {
  // maebashi-sim N = 30 seed 4: a day whose set-partitioning LP made Clp's automatic method print to stdout.
  ASSERT_EQ(run("generate --family maebashi-sim -n 30 --seed 4 -o " + path("day.json")).code, 0);
  const CliRun r = run_command("{ " + std::string(NCTD_BINARY) + " solve " + path("day.json") +
                               " --method exact --search-time 0.3 --time-limit 120 -o - 2>/dev/null; }");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(r.out);  // nothing but the JSON
  EXPECT_EQ(plan["status"], "optimal");
  EXPECT_NEAR(plan["stats"]["gap"].get<double>(), 0, 1e-9);
  EXPECT_NEAR(plan["stats"]["best_bound"].get<double>(), plan["objective"]["weighted"].get<double>(), 1e-6);
}

TEST_F(Cli, UnknownMethodIsAnInputError) {
  CliRun r = run("solve " + worked_example() + " --method nope");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--method"), std::string::npos) << r.out;
}

TEST_F(Cli, OptionsOfAnotherMethodAreRejected) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --method search --threads 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--threads: applies to --method hgs or milp"), std::string::npos) << r.out;
  EXPECT_EQ(run("solve " + day + " --method insertion -t 5").code, 2);
  EXPECT_EQ(run("generate --family maebashi-sim --side-km 5 -o " + path("x.json")).code, 2);
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(Cli, MilpExportsTheModelAndReportsAnUnwritablePathAsInputError) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --method milp -t 20 --no-progress --export " + path("m.mps") + " --export-lp " +
                 path("m.lp") + " -o " + path("plan.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("OT 31.933"), std::string::npos) << r.out;
  EXPECT_NE(nctd::testing::read_file(path("m.mps")).find("ROWS"), std::string::npos);
  EXPECT_TRUE(fs::exists(path("m.lp")));
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  EXPECT_EQ(j["status"], "optimal");
  r = run("solve " + day + " --method milp -t 5 --export /nonexistent-dir/m.mps");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent-dir/m.mps"), std::string::npos) << r.out;
}

TEST_F(Cli, CheckExplainsUnservableUsers) {
  const std::string day = write("day.json", R"({"format": "nctd-instance/1", "name": "x",
      "facility": {"x": 0, "y": 0},
      "users": [{"id": "u1", "x": 1, "y": 1, "pickup": "08:00", "arrive_by": "09:00", "task": 1, "wheelchair": true},
                {"id": "far", "x": 60, "y": 0, "pickup": "08:00", "arrive_by": "08:30", "task": 1, "wheelchair": false}],
      "vehicles": [{"id": "v", "wheelchair_seats": 0, "normal_seats": 3}]})");
  CliRun r = run("check " + day);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("u1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("far"), std::string::npos) << r.out;
  EXPECT_EQ(run("check " + worked_example()).code, 0);
}

TEST_F(Cli, GenerateIsDeterministicAndSolvable) {
  ASSERT_EQ(run("generate --family maebashi-sim -n 20 --seed 5 -o " + path("a.json")).code, 0);
  ASSERT_EQ(run("generate --family maebashi-sim -n 20 --seed 5 -o " + path("b.json")).code, 0);
  EXPECT_EQ(nctd::testing::read_file(path("a.json")), nctd::testing::read_file(path("b.json")));
  CliRun r = run("generate --family sakai-sim -n 30 --seed 1 --count 3 --dir " + path("set"));
  EXPECT_EQ(r.code, 0) << r.out;
  int files = 0;
  for (const auto& e : fs::directory_iterator(path("set"))) {
    ++files;
    EXPECT_EQ(run("solve " + e.path().string() + " --method insertion -q").code, 0);
  }
  EXPECT_EQ(files, 3);
  EXPECT_EQ(run("generate --family nope -o " + path("c.json")).code, 2);
}

TEST_F(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"generate", "check", "evaluate", "solve"}) {
    CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
    if (std::string(sub) != "generate") {
      EXPECT_NE(r.out.find("--travel-table"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("--detour"), std::string::npos) << r.out;
    }
  }
}

// --travel-table and --detour, on every command that loads a day.
TEST_F(Cli, TravelTableReplacesTheDaysTimes) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}]})");
  const std::string osrm = std::string(NCTD_SOURCE_DIR) + "/examples/worked-example.osrm-table.json";
  CliRun r = run("evaluate " + day + " " + plan + " --travel-table " + osrm);  // the SPEC times, in seconds
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("OT 31.933"), std::string::npos) << r.out;
  const std::string csv = std::string(NCTD_TEST_DATA) + "/worked_example_travel.csv";  // slower, asymmetric roads
  r = run("evaluate " + day + " " + plan + " --travel-table " + csv + " -o " + path("road.json"));
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("road.json")));
  EXPECT_EQ(j["routes"][0]["travel"].get<double>(), 6 + 5 + 10) << r.out;  // facility -> a -> b -> facility
  EXPECT_EQ(run("solve " + day + " --method insertion -q --travel-table " + csv).code, 0);
  EXPECT_EQ(run("check " + day + " --travel-table " + osrm).code, 0);
}

TEST_F(Cli, BadTravelOptionsExitTwoNamingTheOption) {
  const std::string day = worked_example();
  const std::string csv = std::string(NCTD_TEST_DATA) + "/worked_example_travel.csv";
  for (const char* bad : {"0.5", "abc", "nan", "inf", "1.2x"}) {
    CliRun r = run("check " + day + " --detour " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--detour"), std::string::npos) << r.out;
  }
  CliRun r = run("solve " + day + " --travel-table " + path("missing.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--travel-table"), std::string::npos) << r.out;
  r = run("evaluate " + day + " " + path("p.json") + " --travel-table " + csv + " --detour 1.2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--travel-table excludes --detour"), std::string::npos) << r.out;
  r = run("check " + day + " --detour 1.2");  // the day's own matrix holds road times already
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("detour: applies to travel times computed from locations"), std::string::npos) << r.out;
  const std::string small = write("small.csv", "0,1\n1,0\n");
  r = run("solve " + day + " --travel-table " + small + " -o " + path("out.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(small + ": CSV travel table is 2 x 2; this day needs 5 x 5"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.json")));
}

TEST_F(Cli, DetourScalesCrowFliesTimes) {
  const std::string day = write("flat.json", R"({"format": "nctd-instance/1", "name": "flat",
      "facility": {"x": 0, "y": 0},
      "users": [{"id": "u1", "x": 3, "y": 4, "pickup": "08:00", "arrive_by": "09:00", "task": 0, "wheelchair": false}],
      "vehicles": [{"id": "v", "wheelchair_seats": 0, "normal_seats": 1}]})");
  ASSERT_EQ(run("solve " + day + " --method insertion -q --detour 1.5 -o " + path("plan.json")).code, 0);
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  EXPECT_EQ(j["routes"][0]["travel"].get<double>(), 2 * 7.5 * 1.5);  // 5 km each way at 40 km/h, times 1.5
}

}  // namespace

namespace {

// SIGINT to a running `nctd solve` (as Ctrl-C sends it): the run stops
// promptly, writes the best plan found so far marked interrupted, exits 5.
TEST_F(Cli, InterruptedSolveWritesTheBestPlanSoFar) {
  const std::string day = std::string(NCTD_SOURCE_DIR) + "/tests/data/golden/uniform-50-0005.json";
  const std::string out = path("plan.json");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(NCTD_BINARY, NCTD_BINARY, "solve", day.c_str(), "--time-limit", "120", "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_LT(after, 2.0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5);
  const nlohmann::json plan = nlohmann::json::parse(nctd::testing::read_file(out));
  EXPECT_EQ(plan["status"], "interrupted");
  EXPECT_EQ(plan["feasible"], true);
}

TEST_F(Cli, WeightsOptionRescoresWithoutChangingTheDay) {
  const std::string day = worked_example();
  const CliRun r =
      run("solve " + day + " --method milp --weights travel=1,stay=0,mean=0,max=1 -q -o " + path("p.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(nctd::testing::read_file(path("p.json")));
  EXPECT_EQ(plan["objective"]["weights"]["travel"], 1.0);
  EXPECT_EQ(plan["objective"]["weights"]["max"], 1.0);
  EXPECT_EQ(plan["objective"]["weights"]["mean"], 0.0);
  EXPECT_EQ(run("solve " + day + " --weights speed=2").code, 2);
  // evaluate scores the same plan with other weights: travel only, max only.
  const CliRun e =
      run("evaluate " + day + " " + path("p.json") + " --weights travel=1,stay=0,mean=0,max=1 -q -o " + path("e.json"));
  ASSERT_EQ(e.code, 0) << e.out;
  const nlohmann::json scored = nlohmann::json::parse(nctd::testing::read_file(path("e.json")));
  EXPECT_DOUBLE_EQ(scored["objective"]["weighted"].get<double>(), plan["objective"]["weighted"].get<double>());
  EXPECT_EQ(run("evaluate " + day + " " + path("p.json") + " --weights max=-1").code, 2);
  EXPECT_EQ(run("solve " + day + " --time-limit nan").code, 2);
  EXPECT_EQ(run("solve " + day + " --seed -1").code, 2);
  EXPECT_EQ(run("solve " + day + " --max-iterations -5").code, 2);
}

}  // namespace

// Issue 8: reliability of input and output. Every refusal exits 2, names the
// field, option or file, and writes nothing.
namespace {

bool mentions(const CliRun& r, const std::string& text) { return r.out.find(text) != std::string::npos; }

std::string broken(const std::string& name) { return std::string(NCTD_TEST_DATA) + "/broken/" + name + ".json"; }

TEST_F(Cli, NumbersOutsideTheLimitsAreRefusedNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"planar_coordinate_huge", "users[3].x: must be a finite number in [-100000, 100000] km"},
      {"speed_denormal", "params.speed_kmh: must be a speed in [0.001, 10000] km/h"},
      {"pickup_too_large", "users[0].pickup: must be at most 1000000 minutes"},
      {"travel_time_too_long", "facility -> users[1] (\"b\"): travel time of"},
  };
  for (const auto& [file, message] : cases) {
    for (const std::string& command : {"check " + broken(file), "solve " + broken(file) + " -o " + path("plan.json")}) {
      const CliRun r = run(command);
      EXPECT_EQ(r.code, 2) << command << "\n" << r.out;
      EXPECT_TRUE(mentions(r, message)) << r.out;
      EXPECT_FALSE(mentions(r, "2562047788015215")) << "an infinite time was printed: " << r.out;
    }
    EXPECT_FALSE(fs::exists(path("plan.json")));
  }
  EXPECT_EQ(run("solve " + worked_example() + " --weights max=2e6").code, 2);
}

// Found by the issue 8 review, each once accepted.
TEST_F(Cli, GenerateChecksItsSeedAndFleetLikeSolveDoes) {
  const std::pair<std::string, std::string> cases[] = {
      {"--seed -1", "--seed: expected an integer in [0, 18446744073709551615]"},
      {"--seed 18446744073709551616", "--seed: expected an integer"},
      {"--seed 18446744073709551615 --count 2 --dir " + path("set"), "--seed: seed + count - 1 passes 2^64-1"},
      {"-n 10 --vehicles 0", "--vehicles: must be in [1, 10]"},
      {"-n 10 --vehicles 11", "--vehicles: must be in [1, 10]"},
  };
  for (const auto& [args, message] : cases) {
    const std::string out = args.find("--dir") == std::string::npos ? " -o " + path("g.json") : "";
    const CliRun r = run("generate " + args + out);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_TRUE(mentions(r, message)) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(path("g.json")));
  EXPECT_EQ(run("generate --seed 18446744073709551615 -o " + path("g.json")).code, 0);
}

// A directory where nothing can be created (/proc, even for root, whom
// access() tells yes) is refused before the work, not after it.
TEST_F(Cli, AnOutputDirectoryThatCreatesNothingIsRefusedBeforeTheSolve) {
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = run("solve " + worked_example() + " --time-limit 30 -o /proc/nctd-test-plan.json");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, "is not writable")) << r.out;
  EXPECT_LT(seconds, 20.0);  // not after the 30 s solve
}

// Errors of CLI11's own checks read like every other input error (the issue 8
// review found them without the prefix); --help still exits 0.
TEST_F(Cli, ParserErrorsHaveTheOneErrorForm) {
  for (const std::string& args : {"solve " + worked_example() + " --detour 0.5", std::string("generate --vehicles abc"),
                                  std::string("solve"), std::string("")}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("nctd: error: ", 0), 0u) << args << "\n" << r.out;
  }
  EXPECT_EQ(run("solve --help").code, 0);
}

TEST_F(Cli, InputsThatAreNotRegularFilesAreRefusedAtOnce) {
  const std::string day = worked_example();
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  for (const std::string& input : {std::string("/dev/zero"), path("fifo"), dir_.string()}) {  // blocking: exit 124
    CliRun r = run_bounded("check " + input);
    EXPECT_EQ(r.code, 2) << input << ": " << r.out;
    EXPECT_TRUE(mentions(r, input + ": cannot read: is a")) << r.out;
    EXPECT_TRUE(mentions(r, "nctd reads regular files only")) << r.out;
    r = run_bounded("evaluate " + day + " " + input);
    EXPECT_EQ(r.code, 2) << input << ": " << r.out;
    r = run_bounded("solve " + day + " --method insertion --travel-table " + input);
    EXPECT_EQ(r.code, 2) << input << ": " << r.out;
  }
}

TEST_F(Cli, InputsAreCappedInSizeAndTheCapIsAnEnvironmentVariable) {
  const std::string day = worked_example();
  CliRun r = run_bounded("check " + day, "NCTD_MAX_INPUT_BYTES=100");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, day + ": cannot read: the file has")) << r.out;
  EXPECT_TRUE(mentions(r, "NCTD_MAX_INPUT_BYTES")) << r.out;
  EXPECT_EQ(run_bounded("check " + day, "NCTD_MAX_INPUT_BYTES=100000").code, 0);
  r = run_bounded("check " + day, "NCTD_MAX_INPUT_BYTES=lots");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, "NCTD_MAX_INPUT_BYTES: must be a positive whole number of bytes")) << r.out;
}

TEST_F(Cli, AnEmptyOutputNameIsRefusedByEveryCommand) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}]})");
  for (const std::string& command : {"solve " + day + " --method insertion -o ''",
                                     "evaluate " + day + " " + plan + " -o ''", std::string("generate -n 5 -o ''")}) {
    const CliRun r = run(command);
    EXPECT_EQ(r.code, 2) << command << "\n" << r.out;
    EXPECT_TRUE(mentions(r, "-o: expected a file name, got an empty string")) << r.out;
  }
  CliRun r = run("solve " + day + " --method insertion --output=''");  // CLI11 reads this as a missing value
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, "--output")) << r.out;
  r = run("solve " + day + " --method milp --export ''");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, "--export: expected a file path, got an empty string")) << r.out;
}

TEST_F(Cli, AnInputIsNeverOverwritten) {
  const std::string day = worked_example();
  const std::string original = nctd::testing::read_file(day);
  ASSERT_EQ(run("solve " + day + " --method insertion -q -o " + path("plan.json")).code, 0);
  const std::string plan = nctd::testing::read_file(path("plan.json"));
  fs::create_symlink("day.json", path("link.json"));
  const std::string cd = "cd " + dir_.string() + " && ";
  for (const std::string& command :
       {std::string(NCTD_BINARY) + " solve " + day + " -o " + day,
        std::string(NCTD_BINARY) + " solve " + day + " -o " + path("link.json"),
        cd + NCTD_BINARY + " solve day.json --method insertion -o ./day.json",
        cd + NCTD_BINARY + " solve ../" + dir_.filename().string() + "/day.json --method insertion -o day.json",
        cd + NCTD_BINARY + " evaluate day.json plan.json -o plan.json",
        cd + NCTD_BINARY + " solve day.json --warm-start plan.json -o plan.json",
        cd + NCTD_BINARY + " solve day.json --method milp --export day.json"}) {
    const CliRun r = run_command(command);
    EXPECT_EQ(r.code, 2) << command << "\n" << r.out;
    EXPECT_TRUE(mentions(r, "is the same file as the input")) << r.out;
    EXPECT_TRUE(mentions(r, "nctd never overwrites its input")) << r.out;
  }
  EXPECT_EQ(nctd::testing::read_file(day), original);
  EXPECT_EQ(nctd::testing::read_file(path("plan.json")), plan);
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
}

// The targets live in the test's directory (or are /dev/stdout, which no
// rename can replace): were the check broken, the binary would replace a
// machine's /dev/null, as nctd before issue 8 did.
TEST_F(Cli, OutputsThatAreNotRegularFilesAreRefused) {
  const std::string day = worked_example();
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  std::vector<std::pair<std::string, std::string>> targets = {
      {"/dev/stdout", "is a process's open file"},
      {path("fifo"), "is a FIFO"},
      {dir_.string(), "is a directory"},
  };
  if (::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0)  // a private /dev/null (needs root)
    targets.emplace_back(path("null"), "is a character device");
  for (const auto& [target, rule] : targets) {
    for (const std::string& command :
         {"solve " + day + " --method insertion -o " + target, "generate -n 5 -o " + target,
          "solve " + day + " --method milp --export-lp " + target}) {
      const CliRun r = run_bounded(command);
      EXPECT_EQ(r.code, 2) << command << "\n" << r.out;
      EXPECT_TRUE(mentions(r, rule)) << r.out;
    }
  }
  const CliRun r = run("generate -n 5 --count 2 --dir " + path("fifo"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(mentions(r, "--dir: " + path("fifo") + " is a FIFO (named pipe), not a directory")) << r.out;
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  EXPECT_TRUE(!fs::exists(path("null")) || fs::is_character_file(path("null")));
  // Stdout is "-", and only for -o.
  EXPECT_EQ(run("solve " + day + " --method milp --export -").code, 2);
  const CliRun dash = run("generate -n 5 -o -");
  EXPECT_EQ(dash.code, 0);
  EXPECT_TRUE(mentions(dash, "\"format\": \"nctd-instance/1\"")) << dash.out;
}

TEST_F(Cli, ASymlinkOutputIsWrittenThrough) {
  const std::string day = worked_example();
  fs::create_directories(path("plans"));
  fs::create_symlink("plans/today.json", path("latest.json"));  // dangling until the first solve
  fs::create_symlink("plans/model.lp", path("model.lp"));
  for (int round = 0; round < 2; ++round) {  // creates, then replaces, the file behind each link
    const CliRun r =
        run("solve " + day + " --method milp -q -o " + path("latest.json") + " --export-lp " + path("model.lp"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::is_symlink(path("latest.json")));
    EXPECT_TRUE(fs::is_symlink(path("model.lp")));
    EXPECT_EQ(nlohmann::json::parse(nctd::testing::read_file(path("plans/today.json")))["format"], "nctd-solution/1");
    EXPECT_NE(nctd::testing::read_file(path("plans/model.lp")).find("Minimize"), std::string::npos);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(path("plans")), fs::directory_iterator()), 2)
      << "a temporary file was left behind";
}

// The search runs its whole --time-limit; were -o checked only at the end,
// this would take 30 s. The MILP cases would print its "milp: ..." report.
TEST_F(Cli, AnUnusableOutputFailsBeforeTheSolveStarts) {
  const std::string day = worked_example();
  for (const std::string& args : {"--method search --time-limit 30 -o " + path("missing/plan.json"),
                                  "--method milp --export " + path("missing/m.mps"),
                                  "--method milp -o " + path("same.lp") + " --export-lp " + path("same.lp")}) {
    const auto start = std::chrono::steady_clock::now();
    const CliRun r = run("solve " + day + " " + args);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_LT(seconds, 20.0) << "the solve ran before the output was checked";
    EXPECT_FALSE(mentions(r, "search:") || mentions(r, "milp:")) << "the solve started: " << r.out;
  }
  EXPECT_FALSE(fs::exists(path("same.lp")));
}

TEST_F(Cli, GenerateRefusesMoreUsersThanItsLimitNamingN) {
  for (const char* n : {"5001", "0", "20000"}) {
    const CliRun r = run("generate --family uniform -n " + std::string(n) + " -o " + path("x.json"));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(mentions(r, "-n: must be in [1, 5000] users, got " + std::string(n))) << r.out;
  }
  EXPECT_EQ(run("generate --family uniform --side-km 1e6 -o " + path("x.json")).code, 2);
  EXPECT_FALSE(fs::exists(path("x.json")));
}

}  // namespace

// The spreadsheet path (docs/IMPORT.md): the bundled roster imports, solves and evaluates; a broken roster
// exits 2 with every problem listed and writes nothing.
// Headless Chromium (Debian chromium; scripts/install-deps.sh installs it): the page's DOM after its script ran,
// every console message (a script error is one), and a screenshot. Skipped, saying why, where it is absent.
struct Browser {
  std::string dom, console;
  bool screenshot = false;
};
Browser open_in_chromium(const std::string& page, const std::string& work_dir) {
  const std::string chromium = std::getenv("NCTD_CHROMIUM") ? std::getenv("NCTD_CHROMIUM") : "/usr/bin/chromium";
  const std::string flags = " --headless --no-sandbox --disable-gpu --user-data-dir=" + work_dir + "/profile ";
  Browser b;
  const CliRun dom =
      run_command("timeout 60 " + chromium + flags + "--enable-logging=stderr --v=0 --dump-dom file://" + page);
  for (size_t at = 0, end; at < dom.out.size(); at = end + 1) {
    end = dom.out.find('\n', at);
    if (end == std::string::npos) end = dom.out.size();
    const std::string line = dom.out.substr(at, end - at);
    if (line.find(":CONSOLE") != std::string::npos) b.console += line + "\n";
  }
  b.dom = dom.out;
  const std::string shot = work_dir + "/page.png";
  run_command("timeout 60 " + chromium + flags + "--window-size=1200,2400 --screenshot=" + shot + " file://" + page);
  b.screenshot =
      fs::exists(shot) && fs::file_size(shot) > 1000 && nctd::testing::read_file(shot).rfind("\x89PNG", 0) == 0;
  return b;
}

TEST_F(Cli, TheReportPageLoadsInChromiumWithEveryUserAndNoConsoleError) {
  const std::string chromium = std::getenv("NCTD_CHROMIUM") ? std::getenv("NCTD_CHROMIUM") : "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << chromium << " is not installed (scripts/install-deps.sh installs it)";
  // The checker itself: a page that logs an error is caught, so a clean run below means something.
  const std::string bad = write("bad.html",
                                "<!DOCTYPE html><html><body><script>console.error('boom-42');"
                                "document.body.setAttribute('data-ready','1');</script></body></html>");
  const Browser control = open_in_chromium(bad, path(""));
  ASSERT_NE(control.console.find("boom-42"), std::string::npos) << control.dom;

  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  CliRun r = run("import " + ex + "roster.csv --fleet " + ex + "fleet.csv --pairs " + ex + "pairs.csv --facility " +
                 "36.3895,139.0634 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("solve " + path("day.json") + " --max-iterations 200 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("report " + path("day.json") + " " + path("plan.json") + " -o " + path("report.html"));
  ASSERT_EQ(r.code, 0) << r.out;
  const Browser page = open_in_chromium(path("report.html"), path(""));
  EXPECT_EQ(page.console, "") << "console messages of the report page";
  EXPECT_NE(page.dom.find("data-ready=\"1\""), std::string::npos) << "the page's script did not run";
  const std::string day = nctd::testing::read_file(path("day.json"));
  int users = 0;
  for (int i = 1; i <= 20; ++i) {
    const std::string id = (i < 10 ? "u0" : "u") + std::to_string(i);
    ASSERT_NE(day.find("\"" + id + "\""), std::string::npos) << id;
    EXPECT_NE(page.dom.find("class=\"user\" data-user=\"" + id + "\""), std::string::npos) << id;
    ++users;
  }
  EXPECT_EQ(users, 20);
  EXPECT_NE(page.dom.find("Sato Hana"), std::string::npos);
  EXPECT_NE(page.dom.find("gate code 41, small dog"), std::string::npos);
  EXPECT_TRUE(page.screenshot) << "no screenshot";
}

// The printed page (issue 34, driver sheet v2) as headless Chromium prints it: --print-to-pdf, A4 from the
// page's @page rule, no header or footer.
bool print_to_pdf(const std::string& page, const std::string& pdf, const std::string& work_dir) {
  const std::string chromium = std::getenv("NCTD_CHROMIUM") ? std::getenv("NCTD_CHROMIUM") : "/usr/bin/chromium";
  run_command("timeout 60 " + chromium + " --headless --no-sandbox --disable-gpu --user-data-dir=" + work_dir +
              "/profile --no-pdf-header-footer --print-to-pdf=" + pdf + " file://" + page);
  return fs::exists(pdf) && nctd::testing::read_file(pdf).rfind("%PDF-", 0) == 0;
}

// What a PDF as Chromium writes it (Skia: PDF 1.4, no object streams, so every object's dictionary is plain
// text) holds: its page objects ("/Type /Page", not the tree's "/Type /Pages"), and the fonts it embeds
// ("/FontName /AAAAAA+IPAGothic": a subset prefix, then the font's PostScript name).
int pdf_page_count(const std::string& pdf) {
  int pages = 0;
  for (size_t at = pdf.find("/Type /Page"); at != std::string::npos; at = pdf.find("/Type /Page", at + 1))
    pages += at + 11 >= pdf.size() || pdf[at + 11] != 's';
  return pages;
}
std::vector<std::string> pdf_font_names(const std::string& pdf) {
  std::vector<std::string> names;
  for (size_t at = pdf.find("/FontName /"); at != std::string::npos; at = pdf.find("/FontName /", at + 1)) {
    const size_t from = pdf.find('+', at) == at + 17 ? at + 18 : at + 11;  // past "AAAAAA+"
    names.push_back(pdf.substr(from, pdf.find_first_of(" /\n\r>", from) - from));
  }
  return names;
}
// The PostScript names of the installed fonts that cover Japanese (empty: none, or no fontconfig).
std::vector<std::string> japanese_fonts() {
  const CliRun r = run_command("fc-list :lang=ja postscriptname 2>/dev/null");
  std::vector<std::string> names;
  for (size_t at = r.out.find("postscriptname="); at != std::string::npos; at = r.out.find("postscriptname=", at + 1))
    names.push_back(r.out.substr(at + 15, r.out.find('\n', at) - at - 15));
  return names;
}
// The text of one page, where poppler's pdftotext is installed (scripts/install-deps.sh installs it); "" else.
std::string pdf_page_text(const std::string& pdf, int page) {
  if (!fs::exists("/usr/bin/pdftotext")) return "";
  const std::string n = std::to_string(page);
  return run_command("pdftotext -raw -f " + n + " -l " + n + " " + pdf + " -").out;  // -raw: in reading order
}
std::string fmt_pages(size_t n) { return "Pages:           " + std::to_string(n) + "\n"; }  // as pdfinfo says it
// A PNG's width and height (its IHDR chunk, right after the 8-byte signature).
std::pair<int, int> png_size(const std::string& png) {
  if (png.size() < 24 || png.rfind("\x89PNG", 0) != 0) return {0, 0};
  const auto be32 = [&](size_t at) {
    int v = 0;
    for (size_t i = 0; i < 4; ++i) v = v * 256 + static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// A day in Japanese (examples/roster-ja/: names, addresses, phones, drivers) printed: the KPIs on one page, the
// map and the timeline on the next, then exactly one page per vehicle, each its own driver's, with a Japanese
// font embedded; the screenshot is a real page, not a blank one. Skipped without chromium; without a Japanese
// font (fontconfig lists none) the checks that need one are skipped, saying so.
TEST_F(Cli, TheReportPrintsOnePagePerVehicleAfterTheOverviewWithAJapaneseFont) {
  const std::string chromium = std::getenv("NCTD_CHROMIUM") ? std::getenv("NCTD_CHROMIUM") : "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << chromium << " is not installed (scripts/install-deps.sh installs it)";
  // The checkers themselves: three forced pages of Latin text are three pages and embed no Japanese font, and
  // a blank page's screenshot is what the report's must be well above.
  const std::string control = write("control.html",
                                    "<!DOCTYPE html><html><body><p>one</p><p style=\"break-before:page\">two</p>"
                                    "<p style=\"break-before:page\">three</p></body></html>");
  ASSERT_TRUE(print_to_pdf(control, path("control.pdf"), path("")));
  const std::string control_pdf = nctd::testing::read_file(path("control.pdf"));
  ASSERT_EQ(pdf_page_count(control_pdf), 3);
  const std::vector<std::string> ja = japanese_fonts();
  const auto embeds_japanese = [&](const std::string& pdf) {
    for (const std::string& name : pdf_font_names(pdf))
      if (std::find(ja.begin(), ja.end(), name) != ja.end()) return true;
    return false;
  };
  ASSERT_FALSE(embeds_japanese(control_pdf));
  const std::string blank = write("blank.html", "<!DOCTYPE html><html><body></body></html>");
  run_command("timeout 60 " + chromium + " --headless --no-sandbox --disable-gpu --user-data-dir=" + path("") +
              "/profile --window-size=1200,2400 --screenshot=" + path("blank.png") + " file://" + blank);
  const size_t blank_png = fs::exists(path("blank.png")) ? fs::file_size(path("blank.png")) : 0;
  ASSERT_GT(blank_png, 0u);

  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster-ja/";
  CliRun r = run("import " + ex + "roster.csv --fleet " + ex + "fleet.csv --pairs " + ex + "pairs.csv --facility " +
                 "36.3895,139.0634 --date 2026-12-24 -q -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("solve " + path("day.json") + " --max-iterations 200 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("report " + path("day.json") + " " + path("plan.json") + " -o " + path("report.html"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string html = nctd::testing::read_file(path("report.html"));
  std::vector<std::string> vehicles;  // in sheet order
  for (size_t at = html.find("Driver sheet: "); at != std::string::npos; at = html.find("Driver sheet: ", at + 1))
    vehicles.push_back(html.substr(at + 14, html.find("</h2>", at) - at - 14));
  ASSERT_GE(vehicles.size(), 2u) << "the example day has several vehicles";

  ASSERT_TRUE(print_to_pdf(path("report.html"), path("report.pdf"), path("")));
  const std::string pdf = nctd::testing::read_file(path("report.pdf"));
  EXPECT_EQ(pdf_page_count(pdf), 2 + static_cast<int>(vehicles.size())) << "KPIs, map and timeline, the sheets";
  EXPECT_NE(pdf.find("/MediaBox [0 0 594.95996 841.91998]"), std::string::npos) << "not A4";
  if (fs::exists("/usr/bin/pdfinfo")) {  // poppler agrees with the count above
    EXPECT_NE(run_command("pdfinfo " + path("report.pdf")).out.find(fmt_pages(2 + vehicles.size())), std::string::npos);
  }
  const Browser page = open_in_chromium(path("report.html"), path(""));
  EXPECT_EQ(page.console, "") << "console messages of the report page";
  EXPECT_NE(page.dom.find("佐藤 花子"), std::string::npos);
  EXPECT_NE(page.dom.find("前橋市大手町3-4-1"), std::string::npos);
  ASSERT_TRUE(page.screenshot);
  const std::string png = nctd::testing::read_file(path("page.png"));
  EXPECT_EQ(png_size(png), std::make_pair(1200, 2400));
  EXPECT_GT(png.size(), 4 * blank_png) << "the screenshot is nearly blank";
  // Without a Japanese font the page prints its names as boxes: what follows needs one, as the browser needs
  // chromium above.
  if (ja.empty())
    GTEST_SKIP() << "no Japanese font installed (scripts/install-deps.sh installs fonts-ipafont-gothic): the "
                    "sheets' text and the embedded font are not checked";
  if (fs::exists("/usr/bin/pdftotext")) {
    EXPECT_NE(pdf_page_text(path("report.pdf"), 1).find("users served"), std::string::npos);
    const std::string overview = pdf_page_text(path("report.pdf"), 2);
    EXPECT_NE(overview.find("Map"), std::string::npos) << overview;
    EXPECT_NE(overview.find("Timeline"), std::string::npos) << overview;
    for (size_t k = 0; k < vehicles.size(); ++k) {
      const std::string sheet = pdf_page_text(path("report.pdf"), 3 + static_cast<int>(k));
      for (size_t other = 0; other < vehicles.size(); ++other)
        EXPECT_EQ(sheet.find("Driver sheet: " + vehicles[other]) != std::string::npos, other == k)
            << k << ": " << sheet;
      EXPECT_NE(sheet.find("absent"), std::string::npos) << "the boxes' column: " << sheet;
      EXPECT_NE(sheet.find("前橋市"), std::string::npos) << "the addresses, as text: " << sheet;
    }
  } else {
    std::cout << "[   NOTE   ] pdftotext is not installed: the pages' text is not checked\n";
  }
  EXPECT_TRUE(embeds_japanese(pdf)) << "no Japanese font embedded; installed: " << ja.front();
}

// The worked example's c is picked up at 08:15, its window 07:55-08:15: be ready at 08:10 by default, 08:15 with
// --ready-margin 0, 08:05 with 10; a margin that is no number of minutes in [0, 60] is refused, nothing written.
TEST_F(Cli, ReportReadyMarginMovesBeReadyAtAndIsRangeChecked) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}]})");
  const auto ready_of_c = [&](const std::string& option) {
    const CliRun r = run("report " + day + " " + plan + " " + option + " -o " + path("r.html"));
    EXPECT_EQ(r.code, 0) << r.out;
    const std::string page = nctd::testing::read_file(path("r.html"));
    const size_t row = page.find("<tr class=\"user\" data-user=\"c\">");
    const size_t cell = page.find("<td class=\"ready\"><b>", row);
    return row == std::string::npos || cell == std::string::npos ? std::string("(none)") : page.substr(cell + 21, 5);
  };
  EXPECT_EQ(ready_of_c(""), "08:10");
  EXPECT_EQ(ready_of_c("--ready-margin 0"), "08:15");
  EXPECT_EQ(ready_of_c("--ready-margin 10"), "08:05");
  for (const char* bad : {"-1", "61", "nan"}) {
    const CliRun r = run("report " + day + " " + plan + " --ready-margin " + bad + " -o " + path("bad.html"));
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--ready-margin"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(path("bad.html")));
  }
}

TEST_F(Cli, ReportAndExportScoreThePlanAndRefuseWhatTheyCannotWrite) {
  const std::string day = worked_example();
  const std::string plan = write("plan.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]}, {"vehicle": "v2", "users": ["c", "d"]}]})");
  CliRun r = run("export " + day + " " + plan + " --format csv -o " + path("plan.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = nctd::testing::read_file(path("plan.csv"));
  EXPECT_EQ(csv.rfind("vehicle,order,user,name,pickup,", 0), 0u) << csv;
  EXPECT_NE(csv.find("v1,1,a,,07:54,07:50,08:10,08:00,09:00,no,1,17.00,08:11,"), std::string::npos) << csv;
  // The worked example has a travel matrix, no coordinates: no GeoJSON, exit 2, nothing written.
  r = run("export " + day + " " + plan + " --format geojson -o " + path("plan.geojson"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--format"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("plan.geojson")));
  r = run("export " + day + " " + plan + " --format kml -o " + path("plan.kml"));
  EXPECT_EQ(r.code, 2) << r.out;
  // An infeasible plan is still reported (exit 1), with its violations.
  const std::string bad = write("bad.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v2", "users": ["a", "b"]}, {"vehicle": "v1", "users": ["c", "d"]}]})");
  r = run("report " + day + " " + bad + " -o " + path("bad.html"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(nctd::testing::read_file(path("bad.html")).find("INFEASIBLE"), std::string::npos);
  // Never over an input.
  r = run("report " + day + " " + plan + " -o " + plan);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(nctd::testing::read_file(plan).find("\"routes\""), std::string::npos);
}

// The issue's day: one car, three users, an incompatible pair.
TEST_F(Cli, AnInfeasibleDayIsExplainedByCheckAndPartlyPlannedWithAllowUnassigned) {
  const std::string day = write("day.json", R"({"format": "nctd-instance/1", "name": "one-car",
    "users": [{"id": "a", "pickup": "08:00", "arrive_by": "09:00", "task": 2},
              {"id": "b", "pickup": "08:10", "arrive_by": "09:00", "task": 3, "wheelchair": true},
              {"id": "c", "pickup": "08:05", "arrive_by": "09:00", "task": 2}],
    "vehicles": [{"id": "car", "wheelchair_seats": 1, "normal_seats": 3}],
    "incompatible": [["a", "c"]],
    "travel_minutes": [[0,5,8,6],[5,0,4,9],[8,4,0,7],[6,9,7,0]]})");
  CliRun r = run("check " + day);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("conflict_clique"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vehicles needed: at least 2 of 1"), std::string::npos) << r.out;
  r = run("solve " + day + " --max-iterations 100 -o " + path("none.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("--allow-unassigned"), std::string::npos) << r.out;  // says what to do
  EXPECT_FALSE(fs::exists(path("none.json")));
  r = run("solve " + day + " --allow-unassigned --max-iterations 100 -o " + path("partial.json"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("1 user left out"), std::string::npos) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(nctd::testing::read_file(path("partial.json")));
  EXPECT_EQ(plan["status"], "partial");
  ASSERT_EQ(plan["unassigned"].size(), 1u);
  const std::string left = plan["unassigned"][0]["user"];
  EXPECT_TRUE(left == "a" || left == "c") << left;
  EXPECT_NE(plan["unassigned"][0]["reason"].get<std::string>().find("pairwise cannot share a vehicle (a, c)"),
            std::string::npos)
      << plan["unassigned"][0];
  EXPECT_EQ(plan["unassigned"][0]["hints"][0]["kind"], "pair");
  EXPECT_EQ(plan["unassigned"][0]["hints"][1]["kind"], "vehicle");
  // The partial plan reads back: evaluate and report show who is left out (exit 1: not everybody served).
  r = run("evaluate " + day + " " + path("partial.json"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("user " + left + " is in no route"), std::string::npos) << r.out;
  r = run("report " + day + " " + path("partial.json") + " -o " + path("partial.html"));
  EXPECT_EQ(r.code, 1) << r.out;
  const std::string page = nctd::testing::read_file(path("partial.html"));
  EXPECT_NE(page.find("Users not served"), std::string::npos);
  EXPECT_NE(page.find("PARTIAL"), std::string::npos);  // not a red INFEASIBLE: every route keeps its rules
  EXPECT_EQ(page.find("INFEASIBLE"), std::string::npos);
  EXPECT_NE(page.find("pairwise cannot share a vehicle"), std::string::npos);  // the reason, from the plan file
  // --allow-unassigned on a method that cannot give partial plans is refused by name.
  r = run("solve " + day + " --method insertion --allow-unassigned");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--allow-unassigned"), std::string::npos) << r.out;
}

TEST_F(Cli, EvaluateHoldsPromisedPickupTimesFixed) {
  const std::string day = worked_example();
  // c promised 08:10 (the computed schedule has 08:15): the car waits at d, OT 20.5 instead of 20.0.
  const std::string promised = write("promised.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]},
               {"vehicle": "v2", "users": ["c", "d"], "pickups": ["08:10", "08:30"]}]})");
  CliRun r = run("evaluate " + day + " " + promised + " -o " + path("scored.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("08:10  c"), std::string::npos) << r.out;
  const nlohmann::json scored = nlohmann::json::parse(nctd::testing::read_file(path("scored.json")));
  EXPECT_EQ(scored["routes"][1]["pickups"], nlohmann::json::parse("[490, 510]"));
  EXPECT_NEAR(scored["routes"][1]["ot"].get<double>(), 20.5, 1e-9);
  // The written plan reads back to the same figures.
  r = run("evaluate " + day + " " + path("scored.json") + " -o " + path("again.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(nctd::testing::read_file(path("again.json")))["objective"], scored["objective"]);
  // A promise the car cannot keep is a violation (exit 1), never silently moved; --recompute-pickups drops them.
  const std::string broken = write("broken.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v1", "users": ["a", "b"]},
               {"vehicle": "v2", "users": ["c", "d"], "pickups": ["08:15", "08:12"]}]})");
  r = run("evaluate " + day + " " + broken);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("given_time"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot be kept"), std::string::npos) << r.out;
  r = run("evaluate " + day + " " + broken + " --recompute-pickups");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(Cli, SolveWithLockKeepsTheLockedRoutes) {
  const std::string day = worked_example();
  const std::string lock = write("lock.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v2", "users": ["c", "d"], "locked": true}, {"vehicle": "v1", "users": ["b"]}]})");
  CliRun r = run("solve " + day + " --lock " + lock + " --max-iterations 200 -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 locked route kept as given"), std::string::npos) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  EXPECT_EQ(plan["routes"][0]["vehicle"], "v2");
  EXPECT_EQ(plan["routes"][0]["users"], nlohmann::json::parse(R"(["c", "d"])"));
  EXPECT_EQ(plan["routes"][0]["locked"], true);  // still marked, for the next re-plan
  EXPECT_EQ(plan["feasible"], true);
  const std::string none = write("none.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v2", "users": ["c", "d"]}]})");
  r = run("solve " + day + " --lock " + none);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("marks no route"), std::string::npos) << r.out;
  const std::string bad = write("bad.json", R"({"format": "nctd-solution/1", "instance": "worked-example",
    "routes": [{"vehicle": "v2", "users": ["b"], "locked": true}]})");
  r = run("solve " + day + " --lock " + bad);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--lock"), std::string::npos) << r.out;
}

TEST_F(Cli, ImportTheBundledRosterThenSolveIt) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  CliRun r = run("import " + ex + "roster.csv --fleet " + ex + "fleet.csv --pairs " + ex + "pairs.csv --facility " +
                 "36.3895,139.0634 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("20 users, 5 vehicles, 3 incompatible pairs"), std::string::npos) << r.out;
  const std::string day = nctd::testing::read_file(path("day.json"));
  EXPECT_NE(day.find("\"notes\": \"gate code 41, small dog\""), std::string::npos) << day.substr(0, 600);
  EXPECT_NE(day.find("\"name\": \"Sato Hana\""), std::string::npos);
  r = run("solve " + path("day.json") + " --max-iterations 200 -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("u01 Sato Hana"), std::string::npos) << r.out;  // the schedule names the users
  EXPECT_NE(r.out.find("| gate code 41, small dog"), std::string::npos) << r.out;
  r = run("evaluate " + path("day.json") + " " + path("plan.json"));
  EXPECT_EQ(r.code, 0) << r.out;

  const std::string bad = write("bad.csv",
                                "id,lat,lng,pickup,arrive_by,task\nu1,36.4,139.0,08:30,09:30,x\n"
                                "u1,36.4,139.0,8am,09:30,3\n");
  r = run("import " + bad + " --fleet " + ex + "fleet.csv --facility 36.3,139.0 -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* expected :
       {"3 problems", "bad.csv line 2, column task", "bad.csv line 3, column id", "bad.csv line 3, column pickup"})
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << " in " << r.out;
  EXPECT_FALSE(fs::exists(path("bad.json")));
}

// docs/IMPORT.md "Second trips": --max-trips / --turnaround land in the day's params; a bad value is refused
// naming the flag, and nothing is written.
TEST_F(Cli, ImportWritesSecondTripsAndRefusesABadCountByItsFlag) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  const std::string files = ex + "roster.csv --fleet " + ex + "fleet.csv --facility 36.3895,139.0634";
  CliRun r = run("import " + files + " --max-trips 2 --turnaround 7 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto day = nlohmann::json::parse(nctd::testing::read_file(path("day.json")));
  EXPECT_EQ(day["params"]["max_trips"], 2);
  EXPECT_EQ(day["params"]["turnaround"], 7);
  r = run("import " + files + " --max-trips 9 -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--max-trips: must be a whole number of trips in 1..8, got 9"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("bad.json")));
}

// docs/VRPTW.md: a Solomon file imports and solves with the total distance; flags of a roster are refused.
TEST_F(Cli, ImportASolomonFileThenSolveItForDistance) {
  const std::string c101 = std::string(NCTD_TEST_DATA) + "/vrptw/C101.txt";
  CliRun r = run("import --format solomon --distances dimacs " + c101 + " -o " + path("c101.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("100 customers, 10 vehicles of 200 seats, distances as a matrix"), std::string::npos) << r.out;
  r = run("solve " + path("c101.json") + " --max-iterations 100 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string plan = nctd::testing::read_file(path("plan.json"));
  EXPECT_NE(plan.find("\"objective\": \"total\""), std::string::npos) << plan.substr(0, 400);
  r = run("solve " + path("c101.json") + " --method exact");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("params.objective"), std::string::npos) << r.out;
  r = run("import --format solomon " + c101 + " --facility 0,0 -o " + path("x.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--facility is for a roster"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

// The exchange path a researcher takes: nctd's MILP solved by the cbc program and read back; the day written for
// VROOM and VRPLIB, read back; a VROOM solution scored by the evaluator.
TEST_F(Cli, ExportTheMilpSolveItWithCbcAndImportTheSolution) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --method milp -t 20 --no-progress -q --export " + path("m.mps"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run_command("cbc " + path("m.mps") + " solve solu " + path("m.sol"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("import-solution " + day + " --mps " + path("m.mps") + " --sol " + path("m.sol") + " -q -o " +
          path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("CBC solution (Optimal): objective 31.933"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the evaluator's: 31.933"), std::string::npos) << r.out;
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("plan.json")));
  EXPECT_NEAR(j["objective"]["weighted"].get<double>(), 31.9333, 1e-3) << j.dump();
  // Other weights than the model's are refused, naming --weights, and nothing is written.
  r = run("import-solution " + day + " --mps " + path("m.mps") + " --sol " + path("m.sol") + " --weights stay=0.5 -o " +
          path("other.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--weights"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("other.json")));
  r = run("import-solution " + day + " --mps " + path("m.mps") + " -o " + path("other.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--sol"), std::string::npos) << r.out;
}

TEST_F(Cli, ExportADayForVroomAndVrplib) {
  const std::string c101 = std::string(NCTD_TEST_DATA) + "/vrptw/C101.txt";
  CliRun r = run("import --format solomon --distances dimacs " + c101 + " -o " + path("c101.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("export " + path("c101.json") + " --format vrplib -o " + path("c101.vrptw"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("import --format vrplib " + path("c101.vrptw") + " -o " + path("back.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("export " + path("c101.json") + " --format vroom -o " + path("c101-vroom.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(nctd::testing::read_file(path("c101-vroom.json")));
  EXPECT_EQ(j["jobs"].size(), 100u);
  // A VROOM answer with one route (as if VROOM had been given one vehicle): 98 customers in no route.
  const std::string vroom = write("vroom-out.json", R"({"code": 0, "summary": {"cost": 1932},
    "unassigned": [], "routes": [{"vehicle": 1, "steps": [{"type": "start"}, {"type": "job", "id": 5},
    {"type": "job", "id": 3}, {"type": "end"}]}]})");
  r = run("import-solution " + path("c101.json") + " --vroom " + vroom + " -q -o " + path("vplan.json"));
  EXPECT_EQ(r.code, 1) << r.out;  // 98 customers unserved: infeasible, and scored
  EXPECT_NE(r.out.find("VROOM solution: 1 routes"), std::string::npos) << r.out;
  auto p = nlohmann::json::parse(nctd::testing::read_file(path("vplan.json")));
  EXPECT_NEAR(p["routes"][0]["travel"].get<double>(), 32.2, 1e-9) << p["routes"][0].dump();
  // The worked example: a wheelchair user and a mixed fleet do not fit VRPLIB.
  const std::string day = worked_example();
  r = run("export " + day + " --format vrplib -o " + path("w.vrptw"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("wheelchair users"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("w.vrptw")));
  r = run("export " + day + " --format vrplib --lossy -o " + path("w.vrptw"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("left out of the vrplib file: wheelchair users"), std::string::npos) << r.out;
  r = run("export " + day + " " + path("plan.json") + " --format vroom -o " + path("w.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("export " + day + " --format csv -o " + path("w.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("needs a plan file"), std::string::npos) << r.out;
}

TEST_F(Cli, ReplanKeepsTheRoutesUnderWayAndWritesTheNewDayAndPlan) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json";
  CliRun r = run("solve " + ex + " --max-iterations 300 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string add = write("add.json",
                                "{\"id\": \"u21\", \"name\": \"New user\", \"lat\": 36.395, \"lng\": 139.07, "
                                "\"pickup\": \"09:05\", \"arrive_by\": \"09:40\", \"task\": 3}");
  // --cancel or --add without --day-out: refused before anything is read or written.
  r = run("replan " + ex + " " + path("plan.json") + " --now 08:30 --add " + add + " -o " + path("p2.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--day-out"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("p2.json")));
  r = run("replan " + ex + " " + path("plan.json") + " --now 08:30 --add " + add + " --max-iterations 300 --day-out " +
          path("d2.json") + " -o " + path("p2.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added      u21"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("under way kept"), std::string::npos) << r.out;
  const std::string plan = nctd::testing::read_file(path("p2.json"));
  EXPECT_NE(plan.find("\"changes\""), std::string::npos);
  EXPECT_NE(plan.find("\"locked\": true"), std::string::npos);  // 08:30: some vehicles have left
  r = run("evaluate " + path("d2.json") + " " + path("p2.json") + " -q");
  EXPECT_EQ(r.code, 0) << r.out;  // the new plan holds on the new day, its times as written
  r = run("replan " + ex + " " + path("plan.json") + " --now 8h30");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--now"), std::string::npos) << r.out;
}

// Issue 34: road times keyed by id. `nctd matrix` writes a roster-wide table (the day and an extra user),
// --travel-table reads it for the day (ids, any order), and `replan --add` takes the added user's times from it.
TEST_F(Cli, AnIdKeyedRoadTableServesTheDayAndAReplanThatAddsAUser) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json";
  nlohmann::json day = nlohmann::json::parse(nctd::testing::read_file(ex));
  const nlohmann::json added = {{"id", "u21"},       {"lat", 36.395},        {"lng", 139.07},
                                {"pickup", "09:05"}, {"arrive_by", "09:40"}, {"task", 3}};
  nlohmann::json roster = day;
  roster["users"].push_back(added);
  const std::string roster_file = write("roster.json", roster.dump());
  // Times 1.1 x the default's, so that the table is seen to be used (a replan at 07:30: later, this tight day
  // has no room for the added user at these times).
  CliRun r = run("matrix " + roster_file + " --detour 1.1 -o " + path("road.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string table = nctd::testing::read_file(path("road.csv"));
  EXPECT_EQ(table.rfind("from\\to,facility,u01,", 0), 0u) << table.substr(0, 80);
  r = run("solve " + ex + " --travel-table " + path("road.csv") + " --max-iterations 300 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string add = write("add.json", added.dump());
  r = run("replan " + ex + " " + path("plan.json") + " --travel-table " + path("road.csv") + " --now 07:30 --add " +
          add + " --max-iterations 300 --day-out " + path("d2.json") + " -o " + path("p2.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added      u21"), std::string::npos) << r.out;
  r = run("evaluate " + path("d2.json") + " " + path("p2.json") + " --travel-table " + path("road.csv"));
  EXPECT_EQ(r.code, 0) << r.out;  // the new plan holds on the new day with the road times
  const std::string with_table = r.out;
  r = run("evaluate " + path("d2.json") + " " + path("p2.json"));
  EXPECT_NE(r.out, with_table) << "the default times score the plan alike: the table was not used";
  // A table without the added user's row: refused, naming the user.
  r = run("matrix " + ex + " --detour 1.1 -o " + path("road20.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("replan " + ex + " " + path("plan.json") + " --travel-table " + path("road20.csv") + " --now 07:30 --add " +
          add + " --max-iterations 300 --day-out " + path("d3.json") + " -o " + path("p3.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no column for user \"u21\""), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("p3.json")));
  // --osrm needs lat/lng, and an http:// URL.
  r = run("matrix " + std::string(NCTD_SOURCE_DIR) + "/examples/worked-example.json --osrm http://127.0.0.1:1 -o " +
          path("w.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("lat/lng"), std::string::npos) << r.out;
  r = run("matrix " + ex + " --osrm https://example.org -o " + path("w.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("http://host"), std::string::npos) << r.out;
}

TEST_F(Cli, ADropoffDaySolvesAndEvaluatesInDropoffTerms) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/dropoff-example.json";
  CliRun r = run("solve " + ex + " --method milp -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Drop-off plan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("OT 29.800"), std::string::npos) << r.out;  // docs/DROPOFF.md, by hand
  const std::string plan = nctd::testing::read_file(path("plan.json"));
  EXPECT_NE(plan.find("\"dropoffs\""), std::string::npos);
  r = run("evaluate " + ex + " " + path("plan.json") + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  r = run("export " + ex + " " + path("plan.json") + " --format csv -o " + path("s.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(nctd::testing::read_file(path("s.csv")).find("dropoff,window_open"), std::string::npos);
  // --excel: a byte-order mark and CR LF, the same rows.
  r = run("export " + ex + " " + path("plan.json") + " --format csv --excel -o " + path("x.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string plain = nctd::testing::read_file(path("s.csv")), excel = nctd::testing::read_file(path("x.csv"));
  EXPECT_EQ(excel.rfind("\xEF\xBB\xBF", 0), 0u);
  std::string back = excel.substr(3);
  for (size_t at; (at = back.find("\r\n")) != std::string::npos;) back.replace(at, 2, "\n");
  EXPECT_EQ(back, plain);
  r = run("export " + ex + " " + path("plan.json") + " --format geojson --excel -o " + path("x.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("solve " + ex + " --allow-unassigned");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("drop-off"), std::string::npos) << r.out;
}

TEST_F(Cli, ImportAnAfternoonRosterWithRideLimitsAndFixedVehicles) {
  const std::string fleet = write("fleet.csv", "id,wheelchair_seats,normal_seats\nv1,1,2\nv2,0,3\n");
  const std::string roster = write("pm.csv",
                                   "id,x,y,dropoff,depart_after,task,wheelchair,max_ride,vehicle\n"
                                   "a,1,0,14:10,13:50,2,no,30,\n"
                                   "b,2,1,14:40,13:55,3,yes,,v1\n"
                                   "c,0,2,14:05,13:40,2,no,,\n");
  CliRun r =
      run("import " + roster + " --fleet " + fleet + " --facility 0,0 --direction dropoff -o " + path("pm.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string day = nctd::testing::read_file(path("pm.json"));
  EXPECT_NE(day.find("\"direction\": \"dropoff\""), std::string::npos) << day;
  EXPECT_NE(day.find("\"depart_after\""), std::string::npos);
  EXPECT_NE(day.find("\"max_ride\": 30"), std::string::npos);
  EXPECT_NE(day.find("\"vehicle\": \"v1\""), std::string::npos);
  r = run("solve " + path("pm.json") + " --max-iterations 200 -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  // A pick-up column in an afternoon roster, and a vehicle the fleet lacks: both named by line and column.
  const std::string bad = write("bad.csv",
                                "id,x,y,pickup,depart_after,task,vehicle\n"
                                "a,1,0,14:10,13:50,2,v9\n");
  r = run("import " + bad + " --fleet " + fleet + " --facility 0,0 --direction dropoff -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("column pickup"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("line 2, column vehicle"), std::string::npos) << r.out;
}

// Issue 31: bytes that are not UTF-8 in what `nctd import` reads get a named error (exit 2, file and line),
// never an internal error from the JSON writer; CR-only line ends are read as line ends.
TEST_F(Cli, ImportRefusesTextThatIsNotUtf8NamingFileAndLine) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  // "Sato" in Shift-JIS (as Excel in Japan saves "CSV"): 0x8D 0xB2 0x93 0xA1.
  const std::string sjis = write("sjis.csv",
                                 "id,name,lat,lng,pickup,arrive_by,task\nu1,ok,36.4,139.0,08:30,09:30,3\n"
                                 "u2,\x8d\xb2\x93\xa1,36.4,139.0,08:30,09:30,3\n");
  CliRun r = run("import " + sjis + " --fleet " + ex + "fleet.csv --facility 36.3,139.0 -o " + path("day.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sjis.csv: not UTF-8 at line 3, column 4 (byte 0x8D)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Shift-JIS?"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("day.json")));
  const std::string fleet = write("fleet.csv", "id,wheelchair_seats,normal_seats\nv\xff,1,3\n");
  r = run("import " + ex + "roster.csv --fleet " + fleet + " --facility 36.3,139.0 -o " + path("day.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("fleet.csv: not UTF-8 at line 2, column 2 (byte 0xFF)"), std::string::npos) << r.out;
  r = run("import " + ex + "roster.csv --fleet " + ex +
          "fleet.csv --facility 36.3,139.0 --name \"$(printf 'caf\\351')\" -o " + path("day.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--name: \"caf\\xE9\" is not UTF-8"), std::string::npos) << r.out;
  const std::string odd = write("r\xe9sum\xe9.csv", nctd::testing::read_file(ex + "roster.csv"));
  r = run("import '" + odd + "' --fleet " + ex + "fleet.csv --facility 36.3,139.0 -o " + path("day.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("the file's name is not UTF-8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("give --name"), std::string::npos) << r.out;
  const std::string solomon = write("c.txt",
                                    "C\xe9\n\nVEHICLE\nNUMBER     CAPACITY\n  2         200\n\nCUSTOMER\n"
                                    "CUST NO.  XCOORD.   YCOORD.    DEMAND   READY TIME  DUE DATE   SERVICE   TIME\n\n"
                                    "    0      40         50          0          0       1236          0\n"
                                    "    1      45         68         10        912        967         90\n");
  r = run("import --format solomon " + solomon + " -o " + path("day.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("c.txt: not UTF-8 at line 1, column 2 (byte 0xE9)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("day.json")));
}

// Issue 31, item 14: --encoding cp932 reads the Shift-JIS rosters Excel in Japan saves as plain "CSV"
// (tests/data/roster-cp932/, Python's 'cp932' codec); without it such a roster is refused pointing at the option.
TEST_F(Cli, ImportReadsCp932RostersWithEncodingCp932) {
  const std::string dir = std::string(NCTD_TEST_DATA) + "/roster-cp932/";
  const std::string files = dir + "roster.csv --fleet " + dir + "fleet.csv --pairs " + dir + "pairs.csv";
  CliRun r = run("import " + files + " --facility 36.3895,139.0634 --encoding cp932 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 users, 2 vehicles, 1 incompatible pairs"), std::string::npos) << r.out;
  const nlohmann::json day = nlohmann::json::parse(nctd::testing::read_file(path("day.json")));
  EXPECT_EQ(day["users"][2]["name"], "髙橋 結衣");
  EXPECT_EQ(day["vehicles"][0]["id"], "送迎1号");
  r = run("check " + path("day.json"));  // a valid day (its four users need three vehicles: a diagnosis, exit 1)
  EXPECT_NE(r.out.find("valid; 4 users (1 wheelchair), 2 vehicles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("利用者03"), std::string::npos) << r.out;
  r = run("import " + files + " --facility 36.3895,139.0634 -o " + path("day2.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("roster.csv: not UTF-8 at line 2, column 1 (byte 0x97)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--encoding cp932"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("day2.json")));
  r = run("import " + dir + "utf8-roster.csv --fleet " + dir +
          "utf8-fleet.csv --facility 36.3895,139.0634 --encoding cp932 -o " + path("day2.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("utf8-roster.csv: the file is UTF-8 already"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("day2.json")));
  r = run("import --format solomon " + std::string(NCTD_TEST_DATA) + "/vrptw/C101.txt --encoding cp932 -o " +
          path("day2.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--encoding"), std::string::npos) << r.out;
  r = run("import --help");
  EXPECT_NE(r.out.find("--encoding"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cp932"), std::string::npos) << r.out;
}

// Issue 34: a dispatcher's roster (examples/roster-extra/: Japanese yes/no and headers, a days column, an address
// and a phone column, a fleet with drivers) imports for one date; the kept columns are listed (not with -q), reach
// the day file, the CSV export and the driver sheet; --strict refuses them by name.
TEST_F(Cli, ImportKeepsExtraColumnsFiltersByDateAndStrictRefuses) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster-extra/";
  const std::string files = ex + "roster.csv --fleet " + ex + "fleet.csv --facility 36.3895,139.0634";
  CliRun r = run("import " + files + " --date 2026-12-24 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* expected :
       {"import: kept as extra text (not read by nctd; --strict refuses unknown columns): roster.csv: 住所, phone\n",
        "import: --date 2026-12-24 (Thu): 2 of 3 users come that day; 1 left out\n",
        "(2 users, 1 vehicles, 0 incompatible pairs)"})
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << " in " << r.out;
  const nlohmann::json day = nlohmann::json::parse(nctd::testing::read_file(path("day.json")));
  EXPECT_EQ(day["name"], "roster-2026-12-24");
  EXPECT_EQ(day["date"], "2026-12-24");
  ASSERT_EQ(day["users"].size(), 2u);
  EXPECT_EQ(day["users"][0]["id"], "u2");
  EXPECT_EQ(day["users"][0]["extra"], nlohmann::json({{"phone", "090-1111-2222"}}));
  EXPECT_EQ(day["users"][1]["extra"], nlohmann::json({{"住所", "高崎市東町3"}}));
  EXPECT_EQ(day["vehicles"][0]["driver"], "田中 次郎");
  r = run("solve " + path("day.json") + " --method insertion -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("export " + path("day.json") + " " + path("plan.json") + " --format csv -o " + path("plan.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = nctd::testing::read_file(path("plan.csv"));
  EXPECT_NE(csv.find(",facility_arrival,notes,driver,phone,住所\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",田中 次郎,090-1111-2222,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",田中 次郎,,高崎市東町3\n"), std::string::npos) << csv;
  r = run("report " + path("day.json") + " " + path("plan.json") + " -o " + path("report.html"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string page = nctd::testing::read_file(path("report.html"));
  EXPECT_NE(page.find("driver: <b class=\"driver\">田中 次郎</b>"), std::string::npos);
  EXPECT_NE(page.find("<div class=\"extra phone\">phone: 090-1111-2222</div>"), std::string::npos);
  EXPECT_NE(page.find("<div class=\"extra address\">住所: 高崎市東町3</div>"), std::string::npos);

  // Without --date: all three, and the note that --date would filter; -q: nothing but the day.
  r = run("import " + files + " -o " + path("all.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("roster.csv has a days column: every user kept; --date YYYY-MM-DD"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(3 users,"), std::string::npos) << r.out;
  r = run("import " + files + " -q -o " + path("quiet.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(nctd::testing::read_file(path("quiet.json")), nctd::testing::read_file(path("all.json")));

  r = run("import " + files + " --strict -o " + path("strict.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("roster.csv line 1, column 住所: unknown column"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("roster.csv line 1, column phone: unknown column"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("strict.json")));
  r = run("import " + files + " --date 2026-12-32 -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--date: \"2026-12-32\" is not a date"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("bad.json")));
  r = run("import --format solomon " + std::string(NCTD_TEST_DATA) + "/vrptw/C101.txt --date 2026-12-24 -o " +
          path("c.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--date is for a roster"), std::string::npos) << r.out;
  r = run("import --help");
  for (const char* flag : {"--strict", "--date", "days", "はい/いいえ", "driver"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag << " in " << r.out;
}

TEST_F(Cli, ImportReadsCrOnlyLineEnds) {
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  // Excel for Mac's "CSV (Macintosh)": CR alone ends each line.
  std::string roster = nctd::testing::read_file(ex + "roster.csv"), fleet = nctd::testing::read_file(ex + "fleet.csv");
  for (std::string* text : {&roster, &fleet})
    for (char& c : *text)
      if (c == '\n') c = '\r';
  ASSERT_EQ(roster.find('\n'), std::string::npos);
  CliRun r = run("import " + write("mac.csv", roster) + " --fleet " + write("macfleet.csv", fleet) +
                 " --facility 36.3895,139.0634 -o " + path("day.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("20 users, 5 vehicles"), std::string::npos) << r.out;
  // A broken row is still named by its line.
  r = run(
      "import " +
      write("bad.csv", "id,lat,lng,pickup,arrive_by,task\ru1,36.4,139.0,08:30,09:30,3\ru2,36.4,139.0,8am,09:30,3\r") +
      " --fleet " + ex + "fleet.csv --facility 36.3,139.0 -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.csv line 3, column pickup"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << r.out;
}

// Issue 31: cells a spreadsheet would run as formulas are neutralised as OWASP advises (a leading ').
TEST_F(Cli, ExportCsvNeutralisesFormulaCells) {
  const std::string day = write("day.json", R"j({"format": "nctd-instance/1", "name": "inject",
      "users": [
        {"id": "=HYPERLINK(\"http://x\",\"y\")", "name": "+1 555", "notes": "@SUM(A1)", "pickup": "08:00", "arrive_by": "09:00", "task": 2, "wheelchair": false, "x": 1, "y": 0},
        {"id": "-2", "name": "\tTab", "notes": "fine, really", "pickup": "08:10", "arrive_by": "09:00", "task": 3, "wheelchair": false, "x": 2, "y": 0}],
      "vehicles": [{"id": "=cmd|' /C calc'!A0", "wheelchair_seats": 0, "normal_seats": 3}],
      "facility": {"x": 0, "y": 0}})j");
  CliRun r = run("solve " + day + " --method insertion -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("export " + day + " " + path("plan.json") + " --format csv -o " + path("plan.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = nctd::testing::read_file(path("plan.csv"));
  for (const char* cell : {"\"'=HYPERLINK(\"\"http://x\"\",\"\"y\"\")\"", ",'+1 555,", ",'@SUM(A1)", ",'-2,",
                           ",'\tTab,", "'=cmd|' /C calc'!A0,", "\"fine, really\""})
    EXPECT_NE(csv.find(cell), std::string::npos) << cell << " in\n" << csv;
  for (const char* raw : {",=", ",+", ",@", ",-2", ",\t"}) EXPECT_EQ(csv.find(raw), std::string::npos) << raw;
}

// Issue 31: the day's name cannot inject header lines into VRPLIB.
TEST_F(Cli, VrplibExportKeepsTheNameOnOneLine) {
  const std::string day = write("day.json", R"({"format": "nctd-instance/1", "name": "a\nCAPACITY : 1\rTYPE : TSP",
      "users": [{"id": "c1", "window": [0, 100], "arrive_by": 200, "task": 1, "x": 1, "y": 0}],
      "vehicles": [{"id": "v1", "wheelchair_seats": 0, "normal_seats": 3}],
      "facility": {"x": 0, "y": 0}, "params": {"beta": 0, "w_stay": 0, "objective": "total"}})");
  CliRun r = run("export " + day + " --format vrplib --lossy -o " + path("d.vrp"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string text = nctd::testing::read_file(path("d.vrp"));
  EXPECT_NE(text.find("NAME : a CAPACITY : 1 TYPE : TSP\n"), std::string::npos) << text.substr(0, 300);
  EXPECT_EQ(text.find("\nCAPACITY : 1\n"), std::string::npos) << text.substr(0, 300);
  EXPECT_EQ(text.find("\nTYPE : TSP"), std::string::npos) << text.substr(0, 300);
}

// Issue 31: replan's numbers are bounded like every other.
TEST_F(Cli, ReplanRefusesNanGainAndUnboundedNow) {
  const std::string day = worked_example();
  CliRun r = run("solve " + day + " --method insertion -q -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const std::string args : {"--now 08:00 --min-gain nan", "--now 1e9", "--now inf", "--now 08:00 --min-gain -1"}) {
    r = run("replan " + day + " " + path("plan.json") + " " + args + " -o " + path("plan2.json"));
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(args.find("min-gain") != std::string::npos ? "--min-gain" : "--now"), std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(path("plan2.json")));
  }
}
