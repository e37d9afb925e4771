#pragma once
// What `nctd train --algo am|pomo|amdkd` asks of the LibTorch part: the
// paper's reinforcement-learning baselines (sec. 5.3, issue 12) trained on
// days generated on the fly (no labels). The work is
// learn/torch/rl_training.h, reached through the torch plugin. Torch-free, so
// the CLI builds it without torch headers.
//
// A run lives in one directory, as the supervised trainer's
// (learn/train_request.h): last.pt (weights, optimiser, position, history),
// baseline.pt (AM and AMDKD: the greedy-rollout baseline's weights), best.pt
// (the best validation so far: the model to ship), curve.csv and
// config.json. Rerunning the same request continues from last.pt; a request
// that differs in anything that shapes the curve is refused, naming it.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "learn/training_summary.h"

namespace nctd::learn {

// Where the generated days come from: the training days of step s of epoch e
// are days of the family with seeds rl_train_seed(seed, e, s, b), far from
// the test seeds (1..) and the validation seeds (rl_valid_first_seed..).
inline constexpr uint64_t kRlValidFirstSeed = 900001;  // the supervised dispatcher's validation days too

struct RlTrainRequest {
  std::string algo = "am";              // am, pomo, amdkd
  std::string family = "maebashi-sim";  // the days' family (am, pomo)
  int users = 20;
  int vehicles = 0;  // 0: the generator's (the paper's table)
  std::string directory;
  int d_h = 128, layers = 3, heads = 8, ff_hidden = 512;
  int inc_width = 0;           // 0: users
  bool inc_all = false;        // as TrainRequest
  bool fleet_context = false;  // as TrainRequest
  int epochs = 100;
  int steps_per_epoch = 100;  // optimiser steps per epoch
  int batch = 32;             // days per step (POMO: each day rolled out from every possible first user)
  int eval_days = 256;        // the rollout baseline's t-test set (AM, AMDKD)
  int valid_days = 100;       // held-out validation days (seeds kRlValidFirstSeed..)
  double learning_rate = 1e-4;
  double vehicle_penalty = 20;  // AM, AMDKD: per route beyond NV and per unrouted user (POMO: none)
  double ema_beta = 0.8;        // the warm-up epoch's exponential baseline
  double clip_norm = 1.0;
  // AMDKD: teacher model files (one per distribution, each a run of --algo am
  // whose family its meta names) and the student's weight of the RL term
  // (the KL term gets 1 - rl_weight).
  std::vector<std::string> teachers;
  double rl_weight = 0.5;
  uint64_t seed = 1;
  int threads = 0;  // LibTorch intra-op threads; 0: one per core
  bool force = false;
  const std::atomic<bool>* interrupt = nullptr;
  long stop_after_steps = -1;  // stop as an interrupt would after this many steps of this session (tests)
  std::function<void(const std::string&)> on_message;
  double progress_interval_s = 5;
};

struct RlEpochFigures {
  int epoch = 0;  // 1-based
  long steps = 0;
  double train_cost = 0;             // mean cost of the sampled rollouts this epoch (rollout_cost, with the penalty)
  double baseline_cost = 0;          // mean baseline they were compared with
  double valid_ot = 0;               // mean OT of greedy + repair over the validation days it made feasible
  double valid_viol_pct = 0;         // greedy, as decoded (no repair): days whose plan is infeasible
  double valid_viol_repair_pct = 0;  // greedy + Algorithm 3
  double valid_cost = 0;             // mean rollout cost of greedy decoding (what RL minimises)
  bool baseline_replaced = false;    // AM, AMDKD: the t-test replaced the baseline at this epoch's end
  double t_test_p = 1;               // its p
  std::string teacher_mix;           // AMDKD: how often each teacher was chosen this epoch
  double seconds = 0;
};

using RlTrainSummary = TrainingSummary<RlEpochFigures>;

}  // namespace nctd::learn
