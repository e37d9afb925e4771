// The metaheuristic end to end: the worked example's optimum, determinism per
// seed and iteration budget, the time limit, feasibility of what it returns,
// and a clear "no solution" when none exists.
#include <gtest/gtest.h>

#include <chrono>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/vrptw.h"
#include "search/local_search.h"
#include "search/search.h"
#include "search/search_state.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

// solve_search under the given limits (the tests' budgets are iterations;
// the time limit is a guard).
SearchResult run_search(const Instance& inst, const SearchOptions& opt, long iterations, double seconds = 60) {
  StopToken stop({.time_limit_s = seconds, .max_iterations = iterations});
  return solve_search(inst, opt, stop);
}

TEST(Search, FindsWorkedExampleOptimum) {
  const Instance inst = testing::worked_example();
  SearchOptions opt;
  const SearchResult r = run_search(inst, opt, 200, 10);
  ASSERT_TRUE(r.best);
  const Evaluation ev = evaluate(inst, *r.best);
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.ot, 31.9333333333, 1e-6);
  EXPECT_NEAR(r.objective, ev.objective, 1e-12);
  EXPECT_EQ(r.status, Status::Feasible);
  EXPECT_EQ(r.best->method, "search");
}

TEST(Search, SameSeedSameBudgetSameSolution) {
  testing::RandomInstanceOptions ro;
  ro.users = 16;
  ro.vehicles = 8;
  ro.horizon = 120;
  const Instance inst = io::build_instance(testing::random_instance_spec(5, ro));
  SearchOptions opt;
  opt.seed = 42;
  const SearchResult a = run_search(inst, opt, 150, 30), b = run_search(inst, opt, 150, 30);
  ASSERT_EQ(a.best.has_value(), b.best.has_value());
  ASSERT_TRUE(a.best);
  EXPECT_EQ(a.best->routes, b.best->routes);
  EXPECT_EQ(a.iterations, 150);
  EXPECT_EQ(b.iterations, 150);
}

TEST(Search, HonoursTimeLimit) {
  testing::RandomInstanceOptions ro;
  ro.users = 60;
  ro.vehicles = 25;
  ro.horizon = 180;
  const Instance inst = io::build_instance(testing::random_instance_spec(9, ro));
  SearchOptions opt;
  const auto t0 = std::chrono::steady_clock::now();
  const SearchResult r = run_search(inst, opt, -1, 0.3);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(wall, 0.3 + 0.1);
  EXPECT_GT(r.iterations, 0);
  if (r.best) {
    EXPECT_TRUE(evaluate(inst, *r.best).feasible);
  }
}

TEST(Search, ReturnedPlansAreFeasibleAndNoWorseThanTheStart) {
  int solved = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 12;
    ro.vehicles = 6;
    ro.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    SearchOptions opt;
    opt.seed = seed;
    int progress_calls = 0;
    double last_best = 1e300;
    opt.on_progress = [&](const ProgressEvent& p) {
      ++progress_calls;
      if (p.unassigned == 0) {
        EXPECT_LE(p.objective, last_best + 1e-9);  // the best only improves
        last_best = p.objective;
      }
    };
    const SearchResult r = run_search(inst, opt, 60);
    EXPECT_GE(progress_calls, 1);
    if (!r.best) {
      EXPECT_EQ(r.status, Status::NoSolution);
      EXPECT_GT(r.unassigned, 0);
      continue;
    }
    ++solved;
    const Evaluation ev = evaluate(inst, *r.best);
    EXPECT_TRUE(ev.feasible);
    EXPECT_NEAR(ev.objective, r.objective, 1e-12);
    EXPECT_LE(r.objective, last_best + 1e-9);
  }
  EXPECT_GE(solved, 6);
}

TEST(Search, StartsFromAGivenPlanWithTooManyRoutes) {
  const Instance inst = testing::worked_example();
  SearchOptions opt;
  Solution start;
  start.routes = {{kNoVehicle, {1}}, {kNoVehicle, {2}}, {kNoVehicle, {3}}, {kNoVehicle, {4}}};
  opt.initial = start;
  const SearchResult r = run_search(inst, opt, 50);
  ASSERT_TRUE(r.best);
  EXPECT_NEAR(evaluate(inst, *r.best).ot, 31.9333333333, 1e-6);
}

