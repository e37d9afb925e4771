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
// Lagrangian bound (about LP + NV min(rc, 0); computed from the duals with
// their signs corrected, so valid whatever Clp's tolerances), at every
// iteration (at most NV routes are chosen, z lies in [z_lower, ot_cap]). When a complete pass finds nothing, the LP is
// solved over all routes: its value is the bound. Then subset-row cuts (valid inequalities: the LP with them still
// relaxes every plan) raise it, round by round.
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
  double z_lower = 0;  // z >= this: only plans whose max OT is at least it (max_term_split_bound)
  // Rounds of subset-row cuts on three users (sum of y_r over the routes
  // holding two or three of them <= 1, Jepsen et al. 2008) after the LP
  // converges: each round adds the most violated ones and generates columns
  // again (pricing counts their duals, which only grow along a sequence).
  int cut_rounds = 20;
  int cuts_per_round = 50;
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
  bool all_vehicle_rows = true;  // false: too many of Hall's rows, only "at most NV routes" (weaker, valid)
  int cut_rounds = 0;            // rounds of subset-row cuts done
  size_t cuts = 0;               // subset-row cuts added
  double seconds = 0;
};

// Throws InputError for a day of more than kMaxUsers users. Polls stop:
// interrupted, the result keeps the best bound found so far (-inf if none).
ColumnGenerationResult column_generation_bound(const Instance& inst, const ColumnGenerationOptions& options,
                                               StopToken& stop);

// Splitting the range of the max OT (branching on z at the root): a plan
// whose max OT lies in [lo, hi] has every route within hi and z >= lo, so
// the LP with cap hi and z >= lo bounds it, and the least bound over
// intervals that cover [0, options.ot_cap] is a bound on the optimum.
// Best-first: the interval with the least bound is halved (two LPs), up to
// `solves` LPs, while its bound is below upper_bound. root_bound: the bound
// over the whole range (column_generation_bound with these options).
// Nothing to split without a max term (w_max = 0) or without a cap.
struct MaxTermSplit {
  double bound = -std::numeric_limits<double>::infinity();
  int solves = 0;     // column-generation runs
  int intervals = 1;  // leaves at the end
};
MaxTermSplit max_term_split_bound(const Instance& inst, const ColumnGenerationOptions& options, double root_bound,
                                  double upper_bound, int solves, StopToken& stop);

}  // namespace nctd::exact
