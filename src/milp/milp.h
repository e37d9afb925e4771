#pragma once
// Public API of the MILP method (paper sec. 3, SPEC §4): build the model,
// solve it with COIN-OR CBC, export it as MPS/LP. No COIN header leaks here.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/stop.h"

namespace nctd::milp {

// Outcomes use the project's one Status (core/status.h): Optimal (proven),
// Feasible (stopped with an incumbent), Infeasible (proven), NoSolution
// (stopped before any incumbent). A failure of CBC, or an answer that cannot
// be read as a plan, is not a status: MilpResult::error says what happened.

struct MilpOptions {
  int threads = 1;
  uint64_t seed = 0;              // CBC takes an int: narrowed there, recorded in full
  int log_level = 0;              // 0 silent; 1 CBC's own log on stderr; 2 adds Clp's
  bool use_all_vehicles = false;  // the paper's fac_in/fac_out equalities (SPEC §2)
  bool tight_big_m = false;       // smallest valid M per constraint instead of one M
  double big_m = 300;             // the paper's M; raised when too small for the instance
  bool strengthen = false;        // ModelOptions::strengthen: aggregated stay rows (not the paper's model)
  // First incumbent: this plan if given, else (warm_start_heuristic)
  // construct_cheapest_insertion(inst). Must be feasible per evaluate.
  std::optional<Solution> warm_start;
  bool warm_start_heuristic = true;
  std::string export_mps, export_lp;   // file paths; empty = no export
  std::optional<Objective> objective;  // default: the instance's weights
  // New incumbents, and the bound at most once a second (iteration = nodes).
  ProgressFn on_progress;
};

struct MilpResult {
  Status status = Status::NoSolution;
  std::optional<Solution> solution;  // routes from x, vehicle = k; method "milp"
  double objective = 0;              // CBC's incumbent value (+inf without one)
  double evaluated_objective = 0;    // nctd::evaluate of `solution` (+inf without one)
  double best_bound = 0;             // CBC's best possible objective
  double gap = 0;                    // (objective - best_bound) / max(|objective|, 1e-9)
  double lp_bound = 0;               // root LP relaxation, before cuts
  double seconds = 0;                // wall clock of solve_milp
  long nodes = 0;
  bool warm_start_given = false;    // a warm start was offered to CBC
  bool warm_start_used = false;     // CBC accepted it as its first incumbent
  double warm_start_objective = 0;  // its objective per evaluate
  double big_m_used = 0;            // largest M in the model
  double big_m_required = 0;        // least M valid for this instance
  bool big_m_raised = false;        // options.big_m was too small and was raised
  int num_columns = 0, num_rows = 0, num_integer = 0;
  double build_seconds = 0;        // model building (and export)
  double warm_start_seconds = 0;   // finding and encoding the warm start
  std::vector<std::string> notes;  // human-readable remarks (M raised, warm start rejected, ...)
  std::string error;               // non-empty: CBC failed or its answer was unusable (then no solution)
};

// The time limit and interrupts come from stop: model building and the warm
// start count against it, and CBC is stopped through its event handler.
MilpResult solve_milp(const Instance& inst, const MilpOptions& options, StopToken& stop);

// Writes the model of `options` (use_all_vehicles, big-M choices) without
// solving; an empty path skips that format. Throws InputError (naming the path) when a
// file cannot be written.
void export_milp(const Instance& inst, const MilpOptions& options, const std::string& mps_path,
                 const std::string& lp_path);

}  // namespace nctd::milp
