#include "engine/solve.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "core/errors.h"
#include "engine/registry.h"

namespace nctd::engine {

namespace {

// Forwards the method's events at a steady rate: the first, then at most
// one per interval (the latest state at that moment).
ProgressFn throttled(const ProgressFn& sink, double interval_s) {
  if (!sink) return {};
  auto last = std::make_shared<double>(-std::numeric_limits<double>::infinity());
  return [sink, interval_s, last](const ProgressEvent& e) {
    if (e.seconds - *last < interval_s) return;
    *last = e.seconds;
    sink(e);
  };
}

}  // namespace

void validate_request(const SolveRequest& r) {
  const MethodInfo& m = find_method(r.method);
  auto methods_reading = [](const std::string& option) {
    std::string list;
    for (const MethodInfo& other : methods())
      if (other.reads(option)) list += (list.empty() ? "" : " or ") + other.name;
    return list.empty() ? std::string("no method") : list;
  };
  for (const auto& [name, value] : r.options.all()) {
    if (!find_option(name)) throw InputError("--" + name, "unknown option");
    if (!m.reads(name))
      throw InputError("--" + name, "applies to --method " + methods_reading(name) + ", not " + m.name);
  }
  if (r.initial && !m.reads("warm-start"))
    throw InputError("--warm-start", "applies to --method " + methods_reading("warm-start") + ", not " + m.name);
}

double effective_time_limit(const std::string& method, const OptionValues& options) {
  if (options.given("time-limit")) return options.number("time-limit", 0);
  if (options.given("max-iterations") || options.given("max-no-improvement"))
    return std::numeric_limits<double>::infinity();
  return find_method(method).default_time_limit_s;
}

SolveReport solve(const Instance& inst, const SolveRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  validate_request(request);
  const MethodInfo& method = find_method(request.method);
  const Objective objective(request.weights ? *request.weights : Objective::weights_of(inst.params()));

  StopLimits limits;
  limits.time_limit_s = effective_time_limit(method.name, request.options);
  limits.max_iterations = request.options.integer("max-iterations", -1);
  limits.max_no_improvement = request.options.integer("max-no-improvement", -1);
  StopToken stop(limits, request.interrupt);
  const ProgressFn progress = throttled(request.on_progress, request.progress_interval_s);
  const uint64_t seed = request.options.seed("seed", 1);

  MethodOutcome out = method.run({inst, objective, request.options, seed, request.initial, stop, progress});

  SolveReport report;
  report.method = method.name;
  report.stop_reason = stop.reason();
  report.time_limit_s = limits.time_limit_s;
  report.iterations = out.iterations;
  report.weights = objective.weights();
  report.notes = std::move(out.notes);
  report.status = out.status;
  if (out.plan) {
    Solution sol = std::move(*out.plan);
    Evaluation ev = evaluate(inst, sol, objective);
    if (!ev.feasible)
      throw InternalError("method " + method.name + " returned a plan the evaluator rejects (" +
                          to_string(ev.violations.front().kind) + ": " + ev.violations.front().detail + ")");
    if (report.status != Status::Optimal)
      report.status = stop.reason() == StopReason::Interrupted ? Status::Interrupted : Status::Feasible;
    sol.method = method.name;
    sol.seed = method.reads("seed") ? std::optional<uint64_t>(seed) : std::nullopt;
    sol.status = report.status;
    if (method.reads("max-iterations")) sol.stats["iterations"] = static_cast<double>(out.iterations);
    report.solution = std::move(sol);
    report.evaluation = std::move(ev);
  } else if (out.partial && request.options.flag("allow-unassigned")) {
    // Every route must pass; only the users left out may be reported.
    Solution sol = std::move(*out.partial);
    Evaluation ev = evaluate(inst, sol, objective);
    for (const Violation& v : ev.violations)
      if (v.kind != ViolationKind::Uncovered)
        throw InternalError("method " + method.name + " returned a partial plan the evaluator rejects (" +
                            to_string(v.kind) + ": " + v.detail + ")");
    report.status = Status::Partial;
    sol.method = method.name;
    sol.seed = method.reads("seed") ? std::optional<uint64_t>(seed) : std::nullopt;
    sol.status = report.status;
    report.unassigned = search::relaxation_hints(inst, sol.routes);
    report.solution = std::move(sol);
    report.evaluation = std::move(ev);
  } else if (report.status == Status::Feasible || report.status == Status::Optimal) {
    throw InternalError("method " + method.name + " reported a plan but returned none");
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report.solution) report.solution->runtime_ms = report.seconds * 1000;
  return report;
}

}  // namespace nctd::engine
