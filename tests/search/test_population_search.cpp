// The population search (issue 30): the penalised state against the
// evaluator (a route breaks nothing exactly when the evaluator finds it
// feasible, and then has its OT), every move's penalised delta against a full
// re-pricing, the broken-pairs distance by hand, the route exchange's child,
// and the method end to end (optimum by enumeration, determinism, time limit).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "search/crossover.h"
#include "search/hgs.h"
#include "search/penalised_ls.h"
#include "search/penalised_state.h"
#include "search/population.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;

Instance random_day(uint64_t seed, int users, int vehicles) {
  testing::RandomInstanceOptions o;
  o.users = users;
  o.vehicles = vehicles;
  o.incompatible_pairs = users / 3;
  return io::build_instance(testing::random_instance_spec(seed, o));
}

// A random plan with every user routed, one list per vehicle slot.
std::vector<std::vector<int>> random_slots(const Instance& inst, Rng& rng) {
  std::vector<std::vector<int>> slots(inst.num_vehicles());
  for (int u = 1; u <= inst.num_users(); ++u) {
    const int k = inst.fixed_vehicle(u) >= 0 ? inst.fixed_vehicle(u) : static_cast<int>(rng.below(slots.size()));
    slots[k].insert(slots[k].begin() + static_cast<std::ptrdiff_t>(rng.below(slots[k].size() + 1)), u);
  }
  return slots;
}

Solution as_solution(const std::vector<std::vector<int>>& slots) {
  Solution sol;
  for (int k = 0; k < static_cast<int>(slots.size()); ++k)
    if (!slots[k].empty()) sol.routes.emplace_back(k, slots[k]);
  return sol;
}

TEST(PenalisedState, NoViolationExactlyWhenTheEvaluatorFindsTheRouteFeasible) {
  int feasible_routes = 0, infeasible_routes = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Instance inst = random_day(seed, 8, 3);
    const SegmentModel model(inst);
    PenalisedState s(model, Penalties{});
    Rng rng(seed);
    const auto slots = random_slots(inst, rng);
    s.load(slots);
    s.check_consistency();
    for (int k = 0; k < s.num_slots(); ++k) {
      if (slots[k].empty()) continue;
      Solution one;
      one.routes.emplace_back(k, slots[k]);
      const Evaluation ev = evaluate(inst, one);
      // Cover violations (the other users) aside, the route's own rules.
      bool route_ok = true;
      for (const Violation& v : ev.violations)
        if (v.vehicle == k) route_ok = false;
      EXPECT_EQ(s.violations(k).none(), route_ok) << "seed " << seed << " slot " << k;
      if (route_ok) {
        EXPECT_NEAR(s.ot(k), ev.routes[0].ot, 1e-9);
        ++feasible_routes;
      } else {
        EXPECT_GT(s.violations(k).price(Penalties{}), 0);
        ++infeasible_routes;
      }
    }
    const Evaluation whole = evaluate(inst, as_solution(slots));
    EXPECT_EQ(s.feasible(), whole.feasible);
    if (whole.feasible) {
      EXPECT_NEAR(s.objective(), whole.objective, 1e-9);
    }
  }
  EXPECT_GT(feasible_routes, 10);  // both kinds were exercised
  EXPECT_GT(infeasible_routes, 10);
}

