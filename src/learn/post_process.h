#pragma once
// One decoded plan through the paper's post-processing (sec. 4.2, Algorithm
// 3) and the evaluator: the step that Algorithm 1 repeats and that training's
// validation pass runs. Torch-free.
#include <string>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"

namespace nctd::learn {

struct PostProcessed {
  Solution plan;           // the repaired plan (may still be infeasible)
  Evaluation evaluation;   // of plan, by the shared evaluator
  bool repaired = false;   // Algorithm 3 changed the decoded routes
  int decoded_routes = 0;  // non-empty routes as decoded
  int dropped_routes = 0;  // routes Algorithm 3 removed (their users re-inserted)
  int failed_user = 0;     // the first user Algorithm 3 could not re-insert (node index), 0 if none
  bool feasible() const { return evaluation.feasible; }
};

// Decoded routes (some beyond the fleet, without a vehicle) -> repaired ->
// scored. A plan within the fleet with every route on a vehicle is kept as
// decoded (Algorithm 3, line 3).
PostProcessed post_process(const Instance& inst, const Solution& decoded, const Objective& objective);

// "7 routes for 5 vehicles; Algorithm 3 dropped 2 and could not re-insert u12", for logs.
std::string describe(const Instance& inst, const PostProcessed& p);

}  // namespace nctd::learn
