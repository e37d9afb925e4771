// The exact method (src/exact): the route pool against brute force over every
// order of sampled subsets; the optimum against the exhaustive solver (with
// and without the OT cap, with matrices that break the triangle inequality,
// heterogeneous fleets and pairs), the SPEC worked example, the paper's MILP
// where both prove; Hall's vehicle rows and the matching; stopping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "../milp/milp_fixtures.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/solve.h"
#include "exact/exact.h"
#include "exact/route_pool.h"
#include "exact/set_partition.h"
#include "exact_fixtures.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {
using testing::distorted_day;
using testing::random_day;

exact::ExactResult solve(const Instance& day, bool use_cap = true, double seconds = 60) {
  exact::ExactOptions o;
  o.objective = Objective::of(day);
  o.use_cap = use_cap;
  o.search_seconds = 0.05;
  StopToken stop({.time_limit_s = seconds});
  return exact::solve_exact(day, o, stop);
}

void expect_matches_exhaustive(const Instance& day, bool use_cap) {
  const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
  const exact::ExactResult r = solve(day, use_cap);
  if (!ex.best) {
    EXPECT_EQ(r.status, Status::Infeasible) << day.name();
    EXPECT_FALSE(r.solution);
    return;
  }
  ASSERT_EQ(r.status, Status::Optimal) << day.name();
  ASSERT_TRUE(r.solution);
  const Evaluation ev = evaluate(day, *r.solution);
  EXPECT_TRUE(ev.feasible) << day.name();
  EXPECT_NEAR(ev.objective, ex.objective, 1e-6) << day.name();
  EXPECT_NEAR(r.best_bound, ex.objective, 1e-6) << day.name();
  EXPECT_NEAR(r.gap, 0, 1e-9);
}

// Least OT over every feasible order of the users (some vehicle seats them), or +inf.
double brute_force_route(const Instance& day, std::vector<int> users) {
  std::sort(users.begin(), users.end());
  double best = std::numeric_limits<double>::infinity();
  do {
    bool fits = false;
    for (int v = 0; v < day.num_vehicles(); ++v) fits = fits || route_feasible(day, v, users);
    if (!fits) continue;
    Solution one;
    one.routes.push_back({0, users});
    best = std::min(best, evaluate(day, one).routes[0].ot);
  } while (std::next_permutation(users.begin(), users.end()));
  return best;
}

void expect_pool_is_brute_force(const Instance& day) {
  StopToken stop;
  const exact::RoutePool pool = exact::enumerate_routes(day, Objective::of(day), {}, stop);
  ASSERT_TRUE(pool.complete);
  const int n = day.num_users();
  for (exact::UserMask mask = 1; mask < (exact::UserMask{1} << n); ++mask) {
    std::vector<int> users;
    for (int u = 1; u <= n; ++u)
      if (mask & (exact::UserMask{1} << (u - 1))) users.push_back(u);
    const double want = brute_force_route(day, users);
    const auto it = std::find_if(pool.routes.begin(), pool.routes.end(),
                                 [mask](const exact::PoolRoute& r) { return r.users == mask; });
    if (!std::isfinite(want)) {
      EXPECT_EQ(it, pool.routes.end()) << day.name() << " mask " << mask;
      continue;
    }
    ASSERT_NE(it, pool.routes.end()) << day.name() << " mask " << mask;
    EXPECT_NEAR(it->ot, want, 1e-9) << day.name();
    Solution one;
    one.routes.push_back({0, it->order});
    EXPECT_NEAR(evaluate(day, one).routes[0].ot, it->ot, 1e-9);  // the stored order has the stored OT
  }
}

TEST(RoutePool, EverySubsetWithItsLeastOtOrderAsBruteForceFindsIt) {
  for (uint64_t seed = 1; seed <= 12; ++seed) expect_pool_is_brute_force(random_day(seed, 7, 3));
}

TEST(RoutePool, TheSameWhenTravelTimesBreakTheTriangleInequality) {
  int broken = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const Instance day = distorted_day(seed, 7, 3);
    broken += !exact::triangle_inequality_holds(day);
    expect_pool_is_brute_force(day);
  }
  EXPECT_GT(broken, 6);  // the pruning-free path was exercised
}

