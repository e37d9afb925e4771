#pragma once
// The exact method (issue 11): route enumeration + set partitioning on CBC.
//
//   1. an upper bound UB: the search for a short time (or a given plan);
//   2. a lower bound L on the sum of route OTs of every plan: each user is
//      entered and left once (the cheapest allowed arcs) and its task is
//      stay (arc_bound_total_ot);
//   3. the cap: a route of an optimal plan has OT <= max OT, and w_max max
//      OT <= f* - w_mean L / NV <= UB - w_mean L / NV (with w_max = 0:
//      OT <= sum OT <= UB NV / w_mean), so routes above the cap can be left
//      out without losing an optimum;
//   4. every route within the cap (exact/route_pool.h);
//   5. the LP "minimise total OT" over those routes is a lower bound on the
//      optimal plan's sum (its routes are all there): a larger L, a lower cap,
//      repeated while the pool shrinks;
//   6. the set-partitioning model (exact/set_partition.h) on CBC, warm-started
//      with UB's plan: its optimum is the day's optimum.
// Progress: one event after each of steps 1-2, 4 and 5 (iteration 1, 2, 3:
// the step done; objective UB, bound the simple bound), then CBC's.
// When the pool would exceed its budget, the bound is column generation's
// over the routes within the cap (column_generation.h) for the time left,
// and no proof unless it meets the plan. When time runs out the result keeps
// the best plan and a valid lower bound (CBC's over a complete pool, else
// (w_mean + w_max) L / NV, since max OT >= sum OT / NV).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/status.h"
#include "core/stop.h"

namespace nctd::exact {

struct ExactOptions {
  Objective objective;
  std::optional<Solution> initial;  // an upper bound plan (else the search's)
  double search_seconds = 1;        // the search for UB (bounded by the time left)
  uint64_t seed = 1;
  size_t max_routes = 5'000'000;
  bool use_cap = true;  // false: enumerate every route (tests: the cap never cuts an optimum)
  int threads = 1;
  // Steps 1-3, then column generation's bound (column_generation.h) over
  // the routes within the cap instead of steps 4-6: a bound, no enumeration.
  bool bound_only = false;
  // Column generation's bound is raised by splitting the max OT's range
  // (max_term_split_bound) with up to this many more runs; 0: no split.
  int max_term_splits = 16;
  ProgressFn on_progress;
};

struct ExactResult {
  Status status = Status::NoSolution;  // Optimal, Feasible, Infeasible or NoSolution
  std::optional<Solution> solution;
  double objective = 0;       // of solution (+inf without one)
  double best_bound = 0;      // valid lower bound on the optimum
  double gap = 0;             // relative, +inf without a plan
  double upper_bound = 0;     // UB of step 1 (+inf without a plan)
  double ot_cap = 0;          // the final cap (+inf: none)
  double total_ot_bound = 0;  // L after step 5
  size_t routes = 0;          // in the final pool
  bool pool_complete = false;
  long sequences = 0;  // visited by the enumeration
  long nodes = 0;      // CBC's
  double enumerate_seconds = 0, lp_seconds = 0, mip_seconds = 0;
  // Column generation, when it ran (bound_only, or a pool over max_routes).
  double cg_bound = -std::numeric_limits<double>::infinity();
  bool cg_converged = false;
  int cg_iterations = 0;
  double cg_seconds = 0;
  std::vector<std::string> notes;
};

// The lower bound of step 2 on the sum of route OTs of any plan.
double arc_bound_total_ot(const Instance& inst, const Objective& objective);

// The cap of step 3 for an upper bound on f and a lower bound on the sum of OTs.
double route_ot_cap(const Instance& inst, const Objective& objective, double upper_bound, double total_ot_bound);

ExactResult solve_exact(const Instance& inst, const ExactOptions& options, StopToken& stop);

}  // namespace nctd::exact
