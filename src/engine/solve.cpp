#include "engine/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "core/dropoff.h"
#include "core/errors.h"
#include "core/param_fields.h"
#include "engine/locks.h"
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

// --lock: the method plans the rest of the day; the locked routes join its plan, scored on the whole day.
SolveReport solve_with_locks(const Instance& inst, const SolveRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  validate_request(request);
  if (!find_method(request.method).plans_under_locks)
    throw InputError("--lock", "--method " + request.method +
                                   " builds its model from the weights alone and cannot price the locked routes; "
                                   "use search (or another method that plans under locks)");
  const Objective objective(request.weights ? *request.weights : Objective::weights_of(inst.params()));
  const LockedDay day = lock_routes(inst, request.lock->routes, objective);
  SolveReport report;
  if (day.rest) {
    SolveRequest rest = request;
    rest.lock.reset();
    rest.fixed_part = day.objective.fixed();
    if (request.initial) rest.initial = restrict_to_rest(day, *request.initial);
    report = solve(*day.rest, rest);
  } else {  // the locks serve everybody: nothing left to plan
    report.method = request.method;
    report.status = Status::Feasible;
    report.solution = Solution{};
    report.solution->method = request.method;
    report.weights = objective.weights();
    report.notes.push_back("the locked routes serve every user; nothing was left to plan");
  }
  report.notes.push_back(std::to_string(day.locked.size()) + " locked route" + (day.locked.size() == 1 ? "" : "s") +
                         " kept as given; the method planned the other " + std::to_string(day.user_of_rest.size() - 1) +
                         " users");
  if (!report.solution) return report;
  Solution whole = join_locked(day, *report.solution);
  for (const MethodInfo& m : methods())  // (no method ran when the locks serve everybody)
    if (m.name == report.method)
      for (const std::string& bound : m.bound_stats)
        whole.stats.erase(bound);  // figures of the rest's own model bound nothing of the whole plan
  Evaluation ev = evaluate(inst, whole, objective);
  for (const Violation& v : ev.violations)
    if (v.kind != ViolationKind::Uncovered || report.status != Status::Partial)
      throw InternalError("the plan with its locked routes fails the evaluator (" + std::string(to_string(v.kind)) +
                          ": " + v.detail + ")");
  // "optimal" would claim more than was proven: the rest is optimal given the locks, not the whole day.
  if (report.status == Status::Optimal) {
    report.status = Status::Feasible;
    report.notes.push_back("the unlocked part is optimal given the locked routes");
  }
  whole.status = report.status;
  for (search::UnassignedUser& u : report.unassigned) {
    u.user = day.user_of_rest[static_cast<size_t>(u.user)];
    for (search::RelaxationHint& h : u.hints)
      if (h.partner > 0) h.partner = day.user_of_rest[static_cast<size_t>(h.partner)];
  }
  report.solution = std::move(whole);
  report.evaluation = std::move(ev);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.solution->runtime_ms = report.seconds * 1000;
  return report;
}

// A drop-off day: the method plans its pick-up form (core/dropoff.h); the plan is mapped back and scored here.
SolveReport solve_dropoff(const Instance& day, const SolveRequest& request) {
  if (request.options.flag("allow-unassigned"))
    throw InputError("--allow-unassigned",
                     "is not yet available for drop-off days (its relaxation hints speak of "
                     "pickup windows); solve the day whole, or check it with nctd check");
  SolveRequest mirrored = request;
  if (request.initial) mirrored.initial = to_pickup_form(day, *request.initial);
  if (request.lock) mirrored.lock = to_pickup_form(day, *request.lock);
  SolveReport report = solve(day.pickup_form(), mirrored);
  if (report.solution) {
    report.solution = from_pickup_form(day, std::move(*report.solution));
    report.evaluation = evaluate(day, *report.solution, Objective(report.weights));
    if (report.status != Status::Partial && !report.evaluation->feasible)
      throw InternalError("a drop-off plan mapped back from its pick-up form fails the evaluator (" +
                          std::string(to_string(report.evaluation->violations.front().kind)) + ")");
  }
  report.notes.push_back("drop-off day: planned as its pick-up form (docs/DROPOFF.md) and scored as a drop-off day");
  return report;
}

