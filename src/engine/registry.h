#pragma once
// The method registry (docs/ARCHITECTURE.md, after VROOM's Input::solve): each
// method is a name, a summary, the options it reads (declared once in
// option_table()), its default time limit and a function. A new method plugs
// in here (registry.cpp's list), not into the CLI, the benchmarks or the
// service, which all go through solve() (engine/solve.h).
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/status.h"
#include "core/stop.h"
#include "engine/options.h"

namespace nctd::engine {

// What a method gets: the day, the objective to minimise, its options, the
// seed, a starting plan (only when it reads "warm-start"), the run's stop
// token and a progress sink (already throttled by solve()).
struct MethodContext {
  const Instance& instance;
  const Objective& objective;
  const OptionValues& options;
  uint64_t seed;
  const std::optional<Solution>& initial;
  StopToken& stop;
  const ProgressFn& progress;
};

// What a method returns; solve() re-scores the plan with the evaluator and
// stamps provenance, so a method sets neither.
struct MethodOutcome {
  std::optional<Solution> plan;        // routes and the method's figures in stats
  Status status = Status::NoSolution;  // Optimal, Feasible, Infeasible or NoSolution
  long iterations = 0;
  std::vector<std::string> notes;  // human-readable remarks for the log
  // When plan is none and the method reads "allow-unassigned": the plan serving the most users it found.
  std::optional<Solution> partial;
  // Figures of the run that stand without a plan (the MILP's size, root LP bound, nodes, warm start), for
  // benchmarks and logs; SolveReport::run_stats.
  std::map<std::string, double> run_stats;
};

struct MethodInfo {
  std::string name;
  std::string summary;  // one line for --help
  // Default wall-clock limit; +inf: the method runs to completion.
  double default_time_limit_s = std::numeric_limits<double>::infinity();
  std::vector<std::string> options;  // names from option_table() it reads
  std::function<MethodOutcome(const MethodContext&)> run;
  // Prices plans through the Objective (plan_cost / delta), so that it plans
  // the rest of a locked day under the whole plan's cost (solve --lock).
  // The MILP and the exact method build their own models from the weights.
  bool plans_under_locks = true;
  // Keeps users with a fixed vehicle (SPEC §8) in it; the exact method's
  // master prices vehicles by seat kinds alone, so it refuses such days.
  bool plans_fixed_vehicles = true;
  // Keeps each vehicle within its shift (docs/PROBLEM.md): set by the methods whose every route check knows its
  // vehicle (search, hgs, insertion, milp). The exact method's and the evolutionary split's routes are vehicle-free,
  // and the learned dispatcher sees no shift in its features, so they refuse such days by name.
  bool plans_shifts = false;
  // Plans second and further trips (params.max_trips > 1, docs/PROBLEM.md "Multi-trip"): search only, whose
  // slots are (vehicle, trip) pairs kept in turnaround order; every other method refuses such a day by name.
  bool plans_trips = false;
  // Honours every objective in its own scoring: a deviation weight (SPEC §8),
  // the total aggregate and a vehicle cost (docs/VRPTW.md). The exact
  // method's route enumeration caps and prices routes by the paper's
  // mean-max form and segment figures alone, so it refuses the others. A
  // method that honours all but the deviation weight sets prices_deviation
  // false instead.
  bool general_objective = true;
  // Prices a deviation weight (SPEC §8), whose route cost depends on the
  // whole schedule; the population search's segments price the others only.
  bool prices_deviation = true;
  // Its run is one long CBC solve (milp, exact): COIN-OR keeps process-wide
  // state, so the experiment runner gives such cells the process's one CBC
  // turn and the labeller refuses --jobs > 1 for them. (hgs's short route
  // recombination calls on small days do not take the turn: nctd blocks
  // SIGINT in every thread, so Clp's handler, the state in question, never
  // runs; docs/SEARCH.md.)
  bool cbc_exclusive = false;
  // Its plans are labels for the learned dispatcher (nctd label --method):
  // the best plans a method finds, not a policy's own.
  bool labeller = false;
  // Stats of its plans that bound the model it solved (bound, gap, LP
  // bound): solve() drops them when the plan is joined to locked routes,
  // since they bound nothing of the whole day.
  std::vector<std::string> bound_stats;
  // Options that only this method (or its family) reads, declared with it
  // rather than in the engine's table: register_method adds them to
  // option_table() (the learned methods' --model, --samples ...).
  std::vector<OptionSpec> declares;

  bool reads(const std::string& option) const;
};

// Every option any method reads, each declared once: the engine's, then those
// the registered methods declare (a deque: references stay valid as it grows).
const std::deque<OptionSpec>& option_table();
const OptionSpec* find_option(const std::string& name);

// The built-in methods, then the registered ones, in that order.
const std::vector<MethodInfo>& methods();
// Adds a method that lives outside the engine (the learned dispatcher, whose
// LibTorch half the engine must not depend on), and the options it declares.
// Call before the first solve, from one thread (the CLI does it at start-up).
// InternalError when a method of that name exists, or an option it declares
// exists with another declaration.
void register_method(MethodInfo method);
// InputError("method", ...) listing the known methods when name is unknown.
const MethodInfo& find_method(const std::string& name);

// The methods (one file each).
MethodInfo search_method();
MethodInfo hgs_method();
MethodInfo milp_method();
MethodInfo exact_method();
MethodInfo insertion_method();
MethodInfo nsga2_method();
MethodInfo moead_method();

}  // namespace nctd::engine