TEST(PenalisedState, EveryMoveDeltaIsTheChangeOfAFullRepricing) {
  long checked = 0, pruned = 0;
  for (uint64_t seed = 1; seed <= 25; ++seed) {
    const Instance inst = random_day(seed, 9, 4);
    const SegmentModel model(inst);
    const Penalties pen{0.7, 3.1, 5.3};
    Rng rng(seed * 7);
    PenalisedState s(model, pen);
    s.load(random_slots(inst, rng));
    Plan plans[PenalisedLocalSearch::kMaxPairMoves];
    for (int trial = 0; trial < 60; ++trial) {
      const int u = 1 + static_cast<int>(rng.below(inst.num_users()));
      const int v = 1 + static_cast<int>(rng.below(inst.num_users()));
      const int count = PenalisedLocalSearch::pair_moves(s, u, v, plans);
      if (count == 0) continue;
      const Plan& plan = plans[rng.below(count)];
      const PenalisedMove m = s.evaluate(plan);
      if (!m.valid) continue;
      // The lower bound refuses only moves that do not improve.
      const PenalisedMove bounded = s.evaluate(plan, true);
      if (!bounded.valid) {
        EXPECT_FALSE(improves(m));
        ++pruned;
      } else {
        EXPECT_EQ(bounded.delta, m.delta);
      }
      const double before = s.cost();
      double squares_before = 0, squares_after = 0;
      for (int k = 0; k < s.num_slots(); ++k) squares_before += s.ot(k) * s.ot(k);
      s.apply(plan);
      s.check_consistency();
      PenalisedState fresh(model, pen);  // the plan priced from scratch
      fresh.load(s.slot_users());
      for (int k = 0; k < s.num_slots(); ++k) squares_after += fresh.ot(k) * fresh.ot(k);
      EXPECT_NEAR(fresh.cost() - before, m.delta, 1e-7) << "seed " << seed << " trial " << trial;
      EXPECT_NEAR(squares_after - squares_before, m.balance, 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
  EXPECT_GT(pruned, 5);  // the bound was exercised (more in the next test, from local optima)
}

// Small days where every user neighbours every other, and larger ones with
// short neighbour lists, where only the work-list brings a user back (a
// review found descents ending beside an improving move of the route that
// became the max: 3 of 60 such days, before the new max route was queued).
TEST(PenalisedLocalSearch, DescendsToAPlanNoPairMoveImproves) {
  long pruned = 0;
  for (uint64_t seed = 1; seed <= 70; ++seed) {
    const bool small = seed <= 10;
    const Instance inst = small ? random_day(seed, 12, 4) : random_day(seed, 60, 12);
    const SegmentModel model(inst);
    const Neighbours nb(inst, small ? 20 : 5);
    PenalisedState s(model, Penalties{1, 10, 10});
    Rng rng(seed);
    s.load(random_slots(inst, rng));
    const double start = s.cost();
    PenalisedLocalSearch ls(nb);
    ls.run(s, rng, {});
    s.check_consistency();
    EXPECT_LE(s.cost(), start + 1e-9);
    Plan plans[PenalisedLocalSearch::kMaxPairMoves];
    for (int u = 1; u <= inst.num_users(); ++u)
      for (int v : nb.of(u)) {
        const int count = PenalisedLocalSearch::pair_moves(s, u, v, plans);
        for (int m = 0; m < count; ++m) {
          EXPECT_FALSE(improves(s.evaluate(plans[m]))) << u << " " << v << " " << m;
          pruned += !s.evaluate(plans[m], true).valid && s.evaluate(plans[m]).valid;
        }
      }
  }
  EXPECT_GT(pruned, 100);  // the bound was exercised
}

TEST(Population, BrokenPairsDistanceByHand) {
  const Instance inst = random_day(1, 4, 2);
  const SegmentModel model(inst);
  PenalisedState s(model, Penalties{});
  s.load({{1, 2}, {3, 4}});
  const Individual a = Individual::of(s);
  s.load({{1, 2}, {4, 3}});
  const Individual b = Individual::of(s);
  s.load({{3, 1}, {2, 4}});
  const Individual c = Individual::of(s);
  EXPECT_EQ(broken_pairs_distance(a, a), 0);
  // a vs b: 3 -> 4 reversed is the same pair (4's successor in a is 0, its predecessor in b... ) see below.
  // user 1: succ 2 in both; 2: succ 0 both; 3: succ 4 in a, pred 4 in b: kept; 4: succ 0 in a, succ 3 / pred 0
  // in b: 0 is 4's predecessor in b, kept; 3 starts no route in a. 4 starts b's route but not a's: no count
  // (the rule counts a route start of a that b lacks). Distance 0.
  EXPECT_EQ(broken_pairs_distance(a, b), 0);
  // a vs c: 1: succ 2 in a; in c succ 0, pred 3: broken. 2: succ 0 in a; c succ 4, pred 0: kept.
  // 3: succ 4; c succ 1, pred 0: broken. 4: succ 0; c succ 0: kept. Starts of a: 1 (c: pred 3, succ 0 -> no,
  // b.succ == 0), 3 (c: pred 0) -> none. 2 of 4.
  EXPECT_DOUBLE_EQ(broken_pairs_distance(a, c), 0.5);
}

TEST(Crossover, ChildAndMissingCoverEveryUserOnce) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const Instance inst = random_day(seed, 15, 5);
    const SegmentModel model(inst);
    PenalisedState s(model, Penalties{});
    Rng rng(seed);
    s.load(random_slots(inst, rng));
    const Individual a = Individual::of(s);
    s.load(random_slots(inst, rng));
    const Individual b = Individual::of(s);
    std::vector<int> missing;
    const auto child = selective_route_exchange(inst, a, b, rng, missing);
    std::vector<int> seen(inst.num_users() + 1, 0);
    for (const auto& r : child)
      for (int u : r) ++seen[u];
    for (int u : missing) ++seen[u];
    for (int u = 1; u <= inst.num_users(); ++u) EXPECT_EQ(seen[u], 1) << "seed " << seed << " user " << u;
    const Neighbours nb(inst, 5);
    s.load(child, true);
    insert_missing(s, nb, missing);
    s.check_consistency();
    for (int u = 1; u <= inst.num_users(); ++u) EXPECT_GE(s.slot_of(u), 0);
  }
}

SearchResult run_hgs(const Instance& inst, uint64_t seed, long iterations, double seconds = 60) {
  PopulationSearchOptions opt;
  opt.seed = seed;
  StopToken stop({.time_limit_s = seconds, .max_iterations = iterations});
  return solve_population_search(inst, opt, stop);
}

TEST(PopulationSearch, FindsWorkedExampleOptimum) {
  const Instance inst = testing::worked_example();
  const SearchResult r = run_hgs(inst, 1, 200);
  ASSERT_TRUE(r.best);
  const Evaluation ev = evaluate(inst, *r.best);
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.ot, 31.9333333333, 1e-6);
  EXPECT_EQ(r.best->method, "hgs");
}

