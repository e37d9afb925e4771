#pragma once
// What `nctd train` asks of the LibTorch part (paper Algorithm 2; the work is
// learn/torch/training.h, reached through the torch plugin, learn/torch_plugin.h).
// Torch-free, so the CLI builds it without torch headers.
//
// A run lives in one directory: last.pt (weights, optimiser, position,
// history: what resuming reads), best.pt (the weights with the best
// validation so far: the model to ship), curve.csv (one row per epoch) and
// config.json (the run's settings and its latest figures, for people).
// Rerunning the same request continues from last.pt; a request that differs
// in anything that shapes the curve is refused, naming the setting.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "learn/training_summary.h"

namespace nctd::learn {

struct TrainRequest {
  std::vector<std::string> label_sets;  // nctd-labels/1 files; batches are drawn within one N
  std::vector<std::string> valid_sets;  // held-out label sets; empty: every 20th training day is held out
  std::string directory;                // the run's directory (created)
  int d_h = 128, layers = 3, heads = 8, ff_hidden = 512;
  int inc_width = 0;           // users whose incompatibility rows the model reads; 0: the largest N of the labels
  bool inc_all = false;        // every user's pairs at any N (PolicyConfig::inc_all); inc_width unused
  bool fleet_context = false;  // the fleet-aware decoder state (features.h DecodeContext, 9 values)
  int epochs = 100;
  int batch = 32;
  double learning_rate = 1e-4;
  uint64_t seed = 1;   // weights' initialisation and the batch order
  int threads = 0;     // LibTorch intra-op threads; 0: one per core
  bool force = false;  // start afresh even where the directory holds a run
  // Stops at the next batch (keeping everything done) when set, e.g. by a signal.
  const std::atomic<bool>* interrupt = nullptr;
  long stop_after_steps = -1;  // stop as an interrupt would after this many steps of this run (tests)
  std::function<void(const std::string&)> on_message;  // progress lines, at most one per progress_interval_s
  double progress_interval_s = 5;
};

struct EpochFigures {
  int epoch = 0;                         // 1-based
  long steps = 0;                        // optimiser steps so far, all epochs
  double train_loss = 0;                 // mean teacher-forcing loss over this epoch's batches
  double valid_loss = 0;                 // teacher-forcing loss on the validation labels
  double valid_viol_pct = 0;             // share of validation days with no feasible plan after greedy + repair
  double valid_feasible_greedy_pct = 0;  // ... feasible straight from greedy decoding (no repair needed)
  double valid_ot_ratio = 0;             // sum of greedy+repair OT / sum of label OT, over the days it solved
  double seconds = 0;                    // training wall clock so far (all sessions)
};

using TrainSummary = TrainingSummary<EpochFigures>;

}  // namespace nctd::learn
