#pragma once
// The policy-gradient steps of the paper's RL baselines (issue 12; paper
// sec. 5.3), on the shared policy (learn/torch/policy.h) and decoding
// (learn/torch/decoding.h):
//   AM (Kool et al. 2019): REINFORCE, loss = mean_b (cost_b - baseline_b)
//     log p(plan_b), the baseline a greedy rollout of the baseline policy
//     (or an exponential moving average in the warm-up epoch), the baseline
//     replaced when candidate_replaces_baseline (learn/rl_support.h) says so;
//   POMO (Kwon et al. 2020): one rollout per possible first user of each day,
//     the advantage against the mean of that day's rollouts
//     (shared_baseline_advantages), no vehicle penalty.
// Costs are rollout_cost (learn/rl_support.h): the SPEC objective of the
// decoded routes plus the vehicle penalty. The gradient's norm is clipped
// before Adam's step.
#include <torch/torch.h>

#include <vector>

#include "core/objective.h"
#include "learn/torch/decoding.h"

namespace nctd::learn {

struct StepFigures {
  double mean_cost = 0;      // of the sampled rollouts
  double mean_baseline = 0;  // of what they were compared with
  double loss = 0;
};

// Greedy rollout costs of the policy on the batch (no gradient).
std::vector<double> greedy_costs(Policy& policy, const DayBatch& batch, const Objective& objective,
                                 double vehicle_penalty);

// One AM step: sampled rollouts (generator) against the given baseline costs (one per day).
StepFigures reinforce_step(Policy& policy, torch::optim::Optimizer& optimizer, const DayBatch& batch,
                           const std::vector<double>& baseline, const Objective& objective, double vehicle_penalty,
                           torch::Generator* generator, double clip_norm = 1.0);

// One AMDKD step (Bi et al. 2022): the student's sampled rollouts as in
// reinforce_step, loss = rl_weight * REINFORCE + (1 - rl_weight) *
// distillation_kl(student, teacher) along the student's sequences
// (temperature 1); the teacher gets no gradient. kl is the KL term's value.
struct DistillFigures : StepFigures {
  double kl = 0;
};
DistillFigures amdkd_step(Policy& student, Policy& teacher, torch::optim::Optimizer& optimizer, const DayBatch& batch,
                          const std::vector<double>& baseline, const Objective& objective, double vehicle_penalty,
                          double rl_weight, torch::Generator* generator, double clip_norm = 1.0);

// One POMO step over the days: each day decoded once from every user allowed first (sampled after the first
// choice), advantages against the day's mean.
StepFigures pomo_step(Policy& policy, torch::optim::Optimizer& optimizer, const std::vector<const Instance*>& days,
                      const Objective& objective, torch::Generator* generator, double clip_norm = 1.0);

// The users a day's decoding may start with (POMO's starts).
std::vector<int> possible_starts(const Instance& day);

// POMO's inference on one day: greedy rollouts from every possible first
// user, on each of the first `augmentations` (1..8) symmetries of the
// features; every plan as decoded (not repaired), in the order augmentation
// by augmentation, start by start.
std::vector<Solution> multi_start_greedy(Policy& policy, const Instance& day, int augmentations);

// A new policy with the same configuration and a copy of the weights (the
// rollout baseline's policy).
Policy clone_policy(Policy& policy);

}  // namespace nctd::learn
