#pragma once
// `nctd experiment CONFIG --dry-run`: what a run would do, without solving
// or writing anything (no database is created): the cells per method and in
// all (of the shard, with --shard), how many the database (--db) holds
// finished already, and how long the rest would take:
//   - a method with a time limit (effective_time_limit: its --time-limit, or
//     the method's default where no iteration budget is given): that limit
//     per cell, an upper bound;
//   - else the mean seconds of its cells finished in the database;
//   - else unknown (no figure is made up: the total is then a lower bound
//     and names the methods left out).
// With --jobs J the cells run J at a time, MILP and exact cells one at a time
// (as the runner does): wall = max(T_exclusive, (T_exclusive + T_other) / J).
#include <optional>
#include <string>
#include <vector>

#include "experiment/runner.h"

namespace nctd::experiment {

struct DryRunMethod {
  std::string label, method;
  int cells = 0, finished = 0;
  bool exclusive = false;                  // MILP / exact: one at a time
  std::optional<double> seconds_per_cell;  // nullopt: unknown
  std::string basis;                       // "time limit", "mean of 3 finished cells", or why unknown
};

struct DryRun {
  std::string database;
  bool database_exists = false;
  int jobs = 1;
  std::vector<DryRunMethod> methods;
  int cells = 0, finished = 0;
  double known_seconds = 0;          // the wall-clock estimate of the cells left whose methods have a figure
  std::vector<std::string> unknown;  // methods with cells left and no figure
};

// InputError as run_experiment gives it (a bad config, shard or --jobs; a
// database made for another configuration), before anything is solved.
DryRun dry_run(const RunRequest& request);
std::string dry_run_text(const DryRun& plan);

}  // namespace nctd::experiment
