// nctd solve DAY --method M: plans the day and reports through the shared evaluator.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "apps/commands.h"
#include "apps/plan_output.h"
#include "apps/travel_options.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "io/instance_json.h"
#include "io/solution_json.h"
#include "milp/milp.h"
#include "search/insertion.h"
#include "search/search.h"

namespace nctd::cli {

namespace {

struct SolveArgs {
  std::string instance, output, method = "search";
  double time_limit = -1;  // < 0: the method's default
  uint64_t seed = 1;
  bool quiet = false, no_progress = false;
  io::LoadOptions travel;
  // search
  long max_iterations = -1;
  // milp
  int threads = 1, log_level = 0;
  std::string warm_start, export_mps, export_lp;
  bool no_warm_start = false, use_all_vehicles = false, tight_big_m = false;
  double big_m = 300;
};

constexpr double kDefaultSearchSeconds = 2;
constexpr double kDefaultMilpSeconds = 60;

double limit_or(const SolveArgs& a, double fallback) { return a.time_limit >= 0 ? a.time_limit : fallback; }

std::optional<Solution> run_search(const Instance& inst, const SolveArgs& a) {
  SearchOptions opt;
  opt.time_limit_s = limit_or(a, kDefaultSearchSeconds);
  opt.seed = a.seed;
  opt.max_iterations = a.max_iterations;
  if (!a.warm_start.empty()) opt.initial = io::load_solution(a.warm_start, inst);
  if (!a.no_progress && !a.quiet && opt.time_limit_s >= 5) {
    opt.on_progress = [](const SearchProgress& p) {
      fmt::print(stderr, "  [{:6.1f}s] iteration {:>8}  best objective {:.3f}{}\n", p.seconds, p.iteration,
                 p.best_objective, p.best_unassigned ? fmt::format(" ({} users unassigned)", p.best_unassigned) : "");
    };
  }
  SearchResult r = solve_search(inst, opt);
  if (!a.quiet)
    fmt::print(stderr, "search: {} after {} iterations in {:.2f} s (seed {})\n", r.status, r.iterations, r.seconds,
               a.seed);
  if (r.best) {
    r.best->seed = a.seed;
    r.best->status = r.status;
    r.best->stats["iterations"] = double(r.iterations);
  }
  return r.best;
}

std::optional<Solution> run_milp(const Instance& inst, const SolveArgs& a) {
  MilpOptions opt;
  opt.time_limit_s = limit_or(a, kDefaultMilpSeconds);
  opt.threads = a.threads;
  opt.seed = a.seed;
  opt.log_level = a.log_level;
  opt.use_all_vehicles = a.use_all_vehicles;
  opt.tight_big_m = a.tight_big_m;
  opt.big_m = a.big_m;
  opt.warm_start_heuristic = !a.no_warm_start;
  if (!a.warm_start.empty()) opt.warm_start = io::load_solution(a.warm_start, inst);
  opt.export_mps = a.export_mps;
  opt.export_lp = a.export_lp;
  if (!a.no_progress && !a.quiet) {
    opt.on_progress = [](const MilpProgress& p) {
      fmt::print(stderr, "  [{:6.1f}s] incumbent {:>10}  bound {:10.3f}  gap {:>7}  nodes {}{}\n", p.seconds,
                 std::isfinite(p.incumbent) ? fmt::format("{:.3f}", p.incumbent) : "-", p.best_bound,
                 std::isfinite(p.gap) ? fmt::format("{:.2f}%", 100 * p.gap) : "-", p.nodes,
                 p.new_incumbent ? "  *" : "");
    };
  }
  MilpResult r = solve_milp(inst, opt);
  if (!a.quiet) {
    fmt::print(stderr, "milp: {} in {:.1f} s; objective {} bound {:.4f} gap {} LP bound {:.4f} nodes {}\n",
               to_string(r.status), r.seconds, std::isfinite(r.objective) ? fmt::format("{:.4f}", r.objective) : "-",
               r.best_bound, std::isfinite(r.gap) ? fmt::format("{:.2f}%", 100 * r.gap) : "-", r.lp_bound, r.nodes);
    fmt::print(stderr, "milp: {} columns, {} rows, M = {}; warm start {}\n", r.num_columns, r.num_rows, r.big_m_used,
               !r.warm_start_given ? "none" : r.warm_start_used ? fmt::format("accepted ({:.4f})", r.warm_start_objective)
                                                                : "offered but not used");
    for (const auto& note : r.notes) fmt::print(stderr, "milp: {}\n", note);
  }
  if (r.status == MilpStatus::Error) throw InternalError("CBC failed: " + r.error);
  if (r.status == MilpStatus::Infeasible)
    fmt::print(stderr, "milp: the model is infeasible: no plan satisfies every constraint\n");
  if (r.solution) {
    r.solution->status = to_string(r.status);
    r.solution->stats["best_bound"] = r.best_bound;
    r.solution->stats["gap"] = r.gap;
    r.solution->stats["lp_bound"] = r.lp_bound;
    r.solution->stats["nodes"] = double(r.nodes);
    r.solution->stats["milp_objective"] = r.objective;
  }
  return r.solution;
}

// Options that only some methods read; giving one to another method is an
// error rather than silently ignored.
struct MethodOption {
  const char* name;
  std::vector<std::string> methods;
};
const std::vector<MethodOption>& method_options() {
  static const std::vector<MethodOption> table{
      {"--time-limit", {"search", "milp"}}, {"--seed", {"search", "milp"}},     {"--warm-start", {"search", "milp"}},
      {"--max-iterations", {"search"}},     {"--no-warm-start", {"milp"}},       {"--threads", {"milp"}},
      {"--log-level", {"milp"}},            {"--export", {"milp"}},              {"--export-lp", {"milp"}},
      {"--use-all-vehicles", {"milp"}},     {"--tight-big-m", {"milp"}},         {"--big-m", {"milp"}},
  };
  return table;
}

void check_options_fit_method(const CLI::App& cmd, const std::string& method) {
  for (const MethodOption& o : method_options()) {
    if (cmd.count(o.name) == 0) continue;
    if (std::find(o.methods.begin(), o.methods.end(), method) != o.methods.end()) continue;
    std::string list;
    for (const auto& m : o.methods) list += (list.empty() ? "" : " or ") + m;
    throw InputError(o.name, "applies to --method " + list + ", not " + method);
  }
}

std::optional<Solution> run_method(const Instance& inst, const SolveArgs& a) {
  if (a.method == "insertion") return construct_cheapest_insertion(inst);
  if (a.method == "search") return run_search(inst, a);
  if (a.method == "milp") return run_milp(inst, a);
  throw InputError("--method", "unknown method \"" + a.method + "\" (insertion, search, milp)");
}

}  // namespace

Action add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Plan a day. Methods:\n"
      "  search     iterated local search with ruin-and-recreate (default; --time-limit default 2 s)\n"
      "  milp       the paper's MILP on COIN-OR CBC (--time-limit default 60 s), warm-started from the\n"
      "             insertion heuristic or --warm-start FILE; reports bound and gap; --export writes MPS/LP\n"
      "  insertion  cheapest feasible insertion (instant)\n"
      "The plan is scored by the shared evaluator; the schedule is printed and -o writes the full JSON.\n"
      "Exit 0 feasible plan, 4 no feasible plan found, 2 bad input.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("-m,--method", args->method, "search | milp | insertion")->capture_default_str();
  cmd->add_option("-t,--time-limit", args->time_limit, "wall-clock limit in seconds (search, milp)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "random seed (search; CBC's seed for milp)")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "write the full solution JSON here ('-' for stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "print neither progress nor the schedule");
  cmd->add_flag("--no-progress", args->no_progress, "no progress lines while solving");
  add_travel_options(*cmd, args->travel);
  cmd->add_option("--max-iterations", args->max_iterations,
                  "search: stop after this many iterations (deterministic across machines)");
  cmd->add_option("--warm-start", args->warm_start, "milp: first incumbent; search: starting plan (solution JSON)");
  cmd->add_flag("--no-warm-start", args->no_warm_start, "milp: do not start from the insertion heuristic");
  cmd->add_option("--threads", args->threads, "milp: CBC threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_option("--log-level", args->log_level, "milp: 0 silent, 1 CBC log, 2 with Clp")->check(CLI::Range(0, 2));
  cmd->add_option("--export", args->export_mps, "milp: write the model as MPS to this file");
  cmd->add_option("--export-lp", args->export_lp, "milp: write the model as LP to this file");
  cmd->add_flag("--use-all-vehicles", args->use_all_vehicles, "milp: the paper's form, every vehicle used exactly once");
  cmd->add_flag("--tight-big-m", args->tight_big_m, "milp: smallest valid big-M per constraint");
  cmd->add_option("--big-m", args->big_m, "milp: the big-M constant (raised when invalid)")->capture_default_str();
  return [args, cmd] {
    if (args->method == "insertion" || args->method == "search" || args->method == "milp")
      check_options_fit_method(*cmd, args->method);
    const Instance inst = io::load_instance(args->instance, args->travel);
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
