// solve_milp against hand-computed optima and the exhaustive solver.
#include <gtest/gtest.h>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "milp/milp.h"
#include "milp_fixtures.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

using testing::exact_options;
using testing::matrix_instance;
using testing::solve_exhaustive;

// The MILP's optimum is the exhaustive optimum, and CBC's objective is
// evaluate() of the plan it returns.
void expect_milp_matches_exhaustive(const Instance& inst, const MilpOptions& opt = exact_options(),
                                    bool use_all = false) {
  const auto ex = solve_exhaustive(inst, use_all);
  const MilpResult r = testing::solve_milp_within(inst, opt);
  if (!ex.best) {
    EXPECT_EQ(r.status, Status::Infeasible) << inst.name() << ": " << r.error;
    return;
  }
  ASSERT_EQ(r.status, Status::Optimal) << inst.name() << ": " << to_string(r.status) << " " << r.error;
  ASSERT_TRUE(r.solution.has_value());
  const Evaluation ev = evaluate(inst, *r.solution);
  EXPECT_TRUE(ev.feasible) << inst.name();
  EXPECT_NEAR(ev.objective, ex.objective, 1e-6) << inst.name();
  EXPECT_NEAR(r.objective, ev.objective, 1e-6) << inst.name();
  EXPECT_DOUBLE_EQ(r.evaluated_objective, ev.objective);
  EXPECT_LE(r.lp_bound, r.objective + 1e-6);
  EXPECT_LE(r.best_bound, r.objective + 1e-6);
  if (use_all) {
    for (int k = 0; k < inst.num_vehicles(); ++k) {
      bool used = false;
      for (const Route& rt : r.solution->routes) used |= rt.vehicle == k && !rt.users.empty();
      EXPECT_TRUE(used) << "vehicle " << k << " unused under use_all_vehicles";
    }
  }
}

TEST(MilpSolve, WorkedExampleOptimumIs31_9333) {
  const Instance inst = testing::worked_example();
  const MilpResult r = testing::solve_milp_within(inst, exact_options());
  ASSERT_EQ(r.status, Status::Optimal) << r.error;
  EXPECT_NEAR(r.objective, 31.933333333, 1e-6);
  const Evaluation ev = evaluate(inst, *r.solution);
  EXPECT_NEAR(ev.ot, 31.933333333, 1e-6);
  EXPECT_NEAR(ev.mean_ot, 35.8 / 3, 1e-6);
  EXPECT_NEAR(ev.max_ot, 20.0, 1e-6);
  EXPECT_NEAR(r.gap, 0, 1e-9);
  EXPECT_EQ(r.solution->method, "milp");
  EXPECT_EQ(r.solution->status, Status::Optimal);
  expect_milp_matches_exhaustive(inst);
}

TEST(MilpSolve, RandomTinyInstancesMatchTheExhaustiveOptimum) {
  int feasible = 0, infeasible = 0;
  for (uint64_t seed = 1; feasible < 32 && seed <= 150; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 3 + static_cast<int>(seed % 4);
    ro.vehicles = 2 + static_cast<int>(seed % 2);
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    (solve_exhaustive(inst).best ? feasible : infeasible)++;
    expect_milp_matches_exhaustive(inst);
  }
  EXPECT_GE(feasible, 30);
  RecordProperty("feasible", feasible);
  RecordProperty("infeasible", infeasible);
}

TEST(MilpSolve, StrengthenedModelClaimsNoProofAndKeepsAValidHigherBound) {
  // CBC's proofs on the strengthened model are not trusted (milp.cpp): never "optimal", the bound is the root
  // LP's, which is valid and never below the paper model's; the plans are feasible and mostly optimal.
  MilpOptions strong = exact_options();
  strong.strengthen = true;
  int feasible = 0, lifted = 0, optimal_plans = 0;
  for (uint64_t seed = 1; feasible < 12 && seed <= 100; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 3 + static_cast<int>(seed % 4);
    ro.vehicles = 2 + static_cast<int>(seed % 2);
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    const auto ex = solve_exhaustive(inst);
    if (!ex.best) continue;
    ++feasible;
    const MilpResult paper = testing::solve_milp_within(inst, exact_options());
    const MilpResult with = testing::solve_milp_within(inst, strong);
    ASSERT_EQ(with.status, Status::Feasible) << inst.name();
    ASSERT_TRUE(with.solution.has_value());
    const Evaluation ev = evaluate(inst, *with.solution);
    EXPECT_TRUE(ev.feasible) << inst.name();
    EXPECT_GE(ev.objective, ex.objective - 1e-6) << inst.name();
    optimal_plans += std::abs(ev.objective - ex.objective) < 1e-6;
    EXPECT_LE(with.best_bound, ex.objective + 1e-6) << inst.name();
    EXPECT_DOUBLE_EQ(with.best_bound, std::max(with.lp_bound, 0.0));
    EXPECT_GE(with.lp_bound, paper.lp_bound - 1e-6) << inst.name();  // more rows: never lower
    lifted += with.lp_bound > paper.lp_bound + 1e-6;
  }
  EXPECT_GE(feasible, 10);
  EXPECT_GE(lifted, feasible / 2);
  EXPECT_GE(optimal_plans, feasible - 1);
}

