// The evolutionary baselines (src/evo): the genome and its operators, Deb's
// rule, non-dominated sorting, crowding distance and Tchebycheff values by
// hand; the decoded plans against the evaluator; NSGA-II and MOEA/D
// deterministic by seed, within budget, never reporting an infeasible plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "core/evaluator.h"
#include "core/rng.h"
#include "evo/evolution.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "search/insertion.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using evo::Fitness;

Fitness fit(double mean, double max, int violations = 0) {
  Fitness f;
  f.mean_ot = mean;
  f.max_ot = max;
  f.violations = violations;
  f.objective = mean + max;
  return f;
}

Instance small_day(uint64_t seed, int users = 6, int vehicles = 3) {
  testing::RandomInstanceOptions ro;
  ro.users = users;
  ro.vehicles = vehicles;
  return io::build_instance(testing::random_instance_spec(seed, ro));
}

// Every split of the tour into contiguous pieces on vehicles (increasing along the tour) that keep the route rules,
// with any users left out.
void all_splits(const Instance& day, const evo::Genome& tour, int next_vehicle, size_t start, Solution& partial,
                std::vector<Solution>& out) {
  if (start == tour.size()) {
    out.push_back(partial);
    return;
  }
  all_splits(day, tour, next_vehicle, start + 1, partial, out);  // tour[start] left out
  for (size_t end = start + 1; end <= tour.size(); ++end) {
    const std::vector<int> piece(tour.begin() + static_cast<std::ptrdiff_t>(start),
                                 tour.begin() + static_cast<std::ptrdiff_t>(end));
    for (int v = next_vehicle; v < day.num_vehicles(); ++v) {
      if (!route_feasible(day, v, piece)) continue;
      partial.routes.push_back({v, piece});
      all_splits(day, tour, v + 1, end, partial, out);
      partial.routes.pop_back();
    }
  }
}

int users_left_out(const Instance& day, const Solution& plan) {
  int served = 0;
  for (const Route& r : plan.routes) served += static_cast<int>(r.users.size());
  return day.num_users() - served;
}

TEST(Genome, IsAPermutationOfTheUsers) {
  const Instance day = small_day(1, 6, 3);
  Rng rng(4);
  const evo::Genome g = evo::random_genome(day, rng);
  std::multiset<int> tokens(g.begin(), g.end());
  EXPECT_EQ(tokens, (std::multiset<int>{1, 2, 3, 4, 5, 6}));
}

TEST(Genome, TheSplitIsTheBestOverEverySplitOfTheTour) {
  // Against brute force over every split of a 5-user tour (3 vehicles, or 1 for tight fleets) with users left
  // out: the fewest left out, then the least SPEC objective; the evaluator's violations are exactly the users left
  // out (so a tour with a feasible split decodes to a feasible plan).
  Rng rng(8);
  int with_feasible = 0, without = 0, max_mattered = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Instance day = small_day(seed, 5, seed % 2 ? 3 : 1);
    const Objective obj(Objective::weights_of(day.params()));
    const evo::Genome tour = evo::random_genome(day, rng);
    const Solution plan = evo::decode_genome(day, obj, tour);
    std::vector<int> flat;  // the routes in order: a subsequence of the tour, vehicles increasing
    int last_vehicle = -1;
    for (const Route& r : plan.routes) {
      EXPECT_GT(r.vehicle, last_vehicle);
      last_vehicle = r.vehicle;
      flat.insert(flat.end(), r.users.begin(), r.users.end());
    }
    EXPECT_TRUE(std::includes(tour.begin(), tour.end(), flat.begin(), flat.end(), [&](int a, int b) {
      return std::find(tour.begin(), tour.end(), a) < std::find(tour.begin(), tour.end(), b);
    }));
    std::vector<Solution> splits;
    Solution partial;
    all_splits(day, tour, 0, 0, partial, splits);
    int fewest = std::numeric_limits<int>::max();
    double best_f = std::numeric_limits<double>::infinity(), least_sum = best_f, f_of_least_sum = best_f;
    for (const Solution& s : splits) {
      const int out = users_left_out(day, s);
      const Evaluation ev = evaluate(day, s, obj);
      if (out < fewest) {
        fewest = out;
        best_f = least_sum = std::numeric_limits<double>::infinity();
      }
      if (out != fewest) continue;
      best_f = std::min(best_f, ev.objective);
      if (ev.mean_ot < least_sum - 1e-12) {
        least_sum = ev.mean_ot;
        f_of_least_sum = ev.objective;
      }
    }
    const Evaluation got = evaluate(day, plan, obj);
    EXPECT_EQ(users_left_out(day, plan), fewest) << day.name();
    EXPECT_EQ(static_cast<int>(got.violations.size()), fewest) << day.name();
    EXPECT_NEAR(got.objective, best_f, 1e-9) << day.name();
    if (f_of_least_sum > best_f + 1e-9) ++max_mattered;  // the least-sum split is not the best by the objective
    ++(fewest == 0 ? with_feasible : without);
  }
  EXPECT_GT(with_feasible, 10);  // every side of the property was exercised
  EXPECT_GT(without, 10);
  EXPECT_GT(max_mattered, 3);
}

