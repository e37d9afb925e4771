// The RL baselines' steps (learn/torch/reinforce.h): a few AM steps (REINFORCE
// against the policy's own greedy rollout) and a few POMO steps lower the
// greedy cost on a fixed set of tiny days: the gradient points the right way.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "io/build_instance.h"
#include "learn/torch/reinforce.h"
#include "support/test_support.h"
#include "torch_fixtures.h"

namespace nctd {
namespace {

std::vector<Instance> tiny_days() {
  std::vector<Instance> days;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 8;
    ro.vehicles = 3;
    ro.horizon = 90;
    days.push_back(io::build_instance(testing::random_instance_spec(seed, ro)));
  }
  return days;
}

learn::PolicyConfig small_config() { return testing::small_policy_config(8); }

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Eight tiny days, a fresh small policy with Adam (1e-3), a generator.
struct TinyRun {
  std::vector<Instance> days = tiny_days();
  std::vector<const Instance*> ptrs;
  learn::DayBatch batch;
  learn::Policy policy{small_config()};
  torch::optim::Adam adam{policy->parameters(), torch::optim::AdamOptions(1e-3)};
  torch::Generator gen;
  Objective obj;
  explicit TinyRun(uint64_t seed) : gen(torch::make_generator<torch::CPUGeneratorImpl>(seed)) {
    for (const Instance& d : days) ptrs.push_back(&d);
    batch = learn::make_batch(ptrs);
    obj = Objective::of(days.front());
  }
};

TEST(Reinforce, AmStepsLowerTheGreedyCost) {
  torch::manual_seed(11);
  TinyRun s(3);
  auto& [days, ptrs, batch, policy, adam, gen, obj] = s;
  const double before = mean(learn::greedy_costs(policy, batch, obj, 50));
  for (int step = 0; step < 60; ++step) {
    const std::vector<double> baseline = learn::greedy_costs(policy, batch, obj, 50);  // self-critical
    learn::reinforce_step(policy, adam, batch, baseline, obj, 50, &gen);
  }
  const double after = mean(learn::greedy_costs(policy, batch, obj, 50));
  EXPECT_LT(after, before);
  RecordProperty("before", std::to_string(before));
  RecordProperty("after", std::to_string(after));
}

TEST(Reinforce, PomoStepsLowerTheGreedyCost) {
  torch::manual_seed(12);
  TinyRun s(4);
  auto& [days, ptrs, batch, policy, adam, gen, obj] = s;
  const double before = mean(learn::greedy_costs(policy, batch, obj, 0));
  for (int step = 0; step < 40; ++step) learn::pomo_step(policy, adam, ptrs, obj, &gen);
  const double after = mean(learn::greedy_costs(policy, batch, obj, 0));
  EXPECT_LT(after, before);
}

}  // namespace
}  // namespace nctd
