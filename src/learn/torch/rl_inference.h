#pragma once
// The RL baselines' inference (issue 12) as the engine's "am", "pomo" and
// "amdkd" methods (learn/rl_method.h):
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
#include "engine/registry.h"
#include "learn/torch/policy.h"

namespace nctd::learn {

struct RlDecodeOptions {
  std::string algo = "am";  // am, pomo, amdkd
  int samples = 0;          // am, amdkd: 0 greedy, else sampled decodings
  bool repair = false;
  int augmentations = 8;  // pomo
  uint64_t seed = 1;
};
struct RlDecodeResult {
  std::optional<Solution> plan;  // the best feasible plan
  Evaluation best;               // of the best decoding (feasible or not)
  Solution best_plan;            // that decoding (repaired with --repair)
  int decodings = 0;
};
// One run on one day with a loaded policy.
RlDecodeResult rl_decode(Policy& policy, const Instance& day, const Objective& objective, const RlDecodeOptions& o);

engine::MethodOutcome run_rl_model(const engine::MethodContext& context, const char* algo);

}  // namespace nctd::learn