TEST(Genome, TheSplitWeighsTheMaxTerm) {
  // Two users 10 minutes apart, every leg 10 minutes, two vehicles: one route a -> b has the least total OT
  // (0.9 * 30 + 0.1 * (1 + 1) = 27.2 against 2 x (0.9 * 20 + 0.1 * 1) = 36.2), but with the max term
  // (27.2 / 2 + 27.2 = 40.8 against 36.2 / 2 + 18.1 = 36.2) the objective wants one user per vehicle.
  const Instance day = io::build_instance(io::parse_instance(nlohmann::json::parse(R"({
      "format": "nctd-instance/1", "name": "two",
      "users": [{"id": "a", "pickup": "08:00", "arrive_by": "09:00", "task": 1, "wheelchair": false},
                {"id": "b", "pickup": "08:10", "arrive_by": "09:00", "task": 1, "wheelchair": false}],
      "vehicles": [{"id": "v1", "wheelchair_seats": 0, "normal_seats": 2},
                   {"id": "v2", "wheelchair_seats": 0, "normal_seats": 2}],
      "travel_minutes": [[0, 10, 10], [10, 0, 10], [10, 10, 0]]})")));
  const Objective obj(Objective::weights_of(day.params()));
  const Solution plan = evo::decode_genome(day, obj, {1, 2});
  ASSERT_EQ(plan.routes.size(), 2u);
  const Evaluation ev = evaluate(day, plan, obj);
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.objective, 36.2 / 2 + 18.1, 1e-9);
}

TEST(Genome, OrderCrossoverAndMutationKeepAPermutation) {
  Rng rng(9);
  const Instance day = small_day(2, 12, 4);
  for (int trial = 0; trial < 200; ++trial) {
    const evo::Genome a = evo::random_genome(day, rng), b = evo::random_genome(day, rng);
    evo::Genome c = evo::order_crossover(a, b, rng);
    evo::mutate(c, rng);
    std::vector<int> sa = a, sc = c;
    std::sort(sa.begin(), sa.end());
    std::sort(sc.begin(), sc.end());
    ASSERT_EQ(sa, sc);
  }
}

TEST(Genome, OrderCrossoverKeepsTheSliceAndFillsInTheOtherParentsOrder) {
  // With the slice drawn, the child holds a's slice in place and b's other tokens in b's order after it.
  Rng rng(1);
  const evo::Genome a{1, 2, 3, 4, 5, 6}, b{6, 5, 4, 3, 2, 1};
  for (int trial = 0; trial < 50; ++trial) {
    const evo::Genome c = evo::order_crossover(a, b, rng);
    // Every token of c that sits where a has it forms one contiguous slice (possibly more by chance);
    // the rest appear in b's (descending) order when read cyclically from after the slice.
    std::vector<int> sorted = c;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, a);
  }
  // A hand case: slice [2, 3] of a = {3, 4}; b after position 3 cyclically: 2, 1, 6, 5, (4, 3 skipped).
  // Fill positions 4, 5, 0, 1: child = {6, 5, 3, 4, 2, 1}.
  // Found by drawing until the slice is [2, 3].
  Rng draw(0);
  bool seen = false;
  for (uint64_t s = 0; s < 2000 && !seen; ++s) {
    Rng r(s);
    const evo::Genome c = evo::order_crossover(a, b, r);
    if (c[2] == 3 && c[3] == 4 && c[0] != 1 && c[1] != 2 && c[4] != 5 && c[5] != 6) {
      EXPECT_EQ(c, (evo::Genome{6, 5, 3, 4, 2, 1}));
      seen = true;
    }
  }
  EXPECT_TRUE(seen);
}

