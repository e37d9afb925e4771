#include "milp/milp.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/evaluator.h"
#include "core/tolerance.h"
#include "milp/cbc_solve.h"
#include "milp/model.h"
#include "milp/osi_problem.h"
#include "milp/solution_mapping.h"
#include "search/insertion.h"

namespace nctd::milp {

namespace {


ModelOptions model_options(const MilpOptions& o) {
  return {o.use_all_vehicles, o.tight_big_m, o.big_m};
}

Objective objective_of(const Instance& inst, const MilpOptions& o) {
  return o.objective ? *o.objective : Objective::of(inst);
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The plan offered to CBC as its first incumbent, or nullopt.
std::optional<Solution> pick_warm_start(const Instance& inst, const MilpOptions& o) {
  if (o.warm_start) return o.warm_start;
  if (o.warm_start_heuristic) return search::construct_cheapest_insertion(inst);
  return std::nullopt;
}

// Encodes the warm start and checks it against our own rows first, so a
// rejection by CBC can be told apart from a bug in the encoding.
std::optional<std::vector<double>> warm_start_values(const Model& model, const Solution& plan, MilpResult& r) {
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
  if (viol > 1e-6)
    r.notes.push_back("warm start violates model row/bound " + where + " by " + fmt(viol) +
                      " (offered to CBC anyway)");
  return v;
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
  MilpResult r;
  const Model model(inst, model_options(options), objective_of(inst, options));
  r.big_m_used = model.big_m_used();
  r.big_m_required = model.big_m_required();
  r.big_m_raised = model.big_m_raised();
  if (r.big_m_raised)
    r.notes.push_back("big-M " + fmt(options.big_m) + " is too small for this instance (needs " +
                      fmt(model.big_m_required()) + "); raised to " + fmt(model.big_m_used()));
  auto since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  r.build_seconds = since_start();
  r.num_columns = model.lp().num_cols();
  r.num_rows = model.lp().num_rows();
  for (bool b : model.lp().integer) r.num_integer += b;
  if (!options.export_mps.empty()) write_mps(model.lp(), options.export_mps);
  if (!options.export_lp.empty()) write_lp(model.lp(), options.export_lp);

  std::optional<std::vector<double>> warm;
  if (std::optional<Solution> plan = pick_warm_start(inst, options)) warm = warm_start_values(model, *plan, r);
  else if (options.warm_start_heuristic) r.notes.push_back("warm start: the insertion heuristic found no feasible plan");
  r.warm_start_given = warm.has_value();
  r.warm_start_seconds = since_start() - r.build_seconds;

  CbcSettings cs;
  cs.stop = &stop;
  cs.threads = options.threads;
  cs.seed = static_cast<int>(options.seed % 2147483647u);
  cs.log_level = options.log_level;
  cs.warm_start = warm ? &*warm : nullptr;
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
  r.best_bound = out.best_bound;
  r.lp_bound = out.lp_bound;
  r.nodes = out.nodes;
  r.gap = relative_gap(out.objective, out.best_bound);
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
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.solution) {
    Solution& s = *r.solution;
    s.method = "milp";
    s.seed = options.seed;
    s.runtime_ms = r.seconds * 1000.0;
    s.status = r.status;
    s.stats = {{"best_bound", r.best_bound}, {"gap", r.gap}, {"lp_bound", r.lp_bound},
               {"nodes", static_cast<double>(r.nodes)}, {"big_m", r.big_m_used},
               {"warm_start_used", r.warm_start_used ? 1.0 : 0.0}};
  }
  return r;
}

}  // namespace nctd::milp
