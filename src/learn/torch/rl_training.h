#pragma once
// Training of the paper's RL baselines (issue 12, paper sec. 5.3) on days
// generated on the fly (gen::generate; no labels):
//   am     REINFORCE (Kool et al. 2019). Epoch 1 is the warm-up: the
//          baseline is an exponential moving average of the batches' mean
//          cost (beta ema_beta; the first batch is compared with its own
//          greedy rollout). From epoch 2 on the baseline is the greedy
//          rollout of a frozen copy of the policy, the copy taken at the end
//          of epoch 1 and replaced at the end of an epoch when the policy's
//          greedy costs on the evaluation days are lower with p < 0.05
//          (candidate_replaces_baseline); new evaluation days are drawn then.
//   pomo   one rollout per possible first user, the day's mean as the
//          baseline (Kwon et al. 2020); no vehicle penalty.
//   amdkd  a student (usually d_h 64) trained as am with loss rl_weight RL +
//          (1 - rl_weight) KL(teacher || student) (Bi et al. 2022), the
//          teacher of each step drawn from the teachers (one per family)
//          with probabilities softmax(gap / 0.01) over the student's gap to
//          each teacher on that family's gap days, measured at the start of
//          every epoch: the student learns most from where it is worst.
// After every epoch: greedy decoding of the validation days (family
// request.family, seeds kRlValidFirstSeed..), Viol.% as decoded and after
// Algorithm 3, mean OT, mean rollout cost; checkpoints as the supervised
// trainer, in the same loop (learn/torch/training_loop.h; the files:
// learn/rl_train_request.h). best.pt: fewest Viol.% after repair,
// then the lowest mean OT.
//
// Determinism: weights from torch::manual_seed(seed); the days of step s of
// epoch e, the sampling generator of that step, the evaluation and gap days
// are all functions of (seed, e, s), so a resumed run continues exactly the
// curve an uninterrupted one draws (same thread count).
#include "learn/rl_train_request.h"

namespace nctd::learn {

// InputError, before any step, for a bad request (unknown algo or family,
// bad sizes, unreadable teachers, a directory holding a run with other
// settings).
RlTrainSummary train_rl(const RlTrainRequest& request);

}  // namespace nctd::learn