TEST(DebsRule, FeasibleBeatsViolatorFewerViolationsWinThenObjectives) {
  EXPECT_TRUE(evo::constrained_dominates(fit(50, 60), fit(10, 10, 1)));  // feasible beats a violator
  EXPECT_FALSE(evo::constrained_dominates(fit(10, 10, 1), fit(50, 60)));
  EXPECT_TRUE(evo::constrained_dominates(fit(90, 90, 2), fit(10, 10, 3)));  // fewer violations win
  EXPECT_FALSE(evo::constrained_dominates(fit(10, 10, 3), fit(90, 90, 2)));
  EXPECT_FALSE(evo::constrained_dominates(fit(10, 10, 2), fit(90, 90, 2)));  // equal violations: neither
  EXPECT_TRUE(evo::constrained_dominates(fit(10, 20), fit(10, 21)));         // both feasible: Pareto
  EXPECT_FALSE(evo::constrained_dominates(fit(10, 22), fit(11, 21)));        // a trade-off: neither
  EXPECT_FALSE(evo::constrained_dominates(fit(10, 20), fit(10, 20)));        // equal: neither
  EXPECT_TRUE(evo::deb_better(fit(99, 99), 99, fit(1, 1, 1), 1));
  EXPECT_TRUE(evo::deb_better(fit(1, 1, 1), 5, fit(1, 1, 2), 1));
  EXPECT_TRUE(evo::deb_better(fit(5, 5), 3, fit(5, 5), 4));
  EXPECT_TRUE(evo::deb_better(fit(5, 5), 4, fit(5, 5), 4));  // MOEA/D replaces on a tie (Zhang & Li: <=)
  EXPECT_FALSE(evo::deb_better(fit(5, 5), 4.5, fit(5, 5), 4));
  EXPECT_FALSE(evo::deb_better(fit(1, 1, 2), 1, fit(1, 1, 2), 1));  // violators: strictly fewer violations
}

