// Rollouts for the RL baselines (learn/torch/decoding.h): greedy rollouts are
// the greedy decoding, a rollout's log-probability is the teacher-forcing
// likelihood of its own sequence, it carries a gradient, POMO's forced first
// users start the first route, and augmented inputs still decode within the
// route rules.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "learn/rl_support.h"
#include "learn/torch/decoding.h"
#include "support/test_support.h"
#include "torch_fixtures.h"

namespace nctd {
namespace {

using learn::DayBatch;
using learn::Policy;

Instance random_day(uint64_t seed, int users) { return testing::random_policy_day(seed, users); }
learn::PolicyConfig small_config(int inc_width) { return testing::small_policy_config(inc_width); }

TEST(Rollout, GreedyIsTheGreedyDecodingAndItsLogProbIsTheSequencesLikelihood) {
  torch::manual_seed(2);
  Policy policy(small_config(12));
  std::vector<Instance> days;
  for (uint64_t seed = 1; seed <= 4; ++seed) days.push_back(random_day(seed, 12));
  std::vector<const Instance*> ptrs;
  for (const Instance& d : days) ptrs.push_back(&d);
  const DayBatch batch = learn::make_batch(ptrs);
  auto gen = torch::make_generator<torch::CPUGeneratorImpl>(5);
  const learn::Rollout greedy = learn::rollout(policy, batch, true);
  const std::vector<Solution> decoded = learn::decode(policy, batch, true);
  ASSERT_EQ(greedy.plans.size(), decoded.size());
  for (size_t b = 0; b < decoded.size(); ++b) EXPECT_EQ(greedy.plans[b].routes, decoded[b].routes);
  const learn::Rollout sampled = learn::rollout(policy, batch, false, &gen);
  EXPECT_TRUE(sampled.log_prob.requires_grad());
  for (size_t b = 0; b < ptrs.size(); ++b) {
    const DayBatch one = learn::make_batch({ptrs[b]});
    for (const learn::Rollout* r : {&greedy, &sampled}) {
      const double loss = learn::teacher_forcing_loss(policy, one, {r->sequences[b]}).item<double>();
      EXPECT_NEAR(r->log_prob[static_cast<int64_t>(b)].item<double>(), -loss * r->sequences[b].size(), 1e-4);
    }
  }
  // The gradient reaches the weights.
  sampled.log_prob.sum().backward();
  double norm = 0;
  for (const torch::Tensor& p : policy->parameters())
    if (p.grad().defined()) norm += p.grad().norm().item<double>();
  EXPECT_GT(norm, 0);
}

TEST(Rollout, ForcedFirstUsersStartTheFirstRoute) {
  torch::manual_seed(4);
  Policy policy(small_config(10));
  const Instance day = random_day(9, 10);
  std::vector<const Instance*> copies;
  std::vector<int> first;
  learn::DecodeState start(day);
  for (int u = 1; u <= day.num_users(); ++u)
    if (start.allowed()[u]) {
      copies.push_back(&day);
      first.push_back(u);
    }
  ASSERT_GT(first.size(), 1u);
  const DayBatch batch = learn::make_batch(copies);
  torch::NoGradGuard no_grad;
  const learn::Rollout r = learn::rollout(policy, batch, true, nullptr, &first);
  for (size_t b = 0; b < first.size(); ++b) {
    ASSERT_FALSE(r.sequences[b].empty());
    EXPECT_EQ(r.sequences[b].front(), first[b]);
    EXPECT_EQ(r.plans[b].routes.front().users.front(), first[b]);
  }
}

TEST(Rollout, AugmentedInputsStillDecodeWithinTheRouteRules) {
  torch::manual_seed(6);
  Policy policy(small_config(15));
  const Instance day = random_day(11, 15);
  const DayBatch batch = learn::make_batch({&day});
  torch::NoGradGuard no_grad;
  for (int k = 0; k < learn::kAugmentations; ++k) {
    const Solution plan = learn::rollout(policy, learn::augmented_batch(batch, k), true).plans.front();
    for (const Route& r : plan.routes) {
      bool feasible = false;
      for (int v = 0; v < day.num_vehicles(); ++v) feasible |= route_feasible(day, v, r.users);
      EXPECT_TRUE(feasible) << "augmentation " << k;
    }
  }
}

}  // namespace
}  // namespace nctd

namespace nctd {
namespace {

TEST(Distillation, TheKlTermIsZeroWhenStudentEqualsTeacherAndPositiveOtherwise) {
  torch::manual_seed(8);
  Policy teacher(small_config(10));
  const Instance day = random_day(13, 10);
  const DayBatch batch = learn::make_batch({&day});
  learn::Rollout r;
  {
    torch::NoGradGuard no_grad;
    r = learn::rollout(teacher, batch, true);
  }
  EXPECT_NEAR(learn::distillation_kl(teacher, teacher, batch, r.sequences).item<double>(), 0, 1e-6);
  Policy other(small_config(10));  // other weights
  const torch::Tensor kl = learn::distillation_kl(other, teacher, batch, r.sequences);
  EXPECT_GT(kl.item<double>(), 1e-4);
  EXPECT_TRUE(kl.requires_grad());
  learn::PolicyConfig wider = small_config(12);
  Policy mismatched(wider);
  EXPECT_THROW(learn::distillation_kl(mismatched, teacher, batch, r.sequences), InputError);
}

}  // namespace
}  // namespace nctd
