// The torch-free parts of the RL baselines (learn/rl_support.h): Student's t
// against closed forms and table values, the rollout baseline's switch on
// synthetic cost arrays (exactly at the 5 % critical value), POMO's shared
// baseline, and the 8 coordinate augmentations.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "learn/rl_support.h"
#include "support/test_support.h"

namespace nctd::learn {
namespace {

TEST(StudentT, MatchesTheClosedFormsForOneAndTwoDegreesOfFreedom) {
  for (double t : {-30.0, -3.0, -1.0, -0.2, 0.0, 0.5, 1.0, 2.5, 40.0}) {
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-12) << t;             // Cauchy
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-12) << t;  // df = 2
  }
}

TEST(StudentT, MatchesTableQuantiles) {
  // Upper quantiles t_{0.975} and t_{0.95} from standard tables.
  EXPECT_NEAR(student_t_cdf(2.228139, 10), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(1.833113, 9), 0.95, 1e-6);
  EXPECT_NEAR(student_t_cdf(-1.697261, 30), 0.05, 1e-6);
  EXPECT_NEAR(student_t_cdf(1.644854, 1e7), 0.95, 1e-5);  // the normal limit
  EXPECT_THROW(student_t_cdf(1, 0), InputError);
}

// Differences with mean m and sample sd exactly 1 (z has mean 0, sd 1).
std::vector<double> with_differences(const std::vector<double>& baseline, double m) {
  const std::vector<double> z{-1.5, -1.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.5};
  double ss = 0;
  for (double v : z) ss += v * v;
  const double scale = 1 / std::sqrt(ss / (z.size() - 1));
  std::vector<double> c;
  for (size_t i = 0; i < baseline.size(); ++i) c.push_back(baseline[i] + m + z[i] * scale);
  return c;
}

TEST(RolloutBaseline, SwitchesExactlyWhenTheOneSidedTestSaysTheCandidateIsBetter) {
  const std::vector<double> baseline{40, 42, 45, 39, 50, 41, 44, 47, 43, 46};
  const double critical = -1.833113 / std::sqrt(10.0);  // mean difference at t = t_{0.05, 9}
  for (double margin : {0.02, 0.1, 0.5}) {
    const std::vector<double> better = with_differences(baseline, critical - margin);
    const std::vector<double> not_enough = with_differences(baseline, critical + margin);
    EXPECT_TRUE(candidate_replaces_baseline(better, baseline)) << margin;
    EXPECT_FALSE(candidate_replaces_baseline(not_enough, baseline)) << margin;
    EXPECT_LT(paired_t_test_lower(better, baseline).p, 0.05);
    EXPECT_GT(paired_t_test_lower(not_enough, baseline).p, 0.05);
  }
  EXPECT_NEAR(paired_t_test_lower(with_differences(baseline, critical), baseline).p, 0.05, 1e-6);
  // A worse candidate, an equal one, and one lower by the same amount everywhere (sd 0).
  EXPECT_FALSE(candidate_replaces_baseline(with_differences(baseline, 2.0), baseline));
  EXPECT_FALSE(candidate_replaces_baseline(baseline, baseline));
  std::vector<double> uniformly_lower = baseline;
  for (double& c : uniformly_lower) c -= 0.01;
  EXPECT_TRUE(candidate_replaces_baseline(uniformly_lower, baseline));
  EXPECT_THROW(paired_t_test_lower({1.0}, {2.0}), InputError);
  EXPECT_THROW(paired_t_test_lower({1.0, 2.0}, {2.0}), InputError);
}

