#pragma once
// `nctd experiment CONFIG`: every cell (method, instance, run) of a campaign
// solved through the engine's one solve() (the plan re-scored by the
// evaluator there) and stored in the campaign's database as it finishes.
//
// - Parallel: `jobs` worker threads take the next cell from a shared
//   counter (a time-limited method's result then depends on the load, as
//   anywhere; iteration budgets do not).
// - Resumable: cells already in the database are skipped; a killed run
//   loses only the cells that were running (each is one transaction).
// - Shardable: --shard k/n solves only cells with index % n == k - 1
//   (config.h's enumeration order); merge_stores joins the shards' files.
// - Stoppable: the interrupt flag stops the running solves (their cells are
//   not stored: an interrupted solve is not the method's result) and the
//   workers; everything finished stays.
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "core/shard.h"
#include "experiment/config.h"

namespace nctd::experiment {

struct RunProgress {
  int done = 0;   // cells in the database (of this shard)
  int total = 0;  // cells of this shard
  int kept = 0;   // found finished at the start
  double seconds = 0;
  double eta_s = -1;  // < 0 while unknown
};

struct RunRequest {
  std::string config_path;
  std::string database;  // default: the config's name + ".db" in the working directory
  std::optional<Shard> shard;
  int jobs = 1;  // 0: one per core
  const std::atomic<bool>* interrupt = nullptr;
  std::function<void(const RunProgress&)> on_progress;
  double progress_interval_s = 2;
  long stop_after_cells = -1;  // stop as an interrupt would after this many new cells (tests)
};

struct RunSummary {
  RunProgress counts;
  bool interrupted = false;
  std::string database;
};

// InputError before any solve for a bad configuration, a database made for
// another configuration or a bad shard. An error inside a cell (a solver
// failure) stops the workers and is rethrown; finished cells stay stored.
RunSummary run_experiment(const RunRequest& request);

// --jobs as the runner takes it: 0 is one per core; InputError("--jobs") outside 0..256.
int resolve_jobs(int jobs);
// The database a request writes: request.database, or the config's name + ".db".
std::string database_path(const RunRequest& request, const Config& config);

// The machine as the store records it: CPU model, cores.
std::string machine_description();
// The nctd commit this binary was built from (git, at build time), or "unknown".
std::string build_commit();

}  // namespace nctd::experiment
