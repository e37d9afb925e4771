#pragma once
// The torch-free parts of the reinforcement-learning baselines (issue 12;
// paper sec. 5.3): the greedy-rollout baseline's switch test (Kool et al.
// 2019), POMO's shared baseline (Kwon et al. 2020) and its 8-fold coordinate
// augmentation. Kept apart from learn/torch/ so they are tested exactly,
// without a model.
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"
#include "learn/features.h"

namespace nctd::learn {

// Student's t distribution: P(T <= t) with df degrees of freedom (df > 0),
// through the regularised incomplete beta function (written here: a
// continued fraction, Lentz's method; the project has no statistics library).
double student_t_cdf(double t, double df);

// One-sided paired t-test of "the candidate's costs are lower": d_i =
// candidate_i - baseline_i on the same days, t = mean(d) / (sd(d) / sqrt(n)),
// p = P(T_{n-1} <= t). Throws InputError when the sizes differ or n < 2.
struct PairedTTest {
  int n = 0;
  double mean_difference = 0;  // mean(candidate - baseline): < 0 when the candidate is better
  double t = 0;
  double p = 1;  // one-sided: small when the candidate is better
};
PairedTTest paired_t_test_lower(const std::vector<double>& candidate, const std::vector<double>& baseline);

// The rollout baseline's rule: replace the baseline policy by the candidate
// when the candidate's greedy costs on the evaluation days are lower on
// average with p < alpha.
bool candidate_replaces_baseline(const std::vector<double>& candidate, const std::vector<double>& baseline,
                                 double alpha = 0.05);

// POMO's shared baseline: for the rollouts of one day (one per first user),
// advantage_j = mean(cost) - cost_j (reward = -cost), so they sum to zero.
std::vector<double> shared_baseline_advantages(const std::vector<double>& costs);

// The reward of AM's REINFORCE (paper sec. 5.3) is minus this cost of a
// decoded plan (routes beyond the fleet included, learn/decode_state.h): the
// SPEC objective of its routes (MeanOT over the NV vehicles, MaxOT over the
// routes), plus vehicle_penalty for each route beyond NV, plus
// vehicle_penalty for each user the decoding left unrouted. POMO uses it
// with vehicle_penalty 0 (as the paper: no penalty), which still charges
// nothing for unrouted users, so those count as in Viol.% only.
struct RolloutCost {
  double objective = 0;  // SPEC f of the routes as decoded
  int extra_routes = 0;  // routes beyond NV
  int unrouted = 0;      // users in no route
  double cost = 0;       // objective + vehicle_penalty (extra_routes + unrouted)
};
RolloutCost rollout_cost(const Instance& inst, const Solution& decoded, const Objective& objective,
                         double vehicle_penalty);

// The k-th of POMO's 8 symmetries of the unit square applied to the
// features' x and y (k in 0..7: identity, the swaps and the reflections);
// every other feature is kept. Distances between the nodes' (x, y) are kept,
// and coordinates in [0, 1] stay there. The day's travel times do not change:
// only what the policy sees does.
inline constexpr int kAugmentations = 8;
Features augmented(const Features& f, int k);

}  // namespace nctd::learn