TEST(RoutePool, TheCapKeepsExactlyTheRoutesAtOrBelowIt) {
  const Instance day = random_day(3, 8, 3);
  StopToken stop;
  const exact::RoutePool all = exact::enumerate_routes(day, Objective::of(day), {}, stop);
  std::vector<double> ots;
  for (const exact::PoolRoute& r : all.routes) ots.push_back(r.ot);
  std::sort(ots.begin(), ots.end());
  const double cap = ots[ots.size() / 2];
  exact::EnumerationLimits limits;
  limits.ot_cap = cap;
  const exact::RoutePool capped = exact::enumerate_routes(day, Objective::of(day), limits, stop);
  const auto within = std::count_if(ots.begin(), ots.end(), [cap](double ot) { return ot <= cap; });
  EXPECT_EQ(static_cast<long>(capped.routes.size()), within);
  for (const exact::PoolRoute& r : capped.routes) EXPECT_LE(r.ot, cap);
}

TEST(RoutePool, AMaxRoutesBudgetLeavesItIncompleteAndMoreThan64UsersAreRefused) {
  const Instance day = random_day(4, 8, 3);
  exact::EnumerationLimits limits;
  limits.max_routes = 5;
  StopToken stop;
  const exact::RoutePool pool = exact::enumerate_routes(day, Objective::of(day), limits, stop);
  EXPECT_FALSE(pool.complete);
  EXPECT_EQ(pool.routes.size(), 5u);
  const Instance big = random_day(5, 65, 20);
  EXPECT_THROW(exact::enumerate_routes(big, Objective::of(big), {}, stop), InputError);
}

TEST(Exact, TheWorkedExampleOfSpec) {
  const Instance day = testing::worked_example();
  const exact::ExactResult r = solve(day);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(evaluate(day, *r.solution).objective, 31.933333333333, 1e-9);  // SPEC §3
}

TEST(Exact, EqualsTheExhaustiveSolverOnRandomTinyDays) {
  int feasible = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const Instance day = random_day(seed, 3 + static_cast<int>(seed % 4), 1 + static_cast<int>(seed % 3));
    feasible += testing::solve_exhaustive(day).best.has_value();
    expect_matches_exhaustive(day, true);
  }
  EXPECT_GT(feasible, 30);
}

TEST(Exact, TheCapNeverCutsAnOptimum) {
  for (uint64_t seed = 100; seed <= 130; ++seed) {
    const Instance day = random_day(seed, 6, 2 + static_cast<int>(seed % 2));
    expect_matches_exhaustive(day, false);
    const exact::ExactResult with = solve(day, true), without = solve(day, false);
    ASSERT_EQ(with.status, without.status);
    if (with.status == Status::Optimal) {
      EXPECT_NEAR(with.objective, without.objective, 1e-9) << day.name();
      EXPECT_LE(with.routes, without.routes);
    }
  }
}

// A day of random_day with other weights (the instance's own, so the exhaustive solver scores with them too).
Instance reweighted_day(uint64_t seed, int users, int vehicles, double w_mean, double w_max, double w_travel) {
  testing::RandomInstanceOptions ro;
  ro.users = users;
  ro.vehicles = vehicles;
  InstanceSpec s = testing::random_instance_spec(seed, ro);
  s.params.weights.mean = w_mean;
  s.params.weights.max = w_max;
  s.params.weights.travel = w_travel;
  return io::build_instance(s);
}

