// Warm starts: a given plan or the insertion heuristic becomes CBC's first
// incumbent; infeasible plans are refused with a note. Plus progress reports.
#include <gtest/gtest.h>

#include <cmath>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "milp/milp.h"
#include "milp_fixtures.h"
#include "search/insertion.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

using testing::exact_options;

TEST(MilpWarmStart, OptimalPlanIsAcceptedAndKept) {
  const Instance inst = testing::worked_example();
  MilpOptions o = exact_options();
  o.warm_start = testing::solve_exhaustive(inst).best;
  const MilpResult r = testing::solve_milp_within(inst, o);
  EXPECT_TRUE(r.warm_start_given);
  EXPECT_TRUE(r.warm_start_used);
  EXPECT_NEAR(r.warm_start_objective, 31.933333333, 1e-6);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.objective, 31.933333333, 1e-6);
}

TEST(MilpWarmStart, NonOptimalFeasiblePlanIsAcceptedThenImproved) {
  const Instance inst = testing::worked_example();
  Solution plan;  // every user alone would exceed the fleet; a,b on v1, c on v2, d on v3
  plan.routes = {{0, {1, 2}}, {1, {3}}, {2, {4}}};
  ASSERT_TRUE(evaluate(inst, plan).feasible);
  MilpOptions o = exact_options();
  o.warm_start = plan;
  const MilpResult r = testing::solve_milp_within(inst, o);
  EXPECT_TRUE(r.warm_start_used);
  EXPECT_GT(r.warm_start_objective, 31.933333333 + 1e-3);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.objective, 31.933333333, 1e-6);
}

TEST(MilpWarmStart, InfeasiblePlanIsRefusedWithANote) {
  const Instance inst = testing::worked_example();
  Solution plan;  // b (wheelchair) on v2, which has no wheelchair seat
  plan.routes = {{0, {1}}, {1, {2, 3}}, {2, {4}}};
  ASSERT_FALSE(evaluate(inst, plan).feasible);
  MilpOptions o = exact_options();
  o.warm_start = plan;
  const MilpResult r = testing::solve_milp_within(inst, o);
  EXPECT_FALSE(r.warm_start_given);
  EXPECT_FALSE(r.warm_start_used);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("infeasible"), std::string::npos) << r.notes[0];
  EXPECT_EQ(r.status, Status::Optimal);
}

TEST(MilpWarmStart, HeuristicIsTheDefault) {
  const Instance inst = testing::worked_example();
  MilpOptions o;  // warm_start_heuristic = true
  const MilpResult r = testing::solve_milp_within(inst, o);
  const auto h = search::construct_cheapest_insertion(inst);
  ASSERT_TRUE(h.has_value());
  EXPECT_TRUE(r.warm_start_used);
  EXPECT_NEAR(r.warm_start_objective, evaluate(inst, *h).objective, 1e-9);
  EXPECT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.objective, 31.933333333, 1e-6);
}

TEST(MilpWarmStart, IncumbentSurvivesAnImmediateTimeLimit) {
  // N = 12: not solved within a millisecond, so what CBC returns is at least
  // as good as the heuristic's plan it was given.
  testing::RandomInstanceOptions ro;
  ro.users = 12;
  ro.vehicles = 6;
  ro.incompatible_pairs = 1;
  ro.max_normal_seats = 5;
  for (uint64_t seed = 1; seed < 40; ++seed) {
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    if (!search::construct_cheapest_insertion(inst)) continue;
    MilpOptions o;
    const MilpResult r = testing::solve_milp_within(inst, o, 0.001);
    ASSERT_TRUE(r.warm_start_used) << inst.name();
    ASSERT_TRUE(r.status == Status::Feasible || r.status == Status::Optimal) << to_string(r.status);
    ASSERT_TRUE(r.solution.has_value());
    EXPECT_LE(r.objective, r.warm_start_objective + 1e-6);
    EXPECT_LE(r.evaluated_objective, r.objective + 1e-6);  // evaluate's min-wait schedule is never worse
    EXPECT_TRUE(evaluate(inst, *r.solution).feasible);
    return;
  }
  FAIL() << "no random N=12 instance with a heuristic plan";
}