// `"locked": "vehicle"` routes of --lock: their users get that vehicle fixed (SPEC §8), on a copy of the day.
std::optional<Instance> with_vehicle_locks(const Instance& inst, const Solution& lock) {
  bool any = false;
  InstanceSpec spec = inst.spec();
  for (const Route& r : lock.routes) {
    if (!r.locked_to_vehicle) continue;
    if (r.vehicle == kNoVehicle) throw InputError("--lock", "a route locked to its vehicle names no vehicle");
    for (int u : r.users) {
      std::string& fixed = spec.users[static_cast<size_t>(u - 1)].vehicle;
      const std::string& id = inst.vehicle_id(r.vehicle);
      if (!fixed.empty() && fixed != id)
        throw InputError("--lock", "user " + inst.user_id(u) + " is fixed to " + fixed + " and locked to " + id);
      fixed = id;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  return Instance(std::move(spec), inst.travel_matrix());
}

}  // namespace

namespace {

// The default for these options alone (the day's weights unknown).
std::string default_for(const OptionValues& options) {
  return options.flag("allow-unassigned") ? "search" : kDefaultMethod;
}

}  // namespace

std::string resolved_method(const Instance& inst, const SolveRequest& request, std::string* why) {
  if (why) why->clear();
  if (!request.method.empty()) return request.method;
  if (request.options.flag("allow-unassigned")) {
    if (why) *why = "method search: the default, hgs, returns no partial plans (--allow-unassigned)";
    return "search";
  }
  if (inst.multi_trip() && !find_method(kDefaultMethod).plans_trips) {
    if (why)
      *why = std::string("method search: the default, ") + kDefaultMethod +
             ", makes one trip per vehicle (params.max_trips > 1)";
    return "search";
  }
  const Objective objective(request.weights ? *request.weights : Objective::weights_of(inst.params()));
  if (objective.prices_deviation() && !find_method(kDefaultMethod).prices_deviation) {
    if (why)
      *why = std::string("method search: the default, ") + kDefaultMethod +
             ", cannot price deviation from the requested pickups (a deviation weight > 0)";
    return "search";
  }
  return kDefaultMethod;
}

void validate_request(const SolveRequest& r) {
  const MethodInfo& m = find_method(r.method.empty() ? default_for(r.options) : r.method);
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
  return find_method(method.empty() ? default_for(options) : method).default_time_limit_s;
}

SolveReport solve(const Instance& inst, const SolveRequest& request) {
  if (request.method.empty()) {  // the default, named once here: every path below reads a method by name
    SolveRequest named = request;
    std::string why;
    named.method = resolved_method(inst, request, &why);
    SolveReport report;
    try {
      report = solve(inst, named);
    } catch (const InputError& e) {
      if (why.empty()) throw;
      // "--threads applies to hgs, not search": say why search ran, which the caller did not name.
      const std::string what = e.what();
      const std::string rule = e.path().empty() ? what : what.substr(e.path().size() + 2);
      throw InputError(e.path(), rule + " (" + why + ")");
    }
    if (!why.empty()) report.notes.insert(report.notes.begin(), why);
    return report;
  }
  if (inst.is_dropoff()) return solve_dropoff(inst, request);
  if (request.lock && inst.multi_trip())
    throw InputError("--lock", "locked routes are not planned with second trips yet (params.max_trips " +
                                   std::to_string(inst.max_trips()) + "); give params.max_trips 1 to lock routes");
  if (request.lock) {
    if (std::optional<Instance> pinned = with_vehicle_locks(inst, *request.lock)) {
      SolveRequest rest = request;
      for (Route& r : rest.lock->routes) r.locked_to_vehicle = false;
      if (std::none_of(rest.lock->routes.begin(), rest.lock->routes.end(), [](const Route& r) { return r.locked; }))
        rest.lock.reset();  // only vehicles were locked: the day itself now carries them (any method may plan it)
      SolveReport report = solve(*pinned, rest);
      // The fixed vehicles are the request's, not the day's: the plan is scored on the day as given.
      if (report.solution) report.evaluation = evaluate(inst, *report.solution, Objective(report.weights));
      return report;
    }
    return solve_with_locks(inst, request);
  }
  const auto start = std::chrono::steady_clock::now();
  validate_request(request);
  const MethodInfo& method = find_method(request.method);
  if (inst.has_shifts() && !method.plans_shifts) {
    std::string others;
    for (const MethodInfo& m : methods())
      if (m.plans_shifts) others += (others.empty() ? "" : ", ") + m.name;
    throw InputError("method", "--method " + method.name +
                                   " cannot keep vehicles within their shifts (vehicles[].available_from / "
                                   "available_until); use one of " +
                                   others);
  }
  if (inst.multi_trip() && !method.plans_trips) {
    std::string others;
    for (const MethodInfo& m : methods())
      if (m.plans_trips) others += (others.empty() ? "" : ", ") + m.name;
    throw InputError("params.max_trips",
                     "--method " + method.name + " plans one trip per vehicle, and this day allows " +
                         std::to_string(inst.max_trips()) + "; use " + others + " (or params.max_trips 1)");
  }
  if (inst.multi_trip() && inst.has_fixed_vehicles())
    throw InputError("params.max_trips",
                     "users fixed to a vehicle (users[].vehicle, or --lock) are not planned "
                     "with second trips yet; give params.max_trips 1 or drop the fixed vehicles");
  if (inst.has_fixed_vehicles() && !method.plans_fixed_vehicles)
    throw InputError("method", "--method " + method.name +
                                   " cannot keep users in a fixed vehicle (users[].vehicle, or --lock routes marked "
                                   "\"vehicle\"); use search or milp");
  const Objective objective = Objective(request.weights ? *request.weights : Objective::weights_of(inst.params()))
                                  .with_fixed(request.fixed_part);
  refuse_unpriced_trip_weights(inst, objective);  // deviation, a vehicle cost: not defined with trips yet
  if (!method.general_objective || (!method.prices_deviation && objective.prices_deviation())) {
    // Name the field the request or the day set it with.
    const Weights& w = objective.weights();
    const Weights day = Objective::weights_of(inst.params());
    std::string others;
    for (const MethodInfo& m : methods())
      if (m.general_objective && (m.prices_deviation || !objective.prices_deviation()))
        others += (others.empty() ? "" : ", ") + m.name;
    auto refuse = [&](bool from_request, std::string_view weight, std::string_view param, const std::string& what) {
      throw InputError(std::string(from_request ? "weights." : "params.") + std::string(from_request ? weight : param),
                       "--method " + method.name + " cannot price " + what + "; use one of " + others);
    };
    auto refuse_weight = [&](double Weights::*member, const std::string& what) {
      const WeightField& f = weight_field(member);
      refuse(w.*member != day.*member, f.name, f.param_key, what);
    };
    if (objective.prices_deviation())
      refuse_weight(&Weights::deviation, "deviation from the requested pickups (a deviation weight > 0)");
    if (!method.general_objective) {
      if (w.aggregate != Aggregate::MeanMax)
        refuse(w.aggregate != day.aggregate, kAggregateKey, kAggregateKey, "the total objective (objective total)");
      if (w.vehicle > 0) refuse_weight(&Weights::vehicle, "a cost per used vehicle");
    }
  }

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
  report.run_stats = std::move(out.run_stats);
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
    const search::HintOutcome hints =
        search::relaxation_hints(inst, sol.routes, request.interrupt, search::kHintTimeBudgetS);
    report.unassigned = hints.users;
    report.unassigned_set_hint = hints.set_hint;
    if (hints.truncated)
      report.notes.push_back("the relaxation hints stopped after " + std::to_string(int(search::kHintTimeBudgetS)) +
                             " s (or an interrupt): not every kind of change was tried for every user left out");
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