TEST(Exact, TheCapHoldsForThePoorestUpperBoundAndEveryWeighting) {
  // The upper bound from the insertion heuristic alone (no search), so the cap is as loose as a user's plan
  // makes it and the proof rests on it: the optimum still equals the exhaustive one, and every route of the
  // exhaustive optimum lies within the cap computed from that bound (with the arc bound). Weightings with
  // w_mean = 0, w_max = 0 and w_travel = 0 take the cap's other branches.
  const double weightings[][3] = {{1, 1, 0.9}, {0, 1, 0.9}, {1, 0, 0.9}, {1, 1, 0}, {2, 0.5, 0.9}};
  int loose = 0, checked = 0;
  for (uint64_t seed = 300; seed < 350; ++seed) {
    const auto& w = weightings[seed % 5];
    const Instance day = reweighted_day(seed, 6, 2 + static_cast<int>(seed % 2), w[0], w[1], w[2]);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    const std::optional<Solution> start = search::construct_cheapest_insertion(day);
    if (!ex.best || !start) continue;
    const Objective objective = Objective::of(day);
    const double ub = evaluate(day, *start, objective).objective;
    loose += ub > ex.objective + 1e-6;
    const double cap = exact::route_ot_cap(day, objective, ub, exact::arc_bound_total_ot(day, objective));
    for (const RouteResult& r : evaluate(day, *ex.best, objective).routes) EXPECT_LE(r.ot, cap) << day.name();
    exact::ExactOptions o;
    o.objective = objective;
    o.initial = start;
    o.search_seconds = 0;
    StopToken stop({.time_limit_s = 60});
    const exact::ExactResult got = exact::solve_exact(day, o, stop);
    ASSERT_EQ(got.status, Status::Optimal) << day.name();
    EXPECT_NEAR(got.objective, ex.objective, 1e-6) << day.name();
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(loose, 5);  // the cap was exercised with a bound above the optimum
}

TEST(Exact, AnIncompletePoolGivesColumnGenerationsBoundWhichProvesOnlyAnOptimum) {
  int proven = 0, runs = 0;
  for (uint64_t seed = 400; seed < 420; ++seed) {
    const Instance day = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    if (!ex.best) continue;
    exact::ExactOptions o;
    o.objective = Objective::of(day);
    o.search_seconds = 0.02;
    o.max_routes = 3;  // an incomplete pool
    StopToken stop({.time_limit_s = 60});
    const exact::ExactResult r = exact::solve_exact(day, o, stop);
    ++runs;
    EXPECT_FALSE(r.pool_complete);
    EXPECT_GT(r.cg_iterations, 0);
    EXPECT_LE(r.best_bound, ex.objective + 1e-6) << day.name();
    if (r.solution) {
      EXPECT_GE(r.objective, ex.objective - 1e-9);
    }
    if (r.status == Status::Optimal) {  // only where the bound meets the plan: then the plan is optimal
      ++proven;
      EXPECT_NEAR(r.objective, ex.objective, 1e-6) << day.name();
    }
  }
  EXPECT_GT(runs, 5);
  EXPECT_GT(proven, 0);
}

TEST(Exact, StoppedAtOnceItKeepsAValidBoundAndNeverClaimsOptimal) {
  for (uint64_t seed = 400; seed < 410; ++seed) {
    const Instance day = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    if (!ex.best) continue;
    for (bool bound_only : {false, true}) {
      exact::ExactOptions o;
      o.objective = Objective::of(day);
      o.search_seconds = 0.02;
      o.bound_only = bound_only;
      StopToken stop({.time_limit_s = 0.0});
      const exact::ExactResult r = exact::solve_exact(day, o, stop);
      EXPECT_NE(r.status, Status::Optimal) << day.name();
      EXPECT_LE(r.best_bound, ex.objective + 1e-9) << day.name();
    }
  }
}

TEST(Exact, BoundOnlyGivesColumnGenerationsBoundBelowTheOptimum) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Instance day = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    if (!ex.best) continue;
    exact::ExactOptions o;
    o.objective = Objective::of(day);
    o.search_seconds = 0.02;
    o.bound_only = true;
    StopToken stop({.time_limit_s = 60});
    const exact::ExactResult r = exact::solve_exact(day, o, stop);
    EXPECT_TRUE(r.cg_converged);
    EXPECT_EQ(r.routes, 0u);  // nothing enumerated
    EXPECT_LE(r.best_bound, ex.objective + 1e-6) << day.name();
    EXPECT_GE(r.best_bound, r.cg_bound - 1e-9);
    if (r.status == Status::Optimal) {
      EXPECT_NEAR(r.objective, ex.objective, 1e-6);
    }
    ++checked;
  }
  EXPECT_GT(checked, 8);
}

TEST(Exact, EqualsTheExhaustiveSolverWithoutTheTriangleInequality) {
  for (uint64_t seed = 1; seed <= 25; ++seed) expect_matches_exhaustive(distorted_day(seed, 5, 2), true);
}

TEST(Exact, AgreesWithThePapersMilpWhereBothProve) {
  int compared = 0;
  for (uint64_t seed = 40; seed < 46; ++seed) {
    const Instance day = random_day(seed, 7, 3);
    const milp::MilpResult m = testing::solve_milp_within(day, testing::exact_options(), 60);
    if (m.status != Status::Optimal) continue;
    ++compared;
    const exact::ExactResult r = solve(day);
    ASSERT_EQ(r.status, Status::Optimal) << day.name();
    EXPECT_NEAR(r.objective, m.evaluated_objective, 1e-6) << day.name();
  }
  EXPECT_GE(compared, 3);
}

