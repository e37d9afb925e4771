#include "milp/milp.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/evaluator.h"
#include "core/route_segment.h"
#include "core/tolerance.h"
#include "milp/cbc_solve.h"
#include "milp/model.h"
#include "milp/osi_problem.h"
#include "milp/solution_mapping.h"
#include "search/insertion.h"

namespace nctd::milp {

namespace {

ModelOptions model_options(const MilpOptions& o) { return {o.use_all_vehicles, o.tight_big_m, o.big_m, o.strengthen}; }

Objective objective_of(const Instance& inst, const MilpOptions& o) {
  return o.objective ? *o.objective : Objective::of(inst);
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The paper's form (use_all_vehicles) has every vehicle leave the facility
// exactly once, so a warm start that leaves one unused breaks its rows and
// CBC rejects it. This moves users, one at a time, to a route of their own on
// an unused vehicle, each time the move that raises the objective least (both
// routes must stay feasible). nullopt, with the reason in why, when an unused
// vehicle can take no one.
std::optional<Solution> fill_every_vehicle(const Instance& inst, const Objective& objective, Solution plan,
                                           int& moved_count, std::string& why) {
  std::vector<Route>& routes = plan.routes;
  std::erase_if(routes, [](const Route& r) { return r.users.empty(); });
  std::vector<char> used(inst.num_vehicles(), 0);
  for (const Route& r : routes)
    if (r.vehicle >= 0 && r.vehicle < inst.num_vehicles()) used[r.vehicle] = 1;
  auto ot_of = [&](const std::vector<int>& users) {
    return route_cost(inst, objective, users, route_timing(inst, segment_of(inst, users)));
  };
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    if (used[k]) continue;
    // Each route's OT, and the two largest, for the max term.
    std::vector<double> ot(routes.size());
    for (size_t r = 0; r < routes.size(); ++r) ot[r] = ot_of(routes[r].users);
    double sum = 0;
    for (double x : ot) sum += x;
    double best_delta = kInf;
    size_t best_route = 0, best_pos = 0;
    for (size_t r = 0; r < routes.size(); ++r) {
      const std::vector<int>& users = routes[r].users;
      if (users.size() < 2) continue;
      double max_others = 0;
      for (size_t q = 0; q < routes.size(); ++q)
        if (q != r) max_others = std::max(max_others, ot[q]);
      for (size_t i = 0; i < users.size(); ++i) {
        std::vector<int> rest = users;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
        const int alone[] = {users[i]};
        if (!route_feasible(inst, k, alone) || !route_feasible(inst, routes[r].vehicle, rest)) continue;
        const double ot_rest = ot_of(rest), ot_alone = ot_of({users[i]});
        const double new_sum = sum - ot[r] + ot_rest + ot_alone;
        const double new_max = std::max({max_others, ot_rest, ot_alone});
        const double delta = objective.plan_cost(new_sum, new_max, inst.num_vehicles());
        if (delta < best_delta) {
          best_delta = delta;
          best_route = r;
          best_pos = i;
        }
      }
    }
    if (best_delta == kInf) {
      why = "it leaves vehicle " + inst.vehicle_id(k) +
            " unused and no user can move to it alone (--use-all-vehicles needs every vehicle on a route)";
      return std::nullopt;
    }
    std::vector<int>& from = routes[best_route].users;
    const int moved = from[best_pos];
    from.erase(from.begin() + static_cast<std::ptrdiff_t>(best_pos));
    routes.push_back(Route{k, {moved}});
    used[k] = 1;
    ++moved_count;
  }
  return plan;
}

// The plan offered to CBC as its first incumbent, or nullopt.
std::optional<Solution> pick_warm_start(const Instance& inst, const MilpOptions& o, MilpResult& r) {
  std::optional<Solution> plan = o.warm_start;
  if (!plan && o.warm_start_heuristic) {
    plan = search::construct_cheapest_insertion(inst);
    if (!plan) r.notes.push_back("warm start: the insertion heuristic found no feasible plan");
  }
  if (plan && o.use_all_vehicles) {
    std::string why;
    int moved = 0;
    plan = fill_every_vehicle(inst, objective_of(inst, o), std::move(*plan), moved, why);
    if (!plan)
      r.notes.push_back("warm start not given: " + why);
    else if (moved > 0)
      r.notes.push_back("warm start: " + std::to_string(moved) +
                        " user(s) moved to unused vehicles, as --use-all-vehicles needs every vehicle on a route");
  }
  return plan;
}

// Encodes the warm start and checks it against our own rows first, so a
// rejection by CBC can be told apart from a bug in the encoding.
std::optional<std::vector<double>> warm_start_values(const Model& model, const Solution& plan, MilpResult& r,
                                                     bool& verified) {
  const Evaluation ev = evaluate(model.instance(), plan, model.objective());
  r.warm_start_objective = ev.objective;
  if (!ev.feasible) {
    r.notes.push_back("warm start ignored: the plan is infeasible (" + std::string(to_string(ev.violations[0].kind)) +
                      ": " + ev.violations[0].detail + ")");
    return std::nullopt;
  }
  std::vector<double> v = encode_solution(model, plan);
  std::string where;
  const double viol = model.lp().max_violation(v, &where);
  verified = viol <= 1e-6;  // then CBC need not check it again (cbc_solve.h)
  if (!verified)
    r.notes.push_back("warm start violates model row/bound " + where + " by " + fmt(viol) + " (offered to CBC anyway)");
  return v;
}

// The run's time, and the plan's method, seed, status and figures.
MilpResult finish_result(MilpResult& r, const MilpOptions& options, std::chrono::steady_clock::time_point start) {
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.solution) {
    Solution& s = *r.solution;
    s.method = "milp";
    s.seed = options.seed;
    s.runtime_ms = r.seconds * 1000.0;
    s.status = r.status;
    s.stats = {{"best_bound", r.best_bound}, {"gap", r.gap},
               {"lp_bound", r.lp_bound},     {"nodes", static_cast<double>(r.nodes)},
               {"big_m", r.big_m_used},      {"warm_start_used", r.warm_start_used ? 1.0 : 0.0}};
  }
  return std::move(r);
}

}  // namespace