// The paper's form needs every vehicle on a route: a warm start that leaves
// one unused is filled (users moved to it alone, each time the cheapest such
// move) so that CBC accepts it, and the optimum stays the exhaustive one.
TEST(MilpWarmStart, AllVehiclesFormFillsTheUnusedVehicles) {
  testing::RandomInstanceOptions ro;
  ro.users = 6;
  ro.vehicles = 3;
  int filled = 0;
  for (uint64_t seed = 1; seed < 80 && filled < 3; ++seed) {
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    const auto h = search::construct_cheapest_insertion(inst);
    if (!h || static_cast<int>(h->routes.size()) >= inst.num_vehicles()) continue;
    const auto exact = testing::solve_exhaustive(inst, true);
    if (!exact.best) continue;  // the paper's form has no plan here
    MilpOptions o;
    o.use_all_vehicles = true;
    const MilpResult r = testing::solve_milp_within(inst, o);
    ASSERT_TRUE(r.warm_start_given) << inst.name();
    EXPECT_TRUE(r.warm_start_used) << inst.name();
    bool noted = false;
    for (const std::string& n : r.notes) noted |= n.find("moved to unused vehicles") != std::string::npos;
    EXPECT_TRUE(noted) << inst.name();
    ASSERT_EQ(r.status, Status::Optimal) << inst.name();
    EXPECT_NEAR(r.objective, evaluate(inst, *exact.best).objective, 1e-6) << inst.name();
    ++filled;
  }
  EXPECT_EQ(filled, 3);
}

TEST(MilpWarmStart, AllVehiclesFormRefusesAPlanItCannotFill) {
  // Two users, three vehicles: no plan uses every vehicle.
  const Instance inst = io::build_instance(testing::matrix_instance({{0, 5, 5}, {5, 0, 3}, {5, 3, 0}}, {{10}, {12}},
                                                                    {{"v1", 0, 4}, {"v2", 0, 4}, {"v3", 0, 4}}));
  Solution plan;
  plan.routes = {{0, {1, 2}}};
  MilpOptions o;
  o.use_all_vehicles = true;
  o.warm_start = plan;
  const MilpResult r = testing::solve_milp_within(inst, o);
  EXPECT_FALSE(r.warm_start_given);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("warm start not given"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("v3"), std::string::npos) << r.notes[0];
  EXPECT_EQ(r.status, Status::Infeasible);
}

// Stopped at any moment (inside an LP too, see ClpStopHandler), the MILP
// keeps to what is true: a feasible day is never called infeasible, the
// bound never passes the optimum, and it is never below 0 (every plan costs
// at least that).
TEST(MilpStop, StoppedAtAnyMomentReportsOnlyTrueFigures) {
  testing::RandomInstanceOptions ro;
  ro.users = 6;
  ro.vehicles = 3;
  int checked = 0;
  for (uint64_t seed = 1; seed < 30 && checked < 6; ++seed) {
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    const auto exact = testing::solve_exhaustive(inst);
    if (!exact.best) continue;
    const double optimum = evaluate(inst, *exact.best).objective;
    for (double limit : {0.0, 0.0005, 0.002, 0.005, 0.02}) {
      const MilpResult r = testing::solve_milp_within(inst, MilpOptions{}, limit);
      ASSERT_TRUE(r.error.empty()) << inst.name() << " limit " << limit << ": " << r.error;
      ASSERT_NE(r.status, Status::Infeasible) << inst.name() << " limit " << limit;
      EXPECT_GE(r.best_bound, 0) << inst.name();
      EXPECT_LE(r.best_bound, optimum + 1e-6) << inst.name() << " limit " << limit;
      if (r.solution) {
        EXPECT_GE(r.objective, optimum - 1e-6) << inst.name();
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(MilpProgress, ReportsIncumbentsAndBounds) {
  const Instance inst = testing::worked_example();
  MilpOptions o = exact_options();
  std::vector<ProgressEvent> seen;
  o.on_progress = [&](const ProgressEvent& p) { seen.push_back(p); };
  const MilpResult r = testing::solve_milp_within(inst, o);
  ASSERT_EQ(r.status, Status::Optimal);
  ASSERT_FALSE(seen.empty());
  bool any_incumbent = false;
  for (const ProgressEvent& p : seen) {
    if (!std::isfinite(p.objective)) continue;
    any_incumbent = true;
    EXPECT_GE(p.objective, r.objective - 1e-6);
    EXPECT_LE(p.bound, p.objective + 1e-6);
  }
  EXPECT_TRUE(any_incumbent);
}

}  // namespace
}  // namespace nctd
