// The formulation itself, without a solver: which variables exist, the big-M
// checks, and that every feasible plan encodes to a point of the model whose
// objective is evaluate()'s.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "milp/model.h"
#include "milp/solution_mapping.h"
#include "milp_fixtures.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

using milp::Model;
using milp::ModelOptions;

TEST(MilpModel, WorkedExampleDimensions) {
  const Instance inst = testing::worked_example();
  const Model m(inst, {});
  const int n = 4, K = 3;
  int arcs = 0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) arcs += (i != j && inst.arc_allowed(i, j));
  // x per vehicle and allowed arc, t, t0, s+, s-, z.
  EXPECT_EQ(m.lp().num_cols(), K * arcs + n + K + 2 * n * K + 1);
  for (int k = 0; k < K; ++k) EXPECT_EQ(m.x(k, 2, 2), -1);
  EXPECT_DOUBLE_EQ(m.time_shift(), 470);  // a's window opens at 07:50
  EXPECT_FALSE(m.big_m_raised());
  EXPECT_DOUBLE_EQ(m.big_m_used(), 300);
}

TEST(MilpModel, VisitingRestrictionRemovesTheArcVariable) {
  // 0 -> far users; b's request is 45 min after a's, more than 0 + 2 + 30.
  const Instance inst = io::build_instance(
      testing::matrix_instance({{0, 20, 20}, {20, 0, 2}, {20, 2, 0}}, {{480}, {525}}, {{"v1", 0, 3}, {"v2", 0, 3}}));
  ASSERT_FALSE(inst.arc_allowed(1, 2));
  const Model m(inst, {});
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(m.x(k, 1, 2), -1);
    EXPECT_EQ(m.x(k, 2, 1), -1);  // b -> a: also 45 > 2 + 30
    EXPECT_GE(m.x(k, 0, 1), 0);
    EXPECT_GE(m.x(k, 2, 0), 0);
  }
}

TEST(MilpModel, TooSmallBigMIsRaisedToAValidOne) {
  // Windows 6 hours apart: M = 300 cannot switch off t_a + c <= t_b.
  const Instance inst =
      io::build_instance(testing::matrix_instance({{0, 5, 5}, {5, 0, 5}, {5, 5, 0}}, {{480}, {840}}, {{"v1", 0, 3}}));
  const Model paper(inst, {});
  EXPECT_TRUE(paper.big_m_raised());
  EXPECT_GT(paper.big_m_required(), 300);
  EXPECT_GE(paper.big_m_used(), paper.big_m_required());
  ModelOptions big;
  big.big_m = 1000;
  EXPECT_FALSE(Model(inst, big).big_m_raised());
  ModelOptions tight;
  tight.tight_big_m = true;
  const Model t(inst, tight);
  EXPECT_FALSE(t.big_m_raised());
  EXPECT_DOUBLE_EQ(t.big_m_used(), t.big_m_required());
}

TEST(MilpModel, TightBigMIsSmallerThanThePapersOnTheWorkedExample) {
  ModelOptions tight;
  tight.tight_big_m = true;
  const Model t(testing::worked_example(), tight);
  EXPECT_LT(t.big_m_used(), 300);
  EXPECT_GT(t.big_m_used(), 0);
}

// Every feasible plan must be a point of the model (else the MILP would cut
// it) with objective c^T x equal to evaluate()'s.
void expect_plan_is_model_point(const Instance& inst, const Solution& plan, const ModelOptions& mo) {
  const Model m(inst, mo);
  const std::vector<double> v = milp::encode_solution(m, plan);
  std::string where;
  EXPECT_LE(m.lp().max_violation(v, &where), 1e-9) << inst.name() << " at " << where;
  EXPECT_NEAR(m.lp().objective_value(v), evaluate(inst, plan).objective, 1e-9) << inst.name();
  std::string err;
  const auto back = milp::decode_solution(m, v, &err);
  ASSERT_TRUE(back.has_value()) << err;
  EXPECT_NEAR(evaluate(inst, *back).objective, evaluate(inst, plan).objective, 1e-9);
}

