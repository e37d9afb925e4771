#pragma once
// The labelling run behind `nctd label` (docs/LABELS.md): every instance of
// a source (generated, or files) solved by a labeller (the engine's search or
// milp, through engine::solve), its plan re-scored by the evaluator and
// written as a record of a label set (learn/label_set.h).
//
// - Parallel: `jobs` worker threads take the next instance from a shared
//   counter; a label depends only on its instance, the labeller settings and
//   the seed, never on the number of jobs (with an iteration budget the
//   records are identical; a time limit makes the search load-dependent).
// - Resumable: each finished record is appended, one line, flushed, to a
//   journal `<output>.partial`; a run that finds a journal with the same
//   header keeps its complete records and labels only the rest (a truncated
//   last line, from a crash mid-write, is dropped). A journal with another
//   header is refused, naming the field.
// - Shardable: a Shard labels only its indices; merge_label_sets joins
//   finished shards into the file one unsharded run writes.
// - Stoppable: the interrupt flag (a signal) stops the workers; the running
//   solves are stopped through their stop token and their labels discarded;
//   the journal keeps every finished one.
// The finished set is written atomically (io::OutputTarget) only when every
// instance has its record; then the journal is removed.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/options.h"
#include "learn/label_set.h"

namespace nctd::learn {

// The methods that may label: those whose MethodInfo says labeller (search, milp, exact).
std::vector<std::string> labeller_methods();
// Options that cannot apply to a whole set: a file per instance, a solver log
// that would interleave across jobs and hide the progress, or a partial plan
// (a label serves everybody).
bool labelling_option(const std::string& name);

// Every option `method` reads that a labelling run can use, with the value
// the run uses: given, else the default (time-limit: engine's
// effective_time_limit; null for none). InputError naming the option for a
// method that is not a labeller, an option it does not read, or one that
// needs a file per instance (warm-start, export, export-lp) or would
// interleave solver logs (log-level).
LabellerSettings labeller_settings(const std::string& method, const engine::OptionValues& options);

struct LabelProgress {
  int done = 0;                  // records in the set so far (kept ones included)
  int total = 0;                 // instances of the run (its shard)
  int kept = 0;                  // records taken over from the journal
  int without_plan = 0;          // records whose labeller found no feasible plan
  int without_sequence = 0;      // records with a plan but no sequence (seats)
  int proven = 0;                // records whose status is optimal (the labeller proved the plan optimal)
  double seconds = 0;            // since the run started
  double labels_per_minute = 0;  // this run's new records
  double eta_s = -1;             // seconds to go at that rate; < 0 while unknown
};

struct LabellingRequest {
  LabelSource source;              // Generated: family, users, count, first_seed, ...
  std::vector<std::string> files;  // Files: the instance files (source.count = their number)
  std::string method = "search";
  engine::OptionValues options;                      // the labeller's options as given (registry names)
  RouteOrder route_order = RouteOrder::FirstPickup;  // how each sequence orders its routes (learn/sequence.h)
  std::optional<Shard> shard;
  int jobs = 1;                                  // worker threads; 0: one per core
  std::string output;                            // the finished set; the journal is output + ".partial"
  bool force = false;                            // replace an existing output
  const std::atomic<bool>* interrupt = nullptr;  // set by a signal: stop, keep the journal
  // At the start, at each new record (at most one call per interval; a
  // record finished sooner is reported when the interval ends) and at the end.
  std::function<void(const LabelProgress&)> on_progress;
  double progress_interval_s = 1;
  // Stops the run as an interrupt would once this many new records are in
  // the journal (< 0: never); for tests of resuming.
  long stop_after_records = -1;
};

struct LabellingSummary {
  LabelProgress counts;      // as at the end
  bool interrupted = false;  // stopped before every record was made; the journal holds the finished ones
  int jobs = 1;              // worker threads used
  std::string output, journal;
};

// The header a request's set carries (validates the source, shard and
// labeller; InputError naming the option).
LabelSetHeader labelling_header(const LabellingRequest& request);

// Runs (or continues) the labelling. InputError, before any solve, for a bad
// request, an output that exists (without force) or cannot be written, or a
// journal made with other settings. An error during the run (an instance the
// generator cannot make, a solver failure) stops the workers and is
// rethrown; the journal keeps every finished record.
LabellingSummary run_labelling(const LabellingRequest& request);

struct MergeSummary {
  int records = 0;
  int without_plan = 0;
  int without_sequence = 0;
  int proven = 0;  // status optimal
};

// Joins finished shards (or any finished sets of the same source and
// labeller) into one set whose header has no shard, records by index:
// byte for byte the file one unsharded run writes (runtime_ms aside).
// InputError naming the file and field when headers differ in anything but
// the shard, a shard is given twice, an input is not a finished set, an index
// is in two inputs or in none, or the output exists (without force).
MergeSummary merge_label_sets(const std::vector<std::string>& inputs, const std::string& output, bool force);

}  // namespace nctd::learn
