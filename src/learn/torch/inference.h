#pragma once
// The learned dispatcher's inference (paper Algorithm 1) as the engine's
// "model" method (learn/model_method.h): load the model, decode greedily,
// post-process (Algorithm 3) and score; while the plan is infeasible and the
// iteration cap and time limit allow, sample (seeded) and post-process again;
// the first feasible plan is the answer. --polish SECONDS then runs the
// search from it. The outcome's iterations are Algorithm 1's.
#include <optional>
#include <string>

#include "core/objective.h"
#include "core/stop.h"
#include "engine/registry.h"
#include "learn/torch/policy.h"

namespace nctd::learn {

// A model path as the user gives it: a model file, or a run directory (its best.pt).
std::string model_file(const std::string& given);

struct Algorithm1Result {
  std::optional<Solution> plan;  // the first feasible plan; nullopt when none was found
  long iterations = 0;           // decodings made (1: greedy only)
  bool greedy_feasible = false;  // the greedy decoding was feasible as decoded, without repair
  std::string greedy_outcome;    // learn::describe of iteration 1
  bool cut_short = false;        // a decoding was stopped mid-way (iterations counts the finished ones)
};
// Algorithm 1 on one day with a loaded policy: iteration 1 greedy, the
// others sampled from a generator seeded with `seed`; each post-processed
// and scored. Stops at the first feasible plan, after max_iterations, or
// when stop trips (its iteration count advances once per decoding). The
// greedy decoding completes under a time limit; an interrupt stops it (then
// iterations is 0 and no plan is given), and any stop stops a sample.
Algorithm1Result algorithm1(Policy& policy, const Instance& day, const Objective& objective, long max_iterations,
                            uint64_t seed, StopToken& stop);

engine::MethodOutcome run_model(const engine::MethodContext& context);

}  // namespace nctd::learn