TEST(MilpSolve, PapersAllVehiclesFormMatchesExhaustive) {
  MilpOptions o = exact_options();
  o.use_all_vehicles = true;
  int feasible = 0;
  for (uint64_t seed = 200; seed < 212; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed % 3);
    ro.vehicles = 2;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    feasible += solve_exhaustive(inst, true).best.has_value();
    expect_milp_matches_exhaustive(inst, o, true);
  }
  EXPECT_GE(feasible, 4);
}

TEST(MilpSolve, TightBigMAndRaisedBigMKeepTheOptimum) {
  MilpOptions tight = exact_options();
  tight.tight_big_m = true;
  for (uint64_t seed = 300; seed < 306; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 5;
    expect_milp_matches_exhaustive(io::build_instance(testing::random_instance_spec(seed, ro)), tight);
  }
  // A day longer than M = 300: a user at 08:00 and two at 14:00 on one
  // vehicle. With M = 300 unraised, the arc a -> b would be forced off.
  const Instance longday = io::build_instance(matrix_instance({{0, 5, 6, 7}, {5, 0, 4, 4}, {6, 4, 0, 2}, {7, 4, 2, 0}},
                                                              {{480}, {840}, {845}}, {{"v1", 0, 4}, {"v2", 0, 4}}));
  const MilpResult r = testing::solve_milp_within(longday, exact_options());
  EXPECT_TRUE(r.big_m_raised);
  EXPECT_GT(r.big_m_used, 300);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("raised"), std::string::npos);
  expect_milp_matches_exhaustive(longday);
  expect_milp_matches_exhaustive(longday, tight);
}

// --- each constraint deciding the optimum: the relaxed instance's optimum
// differs, and the MILP finds the constrained one ---

double exhaustive_optimum(const InstanceSpec& s) { return solve_exhaustive(io::build_instance(s)).objective; }

TEST(MilpSolve, IncompatibilityDecidesTheOptimum) {
  // a, b next to each other, far from the facility; together is cheapest.
  InstanceSpec s = matrix_instance({{0, 20, 21}, {20, 0, 1}, {21, 1, 0}}, {{480}, {485}}, {{"v1", 0, 3}, {"v2", 0, 3}});
  const double free = exhaustive_optimum(s);
  s.incompatible = {{"u1", "u2"}};
  EXPECT_GT(exhaustive_optimum(s), free + 1);
  expect_milp_matches_exhaustive(io::build_instance(s));
}

TEST(MilpSolve, WheelchairSeatsDecideTheOptimum) {
  // Two wheelchair users together would be cheapest, but each vehicle has one
  // wheelchair seat.
  InstanceSpec s = matrix_instance({{0, 20, 21}, {20, 0, 1}, {21, 1, 0}}, {{480, 0, true}, {485, 0, true}},
                                   {{"v1", 1, 3}, {"v2", 1, 3}});
  InstanceSpec relaxed = s;
  relaxed.vehicles[0].wheelchair_seats = 2;
  EXPECT_LT(exhaustive_optimum(relaxed), exhaustive_optimum(s) - 1);
  expect_milp_matches_exhaustive(io::build_instance(s));
}

TEST(MilpSolve, CompanionSeatsDecideTheOptimum) {
  // Walking users: one with two companions (3 seats) and one alone; both
  // vehicles have 3 normal seats, so the two must split.
  InstanceSpec s =
      matrix_instance({{0, 20, 21}, {20, 0, 1}, {21, 1, 0}}, {{480, 0, false, 3}, {485}}, {{"v1", 0, 3}, {"v2", 0, 3}});
  InstanceSpec relaxed = s;
  relaxed.users[0].seats = 1;
  EXPECT_LT(exhaustive_optimum(relaxed), exhaustive_optimum(s) - 1);
  expect_milp_matches_exhaustive(io::build_instance(s));
}