TEST(Search, SaysClearlyWhenNoPlanExists) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.vehicles = {{"v1", 1, 2}};  // three walking users, two normal seats, one trip
  const Instance inst = io::build_instance(spec);
  SearchOptions opt;
  const SearchResult r = run_search(inst, opt, 30);
  EXPECT_FALSE(r.best);
  EXPECT_EQ(r.status, Status::NoSolution);
  EXPECT_GT(r.unassigned, 0);
}

}  // namespace
}  // namespace nctd

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

// Against the exhaustive solver on tiny random instances: the search finds the
// optimum (these are small enough that 200 iterations must get there) and says
// "no solution" exactly when none exists.

TEST(Search, MatchesExhaustiveOptimumOnTinyInstances) {
  int feasible = 0, infeasible = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 3 + static_cast<int>(seed % 4);  // 3..6
    ro.vehicles = 2 + static_cast<int>(seed % 2);
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    const testing::ExhaustiveResult exact = testing::solve_exhaustive(inst);
    SearchOptions opt;
    opt.seed = seed;
    const SearchResult r = run_search(inst, opt, 200);
    ASSERT_EQ(r.best.has_value(), exact.best.has_value()) << "seed " << seed;
    if (!exact.best) {
      ++infeasible;
      continue;
    }
    ++feasible;
    EXPECT_NEAR(r.objective, exact.objective, 1e-6) << "seed " << seed;
  }
  EXPECT_GE(feasible, 10);
  EXPECT_GE(infeasible, 1);
}

// A regression: with a cost per used vehicle (Solomon days imported with
// --objective vehicles-distance, route costs near 1e4) the tie-breaker's
// change of the squares was the rounding of two squares (1e-8, above
// kCostEps), equal moves looked improving both ways, and the local search
// cycled: `--max-iterations 2` never returned. An iteration budget must now
// run out well before the guarding time limit.
TEST(Search, ACostPerVehicleDoesNotMakeTheLocalSearchCycle) {
  for (const char* file : {"C101.txt", "R101.txt"}) {
    io::VrptwRequest request;
    request.path = std::string(NCTD_TEST_DATA) + "/vrptw/" + file;
    request.objective = io::VrptwObjective::VehiclesThenDistance;
    const Instance inst = io::build_instance(io::import_vrptw(request));
    for (uint64_t seed : {1, 2}) {
      SearchOptions opt;
      opt.seed = seed;
      const auto t0 = std::chrono::steady_clock::now();
      const SearchResult r = run_search(inst, opt, 100, 30);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_EQ(r.iterations, 100) << file << " seed " << seed;
      EXPECT_LT(wall, 15) << file << " seed " << seed;
      ASSERT_TRUE(r.best) << file;
      EXPECT_TRUE(evaluate(inst, *r.best).feasible) << file;
    }
  }
}

// The local search's backstop against cycles: a run applies at most its move
// budget, where the same descent without it applies more.
TEST(Search, LocalSearchStopsAtItsMoveBudget) {
  testing::RandomInstanceOptions ro;
  ro.users = 30;
  ro.vehicles = 30;
  ro.horizon = 120;
  const Instance inst = io::build_instance(testing::random_instance_spec(4, ro));
  const SegmentModel model(inst);
  const Neighbours nb(inst, 8);
  auto applied = [](const LocalSearch& ls) {
    long n = 0;
    for (const auto& op : ls.operators()) n += op->counters.applied;
    return n;
  };
  std::vector<Route> alone;  // every user on a vehicle of its own: much to merge
  for (int u = 1; u <= inst.num_users(); ++u) alone.push_back({u - 1, {u}});
  SearchState free_run(model), capped(model);
  free_run.load(alone);
  capped.load(alone);
  LocalSearch unlimited(nb), limited(nb);
  unlimited.run(free_run, {}, [] { return false; });
  ASSERT_GT(applied(unlimited), 5);
  limited.set_move_budget(5);
  limited.run(capped, {}, [] { return false; });
  EXPECT_EQ(applied(limited), 5);
  EXPECT_NO_THROW(capped.check_consistency());
}

}  // namespace
}  // namespace nctd