TEST(PopulationSearch, FindsTheOptimumOfSmallDaysByEnumeration) {
  int compared = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const Instance inst = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(inst);
    const SearchResult r = run_hgs(inst, seed, 300);
    if (!ex.best) {
      EXPECT_FALSE(r.best) << "seed " << seed;
      continue;
    }
    ASSERT_TRUE(r.best) << "seed " << seed;
    const Evaluation ev = evaluate(inst, *r.best);
    EXPECT_TRUE(ev.feasible);
    EXPECT_NEAR(ev.objective, ex.objective, 1e-6) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 4);
}

// A route pool that records what the search offers and answers with a set plan.
class RecordingPool : public RoutePoolSolver {
 public:
  RecordingPool(const Instance& inst, std::optional<Solution> answer) : inst_(inst), answer_(std::move(answer)) {}
  // Every offered route must keep every rule on some vehicle: its one-route plan misses the others' users, no more.
  void add(const std::vector<int>& route) override {
    bool keeps = false;
    for (int k = 0; k < inst_.num_vehicles() && !keeps; ++k) {
      Solution one;
      one.routes.emplace_back(k, route);
      const Evaluation ev = evaluate(inst_, one);
      keeps = std::all_of(ev.violations.begin(), ev.violations.end(),
                          [](const Violation& v) { return v.kind == ViolationKind::Uncovered; });
    }
    if (!keeps) ++broken;
    ++added;
  }
  size_t size() const override { return static_cast<size_t>(added); }
  std::optional<Solution> solve(const Solution& best, StopToken&) override {
    ++calls;
    last_best = best;
    return answer_;
  }
  long added = 0, broken = 0, calls = 0;
  std::optional<Solution> last_best;