TEST(MilpSolve, VisitingRestrictionDecidesTheOptimum) {
  // b requested 45 min after a: |45| > task + c + gamma = 0 + 2 + 30 forbids
  // a -> b although the windows allow it (waiting 23 min).
  InstanceSpec s = matrix_instance({{0, 20, 20}, {20, 0, 2}, {20, 2, 0}}, {{480}, {525}}, {{"v1", 0, 3}, {"v2", 0, 3}});
  InstanceSpec relaxed = s;
  relaxed.params.gamma = 1000;
  const double with = exhaustive_optimum(s), without = exhaustive_optimum(relaxed);
  EXPECT_NEAR(with, 72.0, 1e-9);      // two single routes of OT 36
  EXPECT_NEAR(without, 60.15, 1e-9);  // one route: 0.9*42 + 0.1*23 = 40.1
  expect_milp_matches_exhaustive(io::build_instance(s));
  expect_milp_matches_exhaustive(io::build_instance(relaxed));
}

TEST(MilpSolve, WaitingDecidesTheOptimum) {
  // a pairs with b (c = 2, no waiting) or with c (c = 1, but 9 min waiting).
  // Counting travel only, {a,c} wins; with waiting (w_stay 0.5) {a,b} does.
  InstanceSpec s = matrix_instance({{0, 10, 10, 10}, {10, 0, 2, 1}, {10, 2, 0, 12}, {10, 1, 12, 0}},
                                   {{480}, {480}, {510}}, {{"v1", 0, 2}, {"v2", 0, 2}});  // 2 seats: no 3-user route
  s.params.weights.stay = 0.5;
  InstanceSpec travel_only = s;
  travel_only.params.weights.stay = 0;
  const Instance inst = io::build_instance(s), blind = io::build_instance(travel_only);
  const auto best = solve_exhaustive(inst), best_blind = solve_exhaustive(blind);
  ASSERT_TRUE(best.best && best_blind.best);
  // The plan that ignores waiting is worse once waiting is counted.
  EXPECT_GT(evaluate(inst, *best_blind.best).objective, best.objective + 1);
  double waiting = 0;
  for (const auto& rr : evaluate(inst, *best_blind.best).routes) waiting += rr.schedule.waiting;
  EXPECT_NEAR(waiting, 9, 1e-9);
  expect_milp_matches_exhaustive(inst);
  expect_milp_matches_exhaustive(blind);
}

TEST(MilpSolve, InfeasibleInstanceIsReportedInfeasible) {
  // Both users need a wheelchair seat; the only vehicle has one.
  const Instance inst = io::build_instance(
      matrix_instance({{0, 5, 5}, {5, 0, 1}, {5, 1, 0}}, {{480, 0, true}, {485, 0, true}}, {{"v1", 1, 3}}));
  const MilpResult r = testing::solve_milp_within(inst, exact_options());
  EXPECT_EQ(r.status, Status::Infeasible);
  EXPECT_FALSE(r.solution.has_value());
}

TEST(MilpSolve, TwoThreadsFindTheSameOptimum) {
  MilpOptions o = exact_options();
  o.threads = 2;
  expect_milp_matches_exhaustive(testing::worked_example(), o);
  testing::RandomInstanceOptions ro;
  ro.users = 6;
  expect_milp_matches_exhaustive(io::build_instance(testing::random_instance_spec(7, ro)), o);
}

TEST(Status, NamesRoundTrip) {
  for (Status s : {Status::Optimal, Status::Feasible, Status::Interrupted, Status::Partial, Status::Infeasible,
                   Status::NoSolution})
    EXPECT_EQ(parse_status(to_string(s)), s);
  EXPECT_STREQ(to_string(Status::NoSolution), "no_solution");
  EXPECT_FALSE(parse_status("time_limit_no_solution"));
}

}  // namespace
}  // namespace nctd

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

// Two (or three) users at one address with task 0: every arc between them has
// zero lag, so only the MTZ rows keep a cycle among them from passing as a
// subtour (found by review: CBC returned a 0-cost cycle).
TEST(MilpSolve, ZeroLagArcsCannotFormSubtours) {
  using testing::SmallUser;
  const InstanceSpec two = testing::matrix_instance({{0, 10, 10}, {10, 0, 0}, {10, 0, 0}},
                                                    {SmallUser{480, 0}, SmallUser{480, 0}}, {{"v", 0, 3}});
  expect_milp_matches_exhaustive(io::build_instance(two));
  MilpOptions warm = testing::exact_options();
  warm.warm_start_heuristic = true;
  expect_milp_matches_exhaustive(io::build_instance(two), warm);
  const InstanceSpec three =
      testing::matrix_instance({{0, 10, 10, 10}, {10, 0, 0, 0}, {10, 0, 0, 0}, {10, 0, 0, 0}},
                               {SmallUser{480, 0}, SmallUser{485, 0}, SmallUser{480, 0}}, {{"v", 0, 3}, {"w", 0, 1}});
  expect_milp_matches_exhaustive(io::build_instance(three));
  expect_milp_matches_exhaustive(io::build_instance(three), warm);
}

}  // namespace
}  // namespace nctd
