#pragma once
// What a training run reports, whichever `nctd train --algo` made it (the
// supervised trainer's EpochFigures, learn/train_request.h; the RL
// baselines' RlEpochFigures, learn/rl_train_request.h): one loop makes
// both (learn/torch/training_loop.h). Torch-free, for the CLI.
#include <string>
#include <vector>

namespace nctd::learn {

template <class Figures>
struct TrainingSummary {
  std::vector<Figures> history;  // every finished epoch
  int best_epoch = 0;            // 0: none yet
  bool interrupted = false;      // stopped before the last epoch; rerun to continue
  bool resumed = false;          // continued a run found in the directory
  std::string device;            // "cpu" or "cuda"
};

}  // namespace nctd::learn