 private:
  const Instance& inst_;
  std::optional<Solution> answer_;
};

TEST(PopulationSearch, PoolsTheRoutesItSeesAndEducatesThePoolsPlan) {
  // The pool knows the optimum: whether the search finds it or takes the pool's plan, the answer is optimal.
  int asked = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Instance inst = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(inst);
    if (!ex.best) continue;
    auto pool = std::make_shared<RecordingPool>(inst, ex.best);
    PopulationSearchOptions opt;
    opt.seed = seed;
    opt.route_pool = pool;
    opt.recombine_after = 1;
    StopToken stop({.max_iterations = 40});
    const SearchResult r = solve_population_search(inst, opt, stop);
    ASSERT_TRUE(r.best);
    EXPECT_GT(pool->added, 0) << "seed " << seed;
    EXPECT_EQ(pool->broken, 0) << "seed " << seed;
    EXPECT_NEAR(evaluate(inst, *r.best).objective, ex.objective, 1e-9) << "seed " << seed;
    if (pool->calls > 0) {
      ++asked;
      ASSERT_TRUE(pool->last_best);
      EXPECT_TRUE(evaluate(inst, *pool->last_best).feasible);  // the warm start is a plan that keeps every rule
    }
  }
  EXPECT_GE(asked, 2);
}

TEST(PopulationSearch, APoolThatFindsNothingChangesNoDecision) {
  // The pool is only asked; a search whose pool answers nothing follows the same trajectory as one without.
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  auto pool = std::make_shared<RecordingPool>(inst, std::nullopt);
  PopulationSearchOptions with;
  with.seed = 3;
  with.route_pool = pool;
  with.recombine_after = 5;
  StopToken a({.max_iterations = 120});
  const SearchResult ra = solve_population_search(inst, with, a);
  const SearchResult rb = run_hgs(inst, 3, 120);
  ASSERT_TRUE(ra.best && rb.best);
  EXPECT_GT(pool->calls, 0);
  EXPECT_EQ(ra.best->routes, rb.best->routes);
}

TEST(PopulationSearch, SameSeedSameBudgetSamePlan) {
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  const SearchResult a = run_hgs(inst, 5, 150), b = run_hgs(inst, 5, 150);
  ASSERT_TRUE(a.best && b.best);
  if (a.best) {
    EXPECT_EQ(a.best->routes, b.best->routes);
  }
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(PopulationSearch, IslandsAreDeterministicPerSeedBudgetAndThreads) {
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  auto run = [&](int threads) {
    PopulationSearchOptions opt;
    opt.seed = 3;
    opt.threads = threads;
    opt.epoch = 40;
    StopToken stop({.time_limit_s = 60, .max_iterations = 300});
    return solve_population_search(inst, opt, stop);
  };
  const SearchResult a = run(2), b = run(2), one = run(1);
  ASSERT_TRUE(a.best && b.best && one.best);
  EXPECT_EQ(a.best->routes, b.best->routes);
  EXPECT_EQ(a.iterations, 300);  // the budget is shared out, not multiplied
  EXPECT_EQ(one.iterations, 300);
  EXPECT_TRUE(evaluate(inst, *a.best).feasible);
}

TEST(PopulationSearch, IslandsReportEveryNewBestAsAnImprovement) {
  // A review found the epoch's "improved" read through a pointer into the
  // leading island, whose best the epoch had already overwritten.
  const Instance inst = io::load_instance(std::string(NCTD_TEST_DATA) + "/golden/sakai-sim-30-0003.json");
  int drops = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    PopulationSearchOptions opt;
    opt.seed = seed;
    opt.threads = 2;
    opt.epoch = 10;
    std::vector<ProgressEvent> events;
    opt.on_progress = [&](const ProgressEvent& e) { events.push_back(e); };
    StopToken stop({.time_limit_s = 60, .max_iterations = 400});
    ASSERT_TRUE(solve_population_search(inst, opt, stop).best);
    for (size_t k = 1; k < events.size(); ++k)
      if (events[k].objective < events[k - 1].objective - 1e-9 ||
          (events[k - 1].objective == 0 && events[k].objective > 0)) {
        EXPECT_TRUE(events[k].improved) << "seed " << seed << " event " << k;
        ++drops;
      }
  }
  EXPECT_GT(drops, 0);
}

