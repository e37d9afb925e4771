// nctd solve DAY --method M: plans the day and reports through the shared evaluator.
#include <fmt/core.h>

#include <chrono>

#include "apps/commands.h"
#include "apps/plan_output.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "io/instance_json.h"
#include "search/insertion.h"

namespace nctd::cli {

namespace {

struct SolveArgs {
  std::string instance, output, method = "insertion";
  double time_limit = -1;  // < 0: the method's default
  uint64_t seed = 1;
  bool quiet = false;
};

std::optional<Solution> run_method(const Instance& inst, const SolveArgs& a) {
  if (a.method == "insertion") return construct_cheapest_insertion(inst);
  throw InputError("--method", "unknown method \"" + a.method + "\"");
}

}  // namespace

Action add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Plan a day. Methods: 'insertion' (cheapest feasible insertion, instant).\n"
      "The plan is scored by the shared evaluator; the schedule is printed and -o writes the full JSON.\n"
      "Exit 0 feasible plan, 4 no feasible plan found, 2 bad input.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("-m,--method", args->method, "insertion")->capture_default_str();
  cmd->add_option("-t,--time-limit", args->time_limit, "wall-clock limit in seconds")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "random seed (stochastic methods)")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "write the full solution JSON here ('-' for stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "do not print the schedule");
  return [args] {
    const Instance inst = io::load_instance(args->instance);
    const auto start = std::chrono::steady_clock::now();
    std::optional<Solution> sol = run_method(inst, *args);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!sol) {
      fmt::print(stderr, "nctd: method {} found no feasible plan for {}; `nctd check {}` explains provably unservable users\n",
                 args->method, inst.name(), args->instance);
      return int(kExitNoSolution);
    }
    sol->method = args->method;
    sol->runtime_ms = ms;
    const Evaluation ev = evaluate(inst, *sol);
    emit_plan(inst, *sol, ev, args->output, args->quiet);
    return plan_exit_code(ev);
  };
}

}  // namespace nctd::cli