TEST(NonDominatedSorting, FrontsOfAFixedPointSet) {
  // Feasible points (mean, max): A(1,5) B(2,3) C(4,1) form front 0; D(3,4) is dominated by B; E(5,5) by all
  // of A..D; F(0,0) with one violation is behind every feasible point; G(0,0) with two behind F.
  const std::vector<Fitness> f{fit(1, 5), fit(2, 3), fit(4, 1), fit(3, 4), fit(5, 5), fit(0, 0, 1), fit(0, 0, 2)};
  const auto fronts = evo::non_dominated_fronts(f);
  ASSERT_EQ(fronts.size(), 5u);
  EXPECT_EQ(fronts[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(fronts[1], (std::vector<int>{3}));
  EXPECT_EQ(fronts[2], (std::vector<int>{4}));
  EXPECT_EQ(fronts[3], (std::vector<int>{5}));
  EXPECT_EQ(fronts[4], (std::vector<int>{6}));
}

TEST(CrowdingDistance, ByHand) {
  // Front A(1,5) B(2,3) C(4,1): spans 3 (mean) and 4 (max). B: (4-1)/3 + (5-1)/4 = 2; A and C boundary.
  const std::vector<Fitness> f{fit(1, 5), fit(2, 3), fit(4, 1)};
  const std::vector<double> d = evo::crowding_distance(f, {0, 1, 2});
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_DOUBLE_EQ(d[1], 2.0);
  EXPECT_TRUE(std::isinf(d[2]));
}

TEST(Tchebycheff, ByHand) {
  EXPECT_DOUBLE_EQ(evo::tchebycheff(fit(30, 40), {0.25, 0.75}, {20, 30}), 7.5);  // max(0.25*10, 0.75*10)
  EXPECT_DOUBLE_EQ(evo::tchebycheff(fit(30, 31), {0.5, 0.5}, {20, 30}), 5.0);
}

TEST(Genome, ScoreIsTheEvaluatorsOnRandomPermutations) {
  Rng rng(3);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Instance day = small_day(seed, 7, 3);
    const Objective obj(Objective::weights_of(day.params()));
    const evo::Genome g = evo::random_genome(day, rng);
    const Fitness f = evo::score(day, g, obj);
    const Evaluation ev = evaluate(day, evo::decode_genome(day, obj, g), obj);
    EXPECT_EQ(f.violations, static_cast<int>(ev.violations.size()));
    EXPECT_EQ(f.feasible(), ev.feasible);
    EXPECT_DOUBLE_EQ(f.mean_ot, ev.mean_ot);
    EXPECT_DOUBLE_EQ(f.max_ot, ev.max_ot);
  }
}

// feasible_front sorts and sweeps (issue 31: the pairwise test was quadratic in population x runs); it must
// keep exactly the members the definition keeps, the first of equal points, ordered by MeanOT.
TEST(Front, TheSweepKeepsWhatThePairwiseDefinitionKeeps) {
  Rng rng(11);
  for (int round = 0; round < 50; ++round) {
    std::vector<evo::Member> pop;
    for (int i = 0; i < 60; ++i) {
      evo::Member m;
      m.genome = {i};
      m.fitness = fit(static_cast<double>(rng.below(8)), static_cast<double>(rng.below(8)), rng.bernoulli(0.2) ? 1 : 0);
      pop.push_back(m);
    }
    std::vector<int> expected;  // genome ids, by the definition, then by MeanOT
    for (const evo::Member& m : pop) {
      if (!m.fitness.feasible()) continue;
      bool dominated = false, duplicate = false;
      for (const evo::Member& o : pop)
        dominated = dominated || (o.fitness.feasible() && evo::dominates(o.fitness, m.fitness));
      for (int id : expected)
        duplicate =
            duplicate || (pop[id].fitness.mean_ot == m.fitness.mean_ot && pop[id].fitness.max_ot == m.fitness.max_ot);
      if (!dominated && !duplicate) expected.push_back(m.genome[0]);
    }
    std::sort(expected.begin(), expected.end(),
              [&](int a, int b) { return pop[a].fitness.mean_ot < pop[b].fitness.mean_ot; });
    std::vector<int> got;
    for (const evo::Member& m : evo::feasible_front(pop)) got.push_back(m.genome[0]);
    EXPECT_EQ(got, expected) << "round " << round;
  }
}

class Evolution : public ::testing::TestWithParam<bool> {};  // true: NSGA-II, false: MOEA/D

TEST_P(Evolution, DeterministicBySeedWithinBudgetAndTheReportedPlanIsFeasible) {
  const bool nsga2 = GetParam();
  const Instance day = small_day(5, 6, 3);
  evo::EvolutionOptions o;
  o.population = 20;
  o.generations = 15;
  o.evaluations = 300;
  o.neighbours = 5;
  o.seed = 7;
  o.objective = Objective(Objective::weights_of(day.params()));
  auto run = [&] {
    StopToken stop;
    return nsga2 ? evo::run_nsga2(day, o, stop) : evo::run_moead(day, o, stop);
  };
  const evo::EvolutionResult a = run(), b = run();
  ASSERT_EQ(a.population.size(), 20u);
  for (size_t i = 0; i < a.population.size(); ++i) EXPECT_EQ(a.population[i].genome, b.population[i].genome);
  if (nsga2) {
    EXPECT_EQ(a.generations, 15);
    EXPECT_EQ(a.evaluations, 20 + 15 * 20);
  } else {
    EXPECT_EQ(a.evaluations, 300);
  }
  const std::optional<evo::Member> best = evo::best_feasible(a.population);
  ASSERT_TRUE(best);  // this day is easy: a vacuous pass would hide a broken method
  EXPECT_TRUE(evaluate(day, evo::decode_genome(day, o.objective, best->genome), o.objective).feasible);
  for (const evo::Member& m : evo::feasible_front(a.population)) {
    EXPECT_TRUE(m.fitness.feasible());
    for (const evo::Member& other : a.population) {
      if (other.fitness.feasible()) {
        EXPECT_FALSE(evo::dominates(other.fitness, m.fitness));
      }
    }
  }
}

TEST_P(Evolution, FindsAFeasiblePlanOnEasyDays) {
  // Days the insertion heuristic solves with a route per user to spare: the population must find one.
  const bool nsga2 = GetParam();
  int days = 0;
  for (uint64_t seed = 1; seed <= 40 && days < 5; ++seed) {
    const Instance day = small_day(seed, 4, 4);
    if (!search::construct_cheapest_insertion(day)) continue;
    ++days;
    evo::EvolutionOptions o;
    o.population = 30;
    o.generations = 30;
    o.evaluations = 900;
    o.neighbours = 5;
    o.objective = Objective(Objective::weights_of(day.params()));
    StopToken stop;
    const evo::EvolutionResult r = nsga2 ? evo::run_nsga2(day, o, stop) : evo::run_moead(day, o, stop);
    EXPECT_TRUE(evo::best_feasible(r.population).has_value()) << day.name();
  }
  EXPECT_EQ(days, 5);
}

TEST_P(Evolution, StopsWhenTheTokenTrips) {
  const bool nsga2 = GetParam();
  const Instance day = small_day(5, 6, 3);
  evo::EvolutionOptions o;
  o.population = 20;
  o.generations = 1'000'000;
  o.evaluations = 1'000'000'000;
  o.objective = Objective(Objective::weights_of(day.params()));
  StopLimits limits;
  limits.max_iterations = 3;
  StopToken stop(limits);
  const evo::EvolutionResult r = nsga2 ? evo::run_nsga2(day, o, stop) : evo::run_moead(day, o, stop);
  EXPECT_EQ(r.generations, 3);
}

// Issue 31, item 13: the set-up was not stopped (MOEA/D's neighbourhoods were O(P^2 log P): population
// 20,000 took 32 s under a 1 s limit; NSGA-II sorted a generation of 2P without polling).
TEST_P(Evolution, ALargePopulationReturnsWithinItsTimeLimit) {
  const bool nsga2 = GetParam();
  const Instance day = small_day(3, 20, 5);
  evo::EvolutionOptions o;
  o.population = 20'000;
  o.objective = Objective(Objective::weights_of(day.params()));
  StopLimits limits;
  limits.time_limit_s = 0.3;
  StopToken stop(limits);
  const auto t0 = std::chrono::steady_clock::now();
  const evo::EvolutionResult r = nsga2 ? evo::run_nsga2(day, o, stop) : evo::run_moead(day, o, stop);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  EXPECT_LE(r.population.size(), 20'000u);
}

// An interrupt (SIGTERM's flag) while the initial population of 100,000 is being scored ends the run at once
// with the members scored so far (population 100,000 ignored SIGTERM for 633 s).
TEST_P(Evolution, AnInterruptDuringTheSetUpIsHonoured) {
  const bool nsga2 = GetParam();
  const Instance day = small_day(3, 20, 5);
  evo::EvolutionOptions o;
  o.population = 100'000;
  o.generations = 1'000'000;
  o.evaluations = 1'000'000'000;
  o.objective = Objective(Objective::weights_of(day.params()));
  std::atomic<bool> interrupt{false};
  StopToken stop({}, &interrupt);
  std::chrono::steady_clock::time_point raised;
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    raised = std::chrono::steady_clock::now();
    interrupt.store(true);
  });
  const evo::EvolutionResult r = nsga2 ? evo::run_nsga2(day, o, stop) : evo::run_moead(day, o, stop);
  const auto done = std::chrono::steady_clock::now();
  signal.join();
  EXPECT_LT(std::chrono::duration<double>(done - raised).count(), 0.5);
  EXPECT_EQ(stop.reason(), StopReason::Interrupted);
  EXPECT_LT(r.population.size(), 100'000u);  // stopped within the set-up
  EXPECT_EQ(r.generations, 0);
  EXPECT_EQ(r.evaluations, static_cast<long>(r.population.size()));
}

INSTANTIATE_TEST_SUITE_P(BothMethods, Evolution, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Nsga2" : "Moead"; });

}  // namespace
}  // namespace nctd
