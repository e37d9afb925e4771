// nctd solve DAY --method M: plans the day through solve() (engine/solve.h)
// and reports the plan the shared evaluator scored. The method options are
// the registry's (engine/registry.h), declared once; this file only turns
// them into flags.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "apps/commands.h"
#include "apps/method_options.h"
#include "apps/output_options.h"
#include "apps/plan_output.h"
#include "apps/stop_signals.h"
#include "apps/travel_options.h"
#include "apps/weights_option.h"
#include "core/errors.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "io/instance_json.h"
#include "io/solution_json.h"

namespace nctd::cli {

using namespace nctd::engine;  // the engine layer: solve(), the registry, options

namespace {

// --export / --export-lp / --front: checked before the solve like -o; the method writes
// each file into a temporary file beside its target (CBC's writers need a
// file name), which is put in place after the solve, or removed on an error.
class ModelExports {
 public:
  ModelExports(const OptionValues& options, const std::vector<std::string>& inputs) {
    for (const char* name : {"export", "export-lp", "front"})
      if (options.given(name))
        entries_.push_back(
            {name,
             io::OutputTarget(std::string("--") + name, options.path(name), inputs, io::OutputTarget::Stdout::Refused),
             std::nullopt});
  }
  void add_targets_to(std::vector<const io::OutputTarget*>& all) const {
    for (const Entry& e : entries_) all.push_back(&e.target);
  }
  void stage_into(OptionValues& options) {
    for (Entry& e : entries_) {
      e.staged.emplace(e.target.stage());
      options.set(e.option, e.staged->temp_path());
    }
  }
  void commit() {
    for (Entry& e : entries_) {
      if (std::filesystem::file_size(e.staged->temp_path()) == 0)  // never put an empty model in place
        throw InternalError(e.target.option() + ": the method wrote nothing");
      e.staged->commit();
    }
  }

 private:
  struct Entry {
    std::string option;
    io::OutputTarget target;
    std::optional<io::StagedFile> staged;
  };
  std::vector<Entry> entries_;
};

void print_progress(const ProgressEvent& e) {
  std::string best = std::isfinite(e.objective) ? fmt::format("{:.3f}", e.objective) : "-";
  if (e.unassigned > 0) best += fmt::format(" ({} users unassigned)", e.unassigned);
  const std::string bound = std::isfinite(e.bound) ? fmt::format("  bound {:.3f}", e.bound) : "";
  fmt::print(stderr, "  [{:6.1f}s] iteration {:>8}  best {}{}\n", e.seconds, e.iteration, best, bound);
}

}  // namespace

Action add_solve_command(CLI::App& app) {
  struct Args {
    std::string instance, output, weights, lock;
    bool quiet = false, no_progress = false;
    io::LoadOptions travel;
    MethodFlags method;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Plan a day. Methods:\n" + method_list() +
          "The plan is scored by the shared evaluator; the schedule is printed and -o writes the full JSON.\n"
          "Default time limits: " +
          default_limits() +
          "; --max-iterations or --max-no-improvement without --time-limit run without one.\n"
          "Ctrl-C (SIGINT) or SIGTERM stops the run and writes the best plan found so far, marked interrupted.\n"
          "--allow-unassigned: when no plan found serves everybody, the plan serving the most users, status partial.\n"
          "Exit 0 feasible plan, 1 partial plan (--allow-unassigned), 4 no feasible plan found, 5 interrupted\n"
          "(best plan written), 2 bad input.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  CLI::Option* output =
      cmd->add_option("-o,--output", args->output, "write the full solution JSON here ('-' for stdout)");
  add_weights_option(*cmd, args->weights,
                     "the objective's weights, e.g. travel=1,stay=0,mean=1,max=0 (deviation: docs/DEVIATION.md)");
  cmd->add_option("--lock", args->lock,
                  "a plan (solution JSON) whose routes marked \"locked\": true are kept as they are (vehicle, users, "
                  "order, given pickups) while the method plans the other users on the other vehicles, and whose "
                  "routes marked \"locked\": \"vehicle\" keep their users in their vehicle (any order, others may "
                  "join)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", args->quiet, "print neither progress nor the schedule");
  cmd->add_flag("--no-progress", args->no_progress, "no progress lines while solving");
  add_travel_options(*cmd, args->travel);
  add_method_flags(*cmd, args->method);
  return [args, cmd, output] {
    SolveRequest request = method_request(*cmd, args->method);
    // Every output is checked before the (possibly long) solve starts.
    const std::vector<std::string> inputs = {args->instance, args->travel.travel_table,
                                             cmd->count("--warm-start") ? args->method.texts["warm-start"] : "",
                                             args->lock};
    const auto json_out = given_output(*output, "-o", args->output, inputs);
    ModelExports exports(request.options, inputs);
    std::vector<const io::OutputTarget*> all_outputs;
    if (json_out) all_outputs.push_back(&*json_out);
    exports.add_targets_to(all_outputs);
    io::require_distinct(all_outputs);

    const Instance inst = io::load_instance(args->instance, args->travel);
    if (!args->weights.empty()) request.weights = objective_for(inst, args->weights).weights();
    if (cmd->count("--warm-start")) {
      const std::string path =
          std::get<std::string>(parse_option(*find_option("warm-start"), args->method.texts["warm-start"]));
      request.initial = io::load_solution(path, inst);
    }
    if (!args->lock.empty()) {
      request.lock = io::load_solution(args->lock, inst);
      if (std::none_of(request.lock->routes.begin(), request.lock->routes.end(),
                       [](const Route& r) { return r.locked || r.locked_to_vehicle; }))
        throw InputError("--lock", args->lock + " marks no route \"locked\": true or \"vehicle\"");
    }
    if (!args->quiet && !args->no_progress) request.on_progress = print_progress;
    request.interrupt = interrupt_flag();

    exports.stage_into(request.options);
    SolveReport report;
    {
      StopSignals signals;
      report = solve(inst, request);
    }
    exports.commit();  // the model was written whether or not a plan was found
    if (!args->quiet) {
      fmt::print(stderr, "{}: {} after {} iteration{} in {:.2f} s (stopped: {})\n", report.method,
                 to_string(report.status), report.iterations, report.iterations == 1 ? "" : "s", report.seconds,
                 to_string(report.stop_reason));
      for (const std::string& note : report.notes) fmt::print(stderr, "{}: {}\n", report.method, note);
    }
    if (!report.solution) {
      if (report.status == Status::Infeasible)
        fmt::print(stderr, "nctd: the model is infeasible: no plan satisfies every constraint\n");
      fmt::print(stderr,
                 "nctd: method {} found no feasible plan for {}{}; `nctd check {}` explains provably unservable users, "
                 "and --allow-unassigned returns the plan serving the most users with what would admit the rest\n",
                 report.method, inst.name(),
                 report.stop_reason == StopReason::Interrupted ? " before it was interrupted" : "", args->instance);
      return int(kExitNoSolution);
    }
    emit_plan(inst, *report.solution, *report.evaluation, json_out, args->quiet, report.unassigned,
              report.unassigned_set_hint);
    if (report.status == Status::Interrupted) return int(kExitInterrupted);
    return plan_exit_code(*report.evaluation);
  };
}

}  // namespace nctd::cli