void export_milp(const Instance& inst, const MilpOptions& options, const std::string& mps_path,
                 const std::string& lp_path) {
  const Model model(inst, model_options(options), objective_of(inst, options));
  if (!mps_path.empty()) write_mps(model.lp(), mps_path);
  if (!lp_path.empty()) write_lp(model.lp(), lp_path);
}

MilpResult solve_milp(const Instance& inst, const MilpOptions& options, StopToken& stop) {
  const auto start = std::chrono::steady_clock::now();
  auto since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  MilpResult r;
  // The warm start before the model: building the model polls nothing (a column per vehicle and arc, 0.3 s at
  // N = 100 and 4 s under the sanitizers), so a stop that comes first (SIGTERM on a queued request, a service
  // hang-up) gets the warm start at once, with the trivial bound.
  std::optional<Solution> plan = pick_warm_start(inst, options, r);
  r.warm_start_seconds = since_start();
  if (stop.stop_requested()) {
    r.status = Status::NoSolution;
    r.objective = r.evaluated_objective = kInf;
    r.lp_bound = -kInf;  // no LP was solved
    if (plan) {
      const Evaluation ev = evaluate(inst, *plan, objective_of(inst, options));
      r.warm_start_given = r.warm_start_used = ev.feasible;
      r.warm_start_objective = ev.objective;
      if (ev.feasible) {
        r.status = Status::Feasible;
        r.objective = r.evaluated_objective = ev.objective;
        r.solution = std::move(plan);
      }
    }
    r.gap = relative_gap(r.objective, r.best_bound);
    r.notes.push_back("stopped before the model was built: the warm start as it is");
    return finish_result(r, options, start);
  }
  const Model model(inst, model_options(options), objective_of(inst, options));
  r.big_m_used = model.big_m_used();
  r.big_m_required = model.big_m_required();
  r.big_m_raised = model.big_m_raised();
  if (r.big_m_raised)
    r.notes.push_back("big-M " + fmt(options.big_m) + " is too small for this instance (needs " +
                      fmt(model.big_m_required()) + "); raised to " + fmt(model.big_m_used()));
  r.build_seconds = since_start() - r.warm_start_seconds;
  r.num_columns = model.lp().num_cols();
  r.num_rows = model.lp().num_rows();
  for (bool b : model.lp().integer) r.num_integer += b;
  if (!options.export_mps.empty()) write_mps(model.lp(), options.export_mps);
  if (!options.export_lp.empty()) write_lp(model.lp(), options.export_lp);

  std::optional<std::vector<double>> warm;
  bool warm_verified = false;
  const double encoding_started = since_start();
  if (plan) warm = warm_start_values(model, *plan, r, warm_verified);
  r.warm_start_given = warm.has_value();
  r.warm_start_seconds += since_start() - encoding_started;

  CbcSettings cs;
  cs.stop = &stop;
  cs.threads = options.threads;
  cs.seed = static_cast<int>(options.seed % 2147483647u);
  cs.log_level = options.log_level;
  cs.warm_start = warm ? &*warm : nullptr;
  cs.warm_start_verified = warm_verified;
  cs.on_progress = options.on_progress;
  CbcOutcome out = run_cbc(model.lp(), cs);
  r.warm_start_used = out.warm_start_accepted;
  if (r.warm_start_given && !r.warm_start_used) r.notes.push_back("warm start rejected by CBC");
  if (options.log_level >= 1 && r.warm_start_given)
    std::fprintf(stderr, "nctd milp: warm start (objective %.6f) %s by CBC\n", r.warm_start_objective,
                 r.warm_start_used ? "accepted" : "rejected");
  r.status = out.status;
  r.error = out.error;
  r.objective = out.objective;
  // Every plan costs a sum of OTs with nonnegative weights, so 0 is a bound as
  // well; the big-M relaxation's own is often far below it.
  r.best_bound = std::max(out.best_bound, 0.0);
  r.lp_bound = out.lp_bound;
  r.nodes = out.nodes;
  if (options.strengthen) {
    // CBC's tree search on the strengthened model once called a plan optimal that is 0.9 % above the optimum
    // (maebashi-sim N = 8, seed 98419; docs/EXACT.md), although the rows hold at every plan: its proofs and its
    // bound here are not trusted. The root LP (Clp, before CBC's cuts) is a valid bound of a valid relaxation.
    if (r.status == Status::Optimal) r.status = Status::Feasible;
    if (r.status == Status::Infeasible) r.status = Status::NoSolution;
    r.best_bound = std::max(std::isfinite(out.lp_bound) ? out.lp_bound : 0.0, 0.0);
    r.notes.push_back("--strengthen: the bound is the root LP's; CBC's proofs on this model are not trusted");
  }
  r.gap = relative_gap(out.objective, r.best_bound);
  r.evaluated_objective = kInf;

  if (!out.values.empty()) {
    std::string why;
    if (std::optional<Solution> sol = decode_solution(model, out.values, &why)) {
      const Evaluation ev = evaluate(inst, *sol, model.objective());
      r.evaluated_objective = ev.objective;
      if (ev.feasible) {
        r.solution = std::move(sol);
      } else {
        r.error = "the MILP solution violates " + std::string(to_string(ev.violations[0].kind)) + ": " +
                  ev.violations[0].detail;
      }
    } else {
      r.error = why;
    }
  }
  if (!r.error.empty()) {
    r.status = Status::NoSolution;
    r.solution.reset();
  }
  return finish_result(r, options, start);
}

}  // namespace nctd::milp
