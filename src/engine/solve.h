#pragma once
// The one entry point for planning a day: solve(instance, request) -> report.
// The CLI, bench/, and the coming experiment runner and service call it; it
// validates the request against the method's declared options, builds the
// objective and the stop token (time, iterations, no improvement, interrupt),
// throttles progress to a steady rate, runs the method, re-scores its plan
// with the evaluator and stamps provenance once.
#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/status.h"
#include "core/stop.h"
#include "engine/options.h"
#include "search/relaxation.h"

namespace nctd::engine {

struct SolveRequest {
  std::string method;                            // empty: the default (resolved_method)
  OptionValues options;                          // parsed values, names from option_table()
  std::optional<Weights> weights;                // default: the instance's params weights
  std::optional<Solution> initial;               // starting plan; only for methods that read "warm-start"
  const std::atomic<bool>* interrupt = nullptr;  // set by a signal handler: stop with the best plan
  ProgressFn on_progress;                        // steady: at most one event per progress_interval_s
  double progress_interval_s = 1;
  // --lock: a plan whose routes marked locked are kept as they are; the method plans the rest (engine/locks.h).
  std::optional<Solution> lock;
  // The objective's fixed part (Objective::Fixed): set by solve() for the rest of a locked day.
  Objective::Fixed fixed_part;
};

struct SolveReport {
  std::string method;
  Status status = Status::NoSolution;
  std::optional<Solution> solution;      // feasible, provenance stamped; absent when none (status partial: the
                                         // plan serving the most users found, under --allow-unassigned)
  std::optional<Evaluation> evaluation;  // of solution, with the request's weights
  StopReason stop_reason = StopReason::None;
  double time_limit_s = 0;  // the limit the run had (+inf: none)
  double seconds = 0;       // wall clock of solve(), the method's setup included
  long iterations = 0;
  Weights weights;
  std::vector<std::string> notes;
  std::vector<search::UnassignedUser> unassigned;  // status partial: who is left out and what would admit them
  std::string unassigned_set_hint;                 // status partial: one change that admits them all, if found
  std::map<std::string, double> run_stats;         // the method's figures of the run (MethodOutcome::run_stats)
};

// Throws InputError for a bad request (unknown method, an option the method
// does not read, bad weights) and InternalError when a method's plan fails
// the evaluator.
SolveReport solve(const Instance& inst, const SolveRequest& request);

// The method a request runs: the one it names, else the default, hgs (the
// population search, docs/SEARCH.md), except where only search can go: a
// day whose objective prices deviation from the requested pickups, or
// --allow-unassigned (partial plans of an over-full day). Then search, and
// *why (when given) says so; it is left empty otherwise.
std::string resolved_method(const Instance& inst, const SolveRequest& request, std::string* why = nullptr);
inline constexpr const char* kDefaultMethod = "hgs";

// The request checks solve() starts with (unknown method, an option the
// method does not read, a warm start it does not take), for callers that
// run many solves and must refuse a bad request before the first one.
void validate_request(const SolveRequest& request);

// The time limit solve() applies: --time-limit when given; none when an
// iteration or no-improvement limit is given without it (no hidden default
// cuts an explicit budget); else the method's default (method empty: the
// default method's).
double effective_time_limit(const std::string& method, const OptionValues& options);

}  // namespace nctd::engine