TEST(Exact, ADayWithoutAnyPlanIsProvenInfeasible) {
  // One two-seat vehicle, three users.
  const Instance day = io::build_instance(testing::matrix_instance(
      {{0, 5, 6, 10}, {5, 0, 9, 12}, {6, 9, 0, 5}, {10, 12, 5, 0}}, {{480}, {485}, {520}}, {{"v1", 0, 2}}));
  const exact::ExactResult r = solve(day);
  EXPECT_EQ(r.status, Status::Infeasible);
  EXPECT_FALSE(r.solution);
}

TEST(SetPartition, HallsRowsAdmitExactlyTheRouteSetsThatCanBeMatched) {
  // Kinds: A (1 wheelchair, 3 normal) x1, B (0, 4) x2. A route with a wheelchair user fits A only.
  const Instance day = io::build_instance(testing::matrix_instance(
      {{0, 5, 5, 5, 5}, {5, 0, 5, 5, 5}, {5, 5, 0, 5, 5}, {5, 5, 5, 0, 5}, {5, 5, 5, 5, 0}},
      {{480, 0, true}, {480, 0, true}, {480}, {480}}, {{"a", 1, 3}, {"b1", 0, 4}, {"b2", 0, 4}}));
  EXPECT_TRUE(exact::assign_vehicles(day, {{1, 0}, {0, 2}, {0, 1}}));
  EXPECT_FALSE(exact::assign_vehicles(day, {{1, 0}, {1, 1}}));  // two routes need the one wheelchair seat
  EXPECT_FALSE(exact::assign_vehicles(day, {{0, 1}, {0, 1}, {0, 1}, {0, 1}}));  // four routes, three vehicles
  // The model: the two wheelchair users cannot ride apart (one wheelchair seat), nor together.
  StopToken stop;
  const exact::RoutePool pool = exact::enumerate_routes(day, Objective::of(day), {}, stop);
  const exact::SetPartitionModel model = exact::build_set_partition(day, Objective::of(day), pool, true);
  EXPECT_GE(model.vehicle_rows, 2);
  EXPECT_EQ(solve(day).status, Status::Infeasible);
}

TEST(SetPartition, TheMatchingFindsVehiclesExactlyWhenSomeAssignmentExists) {
  // Random fleets of 3 vehicles and 1-3 routes' seat needs, against every injective assignment.
  Rng rng(11);
  int matched = 0, unmatched = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<VehicleSpec> fleet;
    for (int v = 0; v < 3; ++v)
      fleet.push_back({"v" + std::to_string(v), static_cast<int>(rng.below(3)), 1 + static_cast<int>(rng.below(3))});
    const Instance day = io::build_instance(testing::matrix_instance({{0, 5}, {5, 0}}, {{480}}, fleet));
    std::vector<SeatCount> needs(1 + rng.below(3));
    for (SeatCount& n : needs) n = {static_cast<int64_t>(rng.below(3)), static_cast<int64_t>(rng.below(4))};
    std::vector<int> vehicles{0, 1, 2};
    bool exists = false;
    do {
      bool ok = true;
      for (size_t r = 0; r < needs.size(); ++r) ok = ok && seats_fit(day, needs[r], vehicles[r]);
      exists = exists || ok;
    } while (std::next_permutation(vehicles.begin(), vehicles.end()));
    const std::optional<std::vector<int>> got = exact::assign_vehicles(day, needs);
    EXPECT_EQ(got.has_value(), exists);
    if (got) {
      for (size_t r = 0; r < needs.size(); ++r) EXPECT_TRUE(seats_fit(day, needs[r], (*got)[r]));
      std::vector<int> used = *got;
      std::sort(used.begin(), used.end());
      EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end());  // distinct vehicles
    }
    ++(exists ? matched : unmatched);
  }
  EXPECT_GT(matched, 20);
  EXPECT_GT(unmatched, 20);
}

TEST(Exact, ThroughSolveWithTimeLimitAndBound) {
  const Instance day = random_day(7, 8, 3);
  engine::SolveRequest request;
  request.method = "exact";
  request.options.set("time-limit", 30.0);
  request.options.set("search-time", 0.1);
  const engine::SolveReport report = engine::solve(day, request);
  ASSERT_EQ(report.status, Status::Optimal);
  ASSERT_TRUE(report.solution);
  EXPECT_NEAR(report.solution->stats.at("gap"), 0, 1e-9);
  EXPECT_NEAR(report.solution->stats.at("best_bound"), report.evaluation->objective, 1e-6);
  EXPECT_LT(report.seconds, 30.5);
}

}  // namespace
}  // namespace nctd
