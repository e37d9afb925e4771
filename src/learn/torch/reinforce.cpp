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

// loss = mean_b weight_b log p_b; backward, clip, step.
double apply(Policy& policy, torch::optim::Optimizer& optimizer, const torch::Tensor& log_prob,
             const std::vector<double>& weight, double clip_norm) {
  const torch::Tensor w = torch::tensor(weight, torch::kFloat32).to(log_prob.device());
  const torch::Tensor loss = (w * log_prob).mean();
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
  f.loss = apply(policy, optimizer, r.log_prob, advantage, clip_norm);
  return f;
}

StepFigures pomo_step(Policy& policy, torch::optim::Optimizer& optimizer, const std::vector<const Instance*>& days,
                      const Objective& objective, torch::Generator* generator, double clip_norm) {
  std::vector<const Instance*> copies;
  std::vector<int> first;
  std::vector<size_t> day_of;
  for (size_t d = 0; d < days.size(); ++d) {
    const DecodeState start(*days[d]);
    for (int u = 1; u <= days[d]->num_users(); ++u)
      if (start.allowed()[u]) {
        copies.push_back(days[d]);
        first.push_back(u);
        day_of.push_back(d);
      }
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
  f.loss = apply(policy, optimizer, r.log_prob, weight, clip_norm);
  return f;
}

}  // namespace nctd::learn
