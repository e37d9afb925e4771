#include "learn/torch/reinforce.h"

#include "core/errors.h"
#include "learn/decode_state.h"
#include "learn/rl_support.h"

namespace nctd::learn {

namespace {

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

torch::Tensor policy_gradient_loss(const torch::Tensor& log_prob, const std::vector<double>& weight) {
  const torch::Tensor w = torch::tensor(weight, torch::kFloat32).to(log_prob.device());
  return (w * log_prob).mean();
}

// backward, clip, step; the loss's value.
double step(Policy& policy, torch::optim::Optimizer& optimizer, const torch::Tensor& loss, double clip_norm) {
  optimizer.zero_grad();
  loss.backward();
  torch::nn::utils::clip_grad_norm_(policy->parameters(), clip_norm);
  optimizer.step();
  return loss.item<double>();
}

}  // namespace

std::vector<double> greedy_costs(Policy& policy, const DayBatch& batch, const Objective& objective,
                                 double vehicle_penalty) {
  const std::vector<Solution> plans = decode(policy, batch, true);
  std::vector<double> costs;
  for (size_t b = 0; b < plans.size(); ++b)
    costs.push_back(rollout_cost(*batch.days[b], plans[b], objective, vehicle_penalty).cost);
  return costs;
}

StepFigures reinforce_step(Policy& policy, torch::optim::Optimizer& optimizer, const DayBatch& batch,
                           const std::vector<double>& baseline, const Objective& objective, double vehicle_penalty,
                           torch::Generator* generator, double clip_norm) {
  if (baseline.size() != batch.days.size()) throw InternalError("reinforce_step: one baseline cost per day");
  const Rollout r = rollout(policy, batch, false, generator);
  std::vector<double> costs, advantage;
  for (size_t b = 0; b < r.plans.size(); ++b) {
    costs.push_back(rollout_cost(*batch.days[b], r.plans[b], objective, vehicle_penalty).cost);
    advantage.push_back(costs.back() - baseline[b]);  // minimising: a costlier plan is made less likely
  }
  StepFigures f;
  f.mean_cost = mean_of(costs);
  f.mean_baseline = mean_of(baseline);
  f.loss = step(policy, optimizer, policy_gradient_loss(r.log_prob, advantage), clip_norm);
  return f;
}

DistillFigures amdkd_step(Policy& student, Policy& teacher, torch::optim::Optimizer& optimizer, const DayBatch& batch,
                          const std::vector<double>& baseline, const Objective& objective, double vehicle_penalty,
                          double rl_weight, torch::Generator* generator, double clip_norm) {
  if (baseline.size() != batch.days.size()) throw InternalError("amdkd_step: one baseline cost per day");
  const Rollout r = rollout(student, batch, false, generator);
  std::vector<double> costs, advantage;
  for (size_t b = 0; b < r.plans.size(); ++b) {
    costs.push_back(rollout_cost(*batch.days[b], r.plans[b], objective, vehicle_penalty).cost);
    advantage.push_back(costs.back() - baseline[b]);
  }
  const torch::Tensor kl = distillation_kl(student, teacher, batch, r.sequences);
  const torch::Tensor loss = rl_weight * policy_gradient_loss(r.log_prob, advantage) + (1 - rl_weight) * kl;
  DistillFigures f;
  f.mean_cost = mean_of(costs);
  f.mean_baseline = mean_of(baseline);
  f.kl = kl.item<double>();
  f.loss = step(student, optimizer, loss, clip_norm);
  return f;
}

std::vector<int> possible_starts(const Instance& day) {
  const DecodeState start(day);
  std::vector<int> users;
  for (int u = 1; u <= day.num_users(); ++u)
    if (start.allowed()[u]) users.push_back(u);
  return users;
}

std::vector<Solution> multi_start_greedy(Policy& policy, const Instance& day, int augmentations) {
  if (augmentations < 1 || augmentations > kAugmentations)
    throw InputError("augmentations", "1.." + std::to_string(kAugmentations));
  torch::NoGradGuard no_grad;
  const std::vector<int> first = possible_starts(day);
  if (first.empty()) return {};
  const DayBatch copies = make_batch(std::vector<const Instance*>(first.size(), &day));
  std::vector<Solution> plans;
  for (int k = 0; k < augmentations; ++k) {
    const Rollout r = rollout(policy, augmented_batch(copies, k), true, nullptr, &first);
    plans.insert(plans.end(), r.plans.begin(), r.plans.end());
  }
  return plans;
}

Policy clone_policy(Policy& policy) {
  Policy copy(policy->config());
  copy->to(device_of(policy));
  torch::NoGradGuard no_grad;
  const auto from = policy->parameters();
  auto to = copy->parameters();
  for (size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
  return copy;
}

StepFigures pomo_step(Policy& policy, torch::optim::Optimizer& optimizer, const std::vector<const Instance*>& days,
                      const Objective& objective, torch::Generator* generator, double clip_norm) {
  std::vector<const Instance*> copies;
  std::vector<int> first;
  std::vector<size_t> day_of;
  for (size_t d = 0; d < days.size(); ++d)
    for (int u : possible_starts(*days[d])) {
      copies.push_back(days[d]);
      first.push_back(u);
      day_of.push_back(d);
    }
  if (copies.empty()) throw InputError("days", "POMO needs a day with a user that can be picked up first");
  const DayBatch batch = make_batch(copies);
  const Rollout r = rollout(policy, batch, false, generator, &first);
  std::vector<std::vector<double>> per_day(days.size());
  std::vector<double> costs;
  for (size_t b = 0; b < r.plans.size(); ++b) {
    costs.push_back(rollout_cost(*copies[b], r.plans[b], objective, 0).cost);
    per_day[day_of[b]].push_back(costs.back());
  }
  std::vector<std::vector<double>> advantages(days.size());
  for (size_t d = 0; d < days.size(); ++d) advantages[d] = shared_baseline_advantages(per_day[d]);
  std::vector<double> weight(copies.size());
  std::vector<size_t> next(days.size(), 0);
  for (size_t b = 0; b < copies.size(); ++b) weight[b] = -advantages[day_of[b]][next[day_of[b]]++];
  StepFigures f;
  f.mean_cost = mean_of(costs);
  f.mean_baseline = f.mean_cost;
  f.loss = step(policy, optimizer, policy_gradient_loss(r.log_prob, weight), clip_norm);
  return f;
}

}  // namespace nctd::learn
