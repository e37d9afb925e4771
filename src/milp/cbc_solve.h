#pragma once
// One CBC branch-and-cut run on a LinearProgram, with CBC's codes mapped
// once to our Status (docs/ARCHITECTURE.md point 8).
#include <functional>
#include <vector>

#include "milp/linear_program.h"
#include "milp/milp.h"

namespace nctd::milp {

struct CbcSettings {
  StopToken* stop = nullptr;  // required: CBC's time limit is its remaining time; polled at CBC's events
  int threads = 1;
  int seed = 0;
  int log_level = 0;
  const std::vector<double>* warm_start = nullptr;  // column values, or none
  // The caller checked every row and bound of the warm start (within 1e-6):
  // CBC takes it as it is. Otherwise CBC checks it (an LP with the integers
  // fixed: seconds at N = 150), stopped like every LP of the run.
  bool warm_start_verified = false;
  ProgressFn on_progress;
  // The root LP by the dual simplex rather than Clp's automatic choice: for
  // models with many more columns than rows (set partitioning).
  bool dual_simplex = false;
};

struct CbcOutcome {
  Status status = Status::NoSolution;
  std::vector<double> values;  // best solution's columns (empty without one)
  double objective = kInf;
  double best_bound = -kInf;
  double lp_bound = -kInf;
  long nodes = 0;
  bool warm_start_accepted = false;
  std::string error;  // non-empty: CBC failed (status is then meaningless)
};

CbcOutcome run_cbc(const LinearProgram& lp, const CbcSettings& settings);

// (objective - bound) / max(|objective|, 1e-9); +inf without an incumbent.
double relative_gap(double objective, double bound);

}  // namespace nctd::milp
