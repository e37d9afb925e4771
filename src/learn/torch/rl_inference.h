#pragma once
// The RL baselines' inference (issue 12) as the engine's "am", "pomo" and
// "amdkd" methods (learn/model_method.h, rl_method):
//   am, amdkd  greedy decoding, or --samples K sampled decodings (seeded);
//   pomo       greedy from every possible first user on each of the 8
//              symmetries of the coordinates (Kwon et al. 2020).
// Each decoded plan is scored by the evaluator as decoded, or after
// Algorithm 3 (search::repair_vehicle_number) with --repair; the best is the
// feasible plan of least objective. --runs K repeats with seeds seed ..
// seed + K - 1 and keeps the best (the paper's protocol; deterministic
// decodings run once). Without a feasible plan the method reports none
// (Viol.), naming why the best decoding failed.
#include <optional>
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "core/objective.h"
#include "core/stop.h"
#include "engine/registry.h"
#include "learn/torch/policy.h"

namespace nctd::learn {

struct RlDecodeOptions {
  std::string algo = "am";  // am, pomo, amdkd
  int samples = 0;          // am, amdkd: 0 greedy, else sampled decodings
  bool repair = false;
  int augmentations = 8;  // pomo
  uint64_t seed = 1;
  // Polled between and inside the decodings (null: never stopped). The first chunk completes under a time limit
  // (an interrupt stops it); later chunks stop at any stop, and a chunk cut short counts for nothing.
  StopToken* stop = nullptr;
  bool first_completes = true;  // false: the first chunk stops at any stop too (a later run of --runs)
};
// Decodings run in chunks of at most max(1, kChunkCells / (N+1)^2) rollouts (a chunk's work and memory grow with
// its rollouts times about N^2): POMO's N starts x 8 and --samples K were one batch (issue 31, item 13: N = 100,
// pomo 39 s and am --samples 1000 94 s at --time-limit 0.01, unpolled). At the trained N = 20 a chunk holds 594
// rollouts, so pomo's 160 and up to 594 samples decode as one batch, as before (the same samples per seed).
inline constexpr long kChunkCells = 1L << 18;
struct RlDecodeResult {
  std::optional<Solution> plan;  // the best feasible plan
  Evaluation best;               // of the best decoding (feasible or not)
  Solution best_plan;            // that decoding (repaired with --repair)
  int decodings = 0;
  bool cut_short = false;  // stopped before every decoding was made
};
// One run on one day with a loaded policy.
RlDecodeResult rl_decode(Policy& policy, const Instance& day, const Objective& objective, const RlDecodeOptions& o);

engine::MethodOutcome run_rl_model(const engine::MethodContext& context, const char* algo);

}  // namespace nctd::learn
