#pragma once
// A lower bound by column generation (issue 11): the LP relaxation of the
// set-partitioning model (exact/set_partition.h) over every feasible route,
// without enumerating them, for days too large to prove.
//
// The master LP starts from the routes of a given plan and every user alone
// (and, so that it is always feasible, one artificial column per user at a
// high cost: more columns only lower an LP's value, so its bound stays
// valid). A route r of users S with OT_r has reduced cost
//
//   rc(r) = OT_r (w_mean / NV - sum_{i in S} mu_i) - sum_{i in S} pi_i - sum_{t holding r} sigma_t
//
// (pi: duals of the cover rows; mu <= 0: of the max rows; sigma <= 0: of the
// vehicle rows). Pricing searches the enumeration's tree of sequences
// (route_pool.h) for routes with rc < 0, cutting a branch when a lower bound
// on the rc of every extension is >= 0: OT never falls by appending users
// (only used when the day keeps the triangle inequality), the factor
// w_mean / NV - mu(S) only grows, the vehicle term only grows (fewer
// vehicles fit), and pi(S) grows by at most the largest positive duals of
// the users that still fit. A pricing pass stops early once it has found
// enough columns; a pass that completes gives min rc exactly, and with it the
// Lagrangian bound LP + NV min(rc, 0), valid at every iteration (at most NV
// routes are chosen). When a complete pass finds nothing, the LP is solved
// over all routes: its value is the bound.
#include <limits>
#include <optional>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/stop.h"

namespace nctd::exact {

struct ColumnGenerationOptions {
  Objective objective;
  std::optional<Solution> initial;  // its routes start the master (feasible per evaluate)
  int columns_per_pass = 200;       // a pricing pass stops once it has found this many routes with rc < 0
  // Routes above this OT are left out: valid when no optimal plan has one
  // (exact.h's cap); the bound is then on the optimum, not on every plan's LP.
  double ot_cap = std::numeric_limits<double>::infinity();
  ProgressFn on_progress;  // after each pass: iteration, bound (the best valid one so far)
};

struct ColumnGenerationResult {
  bool converged = false;                                   // the LP is solved over all routes: bound = its value
  double bound = -std::numeric_limits<double>::infinity();  // valid lower bound on the optimum
  double lp_value = 0;                                      // the last master LP's value
  int iterations = 0;                                       // master solves
  int complete_passes = 0;                                  // pricing passes that searched the whole tree
  size_t columns = 0;                                       // routes in the master at the end
  long sequences = 0;                                       // visited by pricing
  bool triangle = true;                                     // OT pruning used (route_pool.h)
  double seconds = 0;
};

// Throws InputError for a day of more than kMaxUsers users. Polls stop:
// interrupted, the result keeps the best bound found so far (-inf if none).
ColumnGenerationResult column_generation_bound(const Instance& inst, const ColumnGenerationOptions& options,
                                               StopToken& stop);

}  // namespace nctd::exact