// A queued request that SIGTERM reaches before it starts: the stop is set
// before the first iteration, and the run still answers with the plan its
// first descent starts from (the construction), for one island and two.
TEST(PopulationSearch, AStopBeforeTheFirstIterationStillAnswers) {
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  for (int threads : {1, 2}) {
    PopulationSearchOptions opt;
    opt.threads = threads;
    const std::atomic<bool> interrupted{true};
    StopToken stop({.time_limit_s = 60}, &interrupted);
    const SearchResult r = solve_population_search(inst, opt, stop);
    ASSERT_TRUE(r.best) << threads << " threads";
    EXPECT_TRUE(evaluate(inst, *r.best).feasible);
    EXPECT_LE(r.iterations, threads);
  }
}

// --max-iterations 0 means the same with one island and two: the first
// iteration runs (a review found two islands ran none and answered nothing).
TEST(PopulationSearch, AZeroIterationBudgetRunsTheFirstIterationWithAnyThreads) {
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  for (int threads : {1, 2}) {
    PopulationSearchOptions opt;
    opt.threads = threads;
    StopToken stop({.time_limit_s = 60, .max_iterations = 0});
    const SearchResult r = solve_population_search(inst, opt, stop);
    EXPECT_EQ(r.iterations, 1) << threads << " threads";
    EXPECT_TRUE(r.best) << threads << " threads";
  }
}

// The descent reports every feasible plan it passes (set_on_feasible): from
// a feasible start, the hook fires before the first move, and after a move
// only when the plan then breaks nothing.
TEST(PenalisedLocalSearch, ReportsTheFeasiblePlansItPasses) {
  const Instance inst = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  const SegmentModel model(inst);
  const Neighbours nb(inst, 8);
  int feasible_start = 0, feasible_ends = 0, calls_when_infeasible = 0, calls = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    std::vector<std::vector<int>> slots(inst.num_vehicles());
    for (int u = 1; u <= inst.num_users(); ++u)  // round robin: windows and seats broken at will
      slots[static_cast<size_t>(rng.below(static_cast<uint64_t>(inst.num_vehicles())))].push_back(u);
    PenalisedState s(model, Penalties{1000, 1000, 1000});  // high: most descents end feasible
    s.load(slots);
    feasible_start += s.feasible() ? 1 : 0;
    PenalisedLocalSearch ls(nb);
    ls.set_on_feasible([&] {
      ++calls;
      if (!s.feasible()) ++calls_when_infeasible;
    });
    ls.run(s, rng, [] { return false; });
    s.check_consistency();
    if (s.feasible()) {
      ++feasible_ends;
      EXPECT_GT(calls, 0) << "seed " << seed;  // its end at least, which it passed
    }
  }
  EXPECT_EQ(calls_when_infeasible, 0);
  EXPECT_GT(feasible_ends, 0);
  EXPECT_EQ(feasible_start, 0);  // random plans break rules: every call came from a move
}

TEST(PopulationSearch, HonoursTimeLimit) {
  const Instance inst = random_day(4, 60, 12);
  const auto t0 = std::chrono::steady_clock::now();
  const SearchResult r = run_hgs(inst, 1, -1, 0.3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 0.3 + 0.25);
  EXPECT_GT(r.iterations, 0);
}

}  // namespace
}  // namespace nctd