TEST(MilpModel, WorkedExamplePlanIsAModelPointWithTheEvaluatorsObjective) {
  const Instance inst = testing::worked_example();
  Solution plan;
  plan.routes = {{0, {1, 2}}, {1, {3, 4}}};
  ASSERT_TRUE(evaluate(inst, plan).feasible);
  EXPECT_NEAR(evaluate(inst, plan).objective, 31.933333333, 1e-6);
  expect_plan_is_model_point(inst, plan, {});
  ModelOptions tight;
  tight.tight_big_m = true;
  expect_plan_is_model_point(inst, plan, tight);
}

TEST(MilpModel, RandomFeasiblePlansAreModelPoints) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 3 + static_cast<int>(seed % 4);
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    Rng rng(seed);
    for (int tries = 0; tries < 50; ++tries) {
      const Solution plan = testing::random_solution(inst, rng);
      if (!evaluate(inst, plan).feasible) continue;
      expect_plan_is_model_point(inst, plan, {});
      ModelOptions tight;
      tight.tight_big_m = true;
      expect_plan_is_model_point(inst, plan, tight);
      ModelOptions strengthened;  // the aggregated stay rows hold at every plan (their validity)
      strengthened.strengthen = true;
      expect_plan_is_model_point(inst, plan, strengthened);
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

TEST(MilpModel, StrengthenAddsThreeRowsPerUserAndNoColumn) {
  const Instance inst = testing::worked_example();
  ModelOptions strengthened;
  strengthened.strengthen = true;
  const Model paper(inst, {}), strong(inst, strengthened);
  EXPECT_EQ(strong.lp().num_rows(), paper.lp().num_rows() + 3 * inst.num_users());
  EXPECT_EQ(strong.lp().num_cols(), paper.lp().num_cols());
}

TEST(MilpModel, DecodeRejectsASubtour) {
  const Instance inst = testing::worked_example();
  const Model m(inst, {});
  std::vector<double> v(m.lp().num_cols(), 0.0);
  v[m.x(0, 0, 1)] = v[m.x(0, 1, 0)] = 1;  // a alone
  v[m.x(1, 2, 3)] = v[m.x(1, 3, 2)] = 1;  // b <-> c, never leaving the facility
  std::string err;
  EXPECT_FALSE(milp::decode_solution(m, v, &err).has_value());
  EXPECT_NE(err.find("subtour"), std::string::npos);
}

}  // namespace
}  // namespace nctd

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

// The size guard's estimate bounds the model actually built.
TEST(MilpModel, SizeEstimateBoundsTheBuiltModel) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed) * 3;
    ro.vehicles = 2 + static_cast<int>(seed % 3);
    ro.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    for (bool all : {false, true}) {
      const milp::Model model(inst, {.use_all_vehicles = all});
      size_t nonzeros = 0;
      for (const milp::Row& r : model.lp().rows) nonzeros += r.terms.size();
      const milp::ModelSize est = milp::estimate_model_size(inst);
      EXPECT_LE(model.lp().num_cols(), est.columns) << seed;
      EXPECT_LE(model.lp().num_rows(), est.rows) << seed;
      EXPECT_LE(double(nonzeros), est.nonzeros) << seed;
      EXPECT_GE(double(nonzeros), est.nonzeros / 4) << seed;  // and is not wildly loose
    }
  }
}

// Found by the issue 8 review: big-M values far above the day's need made
// CBC call a feasible day infeasible. A day whose times need more than
// kMaxBigM is refused.
TEST(MilpModel, ADayNeedingABigMAboveTheLimitIsRefused) {
  const Instance inst = io::build_instance(testing::matrix_instance(
      {{0, 5, 5}, {5, 0, 3}, {5, 3, 0}}, {{480, 0, false, 1, 600}, {200000, 0, false, 1, 200120}}, {{"v1", 0, 4}}));
  try {
    const milp::Model model(inst, {});
    FAIL() << "built, with big-M " << model.big_m_used();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use --method search"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nctd