TEST(RolloutCost, IsTheSpecObjectivePlusThePenaltyPerExtraRouteAndUnroutedUser) {
  const Instance day = testing::worked_example();
  const Objective obj = Objective::of(day);
  Solution plan;  // SPEC §3: v1 a->b, v2 c->d: 31.9333
  plan.routes.push_back({0, {1, 2}});
  plan.routes.push_back({1, {3, 4}});
  RolloutCost c = rollout_cost(day, plan, obj, 10);
  EXPECT_NEAR(c.objective, 31.933333333333, 1e-9);
  EXPECT_NEAR(c.objective, evaluate(day, plan).objective, 1e-9);
  EXPECT_EQ(c.extra_routes, 0);
  EXPECT_EQ(c.unrouted, 0);
  EXPECT_DOUBLE_EQ(c.cost, c.objective);
  // Four routes of one user on three vehicles: one beyond the fleet (no vehicle, as decoding leaves it).
  Solution four;
  for (int u = 1; u <= 4; ++u) four.routes.push_back({u <= 3 ? u - 1 : kNoVehicle, {u}});
  c = rollout_cost(day, four, obj, 10);
  double sum = 0, max = 0;
  for (int u = 1; u <= 4; ++u) {
    Solution one;
    one.routes.push_back({0, {u}});
    const double ot = evaluate(day, one).routes[0].ot;
    sum += ot;
    max = std::max(max, ot);
  }
  EXPECT_NEAR(c.objective, sum / 3 + max, 1e-9);
  EXPECT_EQ(c.extra_routes, 1);
  EXPECT_NEAR(c.cost, c.objective + 10, 1e-9);
  // A user left out.
  Solution partial;
  partial.routes.push_back({0, {1, 2}});
  partial.routes.push_back({1, {3}});
  c = rollout_cost(day, partial, obj, 7);
  EXPECT_EQ(c.unrouted, 1);
  EXPECT_NEAR(c.cost, c.objective + 7, 1e-9);
}

TEST(Pomo, SharedBaselineAdvantagesSumToZeroPerDay) {
  Rng rng(3);
  for (int day = 0; day < 50; ++day) {
    std::vector<double> costs;
    const int starts = 1 + rng.uniform_int(0, 49);
    for (int j = 0; j < starts; ++j) costs.push_back(rng.uniform_real(20, 80));
    const std::vector<double> a = shared_baseline_advantages(costs);
    ASSERT_EQ(a.size(), costs.size());
    double sum = 0;
    for (double v : a) sum += v;
    EXPECT_NEAR(sum, 0, 1e-9);
    // The cheapest rollout gets the largest advantage.
    size_t cheapest = 0;
    for (size_t j = 1; j < costs.size(); ++j)
      if (costs[j] < costs[cheapest]) cheapest = j;
    for (double v : a) EXPECT_LE(v, a[cheapest] + 1e-12);
  }
}

TEST(Pomo, TheEightAugmentationsKeepTheUnitSquareAndEveryDistance) {
  Rng rng(5);
  Features f;
  f.num_nodes = 12;
  for (int i = 0; i < f.num_nodes; ++i)
    for (int k = 0; k < Features::kPerNode; ++k)
      f.node.push_back(static_cast<float>(k == 1 ? rng.uniform_real(0, 0.6) : rng.uniform_real(0, 1)));
  auto dist = [](const Features& g, int a, int b) {
    return std::hypot(g.at(a, 0) - g.at(b, 0), g.at(a, 1) - g.at(b, 1));
  };
  std::set<std::pair<float, float>> images;
  for (int k = 0; k < kAugmentations; ++k) {
    const Features g = augmented(f, k);
    images.insert({g.at(3, 0), g.at(3, 1)});
    for (int i = 0; i < f.num_nodes; ++i) {
      EXPECT_GE(g.at(i, 0), 0);
      EXPECT_LE(g.at(i, 0), 1);
      EXPECT_GE(g.at(i, 1), 0);
      EXPECT_LE(g.at(i, 1), 1);
      for (int c = 2; c < Features::kPerNode; ++c) EXPECT_EQ(g.at(i, c), f.at(i, c));
      for (int j = 0; j < f.num_nodes; ++j) EXPECT_NEAR(dist(g, i, j), dist(f, i, j), 1e-6);
    }
  }
  EXPECT_EQ(images.size(), 8u);  // eight different symmetries
  EXPECT_EQ(augmented(f, 0).node, f.node);
  EXPECT_THROW(augmented(f, 8), InputError);
}

}  // namespace
}  // namespace nctd::learn
