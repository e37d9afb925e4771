#include "exact/exact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/evaluator.h"
#include "exact/column_generation.h"
#include "exact/route_pool.h"
#include "exact/set_partition.h"
#include "milp/cbc_solve.h"
#include "search/hgs.h"

namespace nctd::exact {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A stop token for a nested step: at most `seconds`, the parent's remaining time and its interrupt.
StopToken nested(StopToken& parent, double seconds) {
  StopLimits limits;
  limits.time_limit_s = std::min(seconds, parent.remaining_s());
  return StopToken(limits, parent.interrupt());
}

// Plans are compared by the evaluator's objective.
double objective_of(const Instance& inst, const Objective& objective, const Solution& plan) {
  const Evaluation ev = evaluate(inst, plan, objective);
  return ev.feasible ? ev.objective : kInf;
}

}  // namespace

double arc_bound_total_ot(const Instance& inst, const Objective& objective) {
  const int n = inst.num_users();
  double in = 0, out = 0, tasks = 0;
  for (int i = 1; i <= n; ++i) {
    double best_in = kInf, best_out = kInf;
    for (int j = 0; j <= n; ++j) {
      if (j == i) continue;
      if (j == 0 || inst.arc_allowed(j, i)) best_in = std::min(best_in, inst.travel(j, i));
      if (j == 0 || inst.arc_allowed(i, j)) best_out = std::min(best_out, inst.travel(i, j));
    }
    in += best_in;
    out += best_out;
    tasks += inst.task(i);
  }
  return objective.route_cost(std::max(in, out), tasks,
                              0);  // a lower bound; the exact method refuses a deviation weight
}

double route_ot_cap(const Instance& inst, const Objective& objective, double upper_bound, double total_ot_bound) {
  if (!std::isfinite(upper_bound)) return kInf;
  const double cap = objective.route_cost_cap(upper_bound, total_ot_bound, inst.num_vehicles());
  if (!std::isfinite(cap)) return kInf;
  // Rounding: the cap must never cut a route whose OT equals it.
  return cap + 1e-7 * std::max(1.0, std::abs(cap));
}

ExactResult solve_exact(const Instance& inst, const ExactOptions& o, StopToken& stop) {
  if (inst.num_users() > kMaxUsers)  // before the search: refused at once
    throw InputError("users", "the exact method enumerates routes as 64-bit user sets: at most " +
                                  std::to_string(kMaxUsers) + " users, this day has " +
                                  std::to_string(inst.num_users()));
  ExactResult r;
  const Objective& objective = o.objective;
  const int nv = inst.num_vehicles();

  // 1. Upper bound.
  std::optional<Solution> best;
  double best_f = kInf;
  auto offer = [&](const Solution& plan) {
    const double f = objective_of(inst, objective, plan);
    if (f < best_f - Objective::kCostEps) {
      best_f = f;
      best = plan;
    }
  };
  if (o.initial) offer(*o.initial);
  {
    StopToken search_stop = nested(stop, o.search_seconds);
    // The population search: on days with a tight fleet the trajectory search
    // stalls several per cent above the optimum (docs/SEARCH.md), and a
    // higher upper bound is a looser route cap, so more routes to enumerate.
    search::PopulationSearchOptions so;
    so.seed = o.seed;
    so.objective = objective;
    so.initial = o.initial;
    const search::SearchResult sr = search::solve_population_search(inst, so, search_stop);
    if (sr.best) offer(*sr.best);
  }
  r.upper_bound = best_f;

  // 2-3. Bounds and the cap.
  double total_ot_bound = arc_bound_total_ot(inst, objective);
  double cap = o.use_cap ? route_ot_cap(inst, objective, best_f, total_ot_bound) : kInf;
  // MaxOT is at least MeanOT.
  auto simple_bound = [&] { return objective.plan_cost(total_ot_bound, total_ot_bound / nv, nv); };
  // A progress event after each step (CBC's own come during step 6), so a long enumeration or LP is not silent.
  auto report = [&](long step) {
    if (!o.on_progress) return;
    ProgressEvent e;
    e.seconds = stop.elapsed_s();
    e.iteration = step;
    e.objective = best_f;
    e.bound = std::min(simple_bound(), best_f);
    o.on_progress(e);
  };
  report(1);
  auto finish = [&](Status status, double bound) {
    r.solution = best;
    if (r.solution) r.solution->stats.clear();  // the search's own figures are not this method's
    r.objective = best_f;
    r.best_bound = std::min(bound, best_f);
    r.gap = best ? milp::relative_gap(best_f, r.best_bound) : kInf;
    r.status = status;
    r.ot_cap = cap;
    r.total_ot_bound = total_ot_bound;
    return r;
  };

  // Column generation's bound (column_generation.h), over the routes within the cap, from the best plan.
  auto cg_bound = [&] {
    const auto t_cg = Clock::now();
    ColumnGenerationOptions co;
    co.objective = objective;
    co.initial = best;
    co.ot_cap = cap;
    co.on_progress = [&](const ProgressEvent& e) {
      if (!o.on_progress) return;
      ProgressEvent p = e;
      p.objective = best_f;
      p.bound = std::min(std::max(e.bound, simple_bound()), best_f);
      o.on_progress(p);
    };
    const ColumnGenerationResult cg = column_generation_bound(inst, co, stop);
    // A bound above a plan the evaluator scored can only be a bug: never a proof.
    auto check = [&](double bound, const char* what) {
      if (best && bound > best_f + 1e-6 * std::max(1.0, std::abs(best_f)))
        throw InternalError(std::string(what) + " bound " + std::to_string(bound) + " above the plan's objective " +
                            std::to_string(best_f));
    };
    check(cg.bound, "column generation's");
    if (!cg.all_vehicle_rows)
      r.notes.push_back(
          "column generation: too many of Hall's vehicle rows for this fleet; only \"at most NV "
          "routes\" (a weaker bound)");
    r.cg_bound = cg.bound;
    r.cg_converged = cg.converged;
    r.cg_iterations = cg.iterations;
    r.cg_seconds = cg.seconds;
    r.notes.push_back("column generation: " + std::string(cg.converged ? "converged" : "stopped") + " after " +
                      std::to_string(cg.iterations) + " master LPs, " + std::to_string(cg.columns) + " routes, " +
                      std::to_string(cg.cuts) + " subset-row cuts, " + std::to_string(cg.sequences) +
                      " sequences priced, " + std::to_string(cg.seconds) + " s; bound " + std::to_string(cg.bound));
    const auto t_split = Clock::now();
    const MaxTermSplit split = max_term_split_bound(inst, co, cg.bound, best_f, o.max_term_splits, stop);
    if (split.solves > 0) {
      check(split.bound, "the max-OT split's");
      r.cg_bound = split.bound;
      r.notes.push_back("max-OT split: " + std::to_string(split.intervals) + " intervals, " +
                        std::to_string(split.solves) + " more column generations, " +
                        std::to_string(seconds_since(t_split)) + " s; bound " + std::to_string(split.bound));
    }
    r.cg_seconds = seconds_since(t_cg);
    return std::max(simple_bound(), r.cg_bound);
  };
  auto stopped_status = [&] {
    return best ? (stop.reason() == StopReason::Interrupted ? Status::Interrupted : Status::Feasible)
                : Status::NoSolution;
  };
  if (o.bound_only) {
    // Step 5 without a pool: the LP of the total OT by column generation (the same master with weights mean =
    // NV, max = 0 prices exactly sum OT_r), a larger L, a lower cap, while the cap falls.
    for (int round = 0; round < 5 && o.use_cap && std::isfinite(best_f) && !stop.stop_requested(); ++round) {
      Weights total = objective.weights();
      total.mean = nv;
      total.max = 0;
      ColumnGenerationOptions co;
      co.objective = Objective(total);
      co.initial = best;
      co.ot_cap = cap;
      const ColumnGenerationResult lp = column_generation_bound(inst, co, stop);
      if (!std::isfinite(lp.bound)) break;
      total_ot_bound = std::max(total_ot_bound, lp.bound);
      const double tighter = route_ot_cap(inst, objective, best_f, total_ot_bound);
      if (!(tighter < cap - 1e-9 * std::max(1.0, std::abs(cap)))) break;
      cap = tighter;
    }
    report(3);
    const double bound = cg_bound();
    // A bound that meets the plan proves it (within the objective's tolerance).
    const bool proven = best && bound >= best_f - Objective::kCostEps;
    return finish(proven ? Status::Optimal : stopped_status(), bound);
  }

  // 4. The routes within the cap.
  auto t = Clock::now();
  EnumerationLimits limits;
  limits.ot_cap = cap;
  limits.max_routes = o.max_routes;
  RoutePool pool = enumerate_routes(inst, objective, limits, stop);
  r.enumerate_seconds = seconds_since(t);
  report(2);
  r.sequences = pool.sequences;
  r.routes = pool.routes.size();
  r.pool_complete = pool.complete;
  if (!pool.complete) {
    if (stop.stop_requested()) {
      r.notes.push_back("stopped while enumerating routes");
      return finish(stopped_status(), simple_bound());
    }
    r.notes.push_back("more than " + std::to_string(o.max_routes) +
                      " routes within the cap: no proof; the bound is column generation's");
    pool = RoutePool{};  // its memory
    const double bound = cg_bound();
    const bool proven = best && bound >= best_f - Objective::kCostEps;
    return finish(proven ? Status::Optimal : stopped_status(), bound);
  }
  if (!pool.triangle) r.notes.push_back("travel times break the triangle inequality: no pruning by arrival or cap");

  // 5. Tighten the cap with the LP of the total OT.
  t = Clock::now();
  for (int round = 0; round < 5 && o.use_cap && std::isfinite(best_f) && !stop.stop_requested(); ++round) {
    const milp::LinearProgram lp = build_total_ot_lp(inst, pool);
    milp::CbcSettings cs;
    cs.stop = &stop;
    cs.dual_simplex = true;
    const milp::CbcOutcome lp_out = milp::run_cbc(lp, cs);
    if (lp_out.status == Status::Infeasible) break;  // no plan within the cap: step 6 proves it
    if (!std::isfinite(lp_out.lp_bound)) break;
    total_ot_bound = std::max(total_ot_bound, lp_out.lp_bound);
    const double tighter = route_ot_cap(inst, objective, best_f, total_ot_bound);
    const size_t before = pool.routes.size();
    cap = std::min(cap, tighter);
    apply_cap(pool, cap);
    if (pool.routes.size() == before) break;
  }
  r.lp_seconds = seconds_since(t);
  report(3);
  r.routes = pool.routes.size();
  if (stop.stop_requested()) return finish(stopped_status(), simple_bound());

  // 6. Set partitioning.
  t = Clock::now();
  const SetPartitionModel model = build_set_partition(inst, objective, pool, true);
  std::optional<std::vector<double>> warm;
  if (best) {
    warm = columns_of_plan(model, pool, *best);
    if (warm && model.lp.max_violation(*warm) > 1e-6) warm.reset();
  }
  milp::CbcSettings cs;
  cs.stop = &stop;
  cs.threads = o.threads;
  cs.seed = static_cast<int>(o.seed % 1000000);
  cs.warm_start = warm ? &*warm : nullptr;
  cs.warm_start_verified = warm.has_value();
  cs.on_progress = o.on_progress;
  cs.dual_simplex = true;
  const milp::CbcOutcome mip = milp::run_cbc(model.lp, cs);
  r.mip_seconds = seconds_since(t);
  r.nodes = mip.nodes;
  if (!mip.error.empty()) r.notes.push_back("CBC: " + mip.error);
  if (!mip.values.empty()) {
    if (std::optional<Solution> plan = plan_from_columns(inst, pool, mip.values)) offer(*plan);
  }
  switch (mip.status) {
    case Status::Optimal:
      // The model's optimum and the evaluator's score of its plan are one figure; and no plan found before (the
      // search's) may beat a proven optimum: either would mean a route or a row is wrong (a bug, never a claim).
      if (!best || std::abs(best_f - mip.objective) > 1e-6 * std::max(1.0, std::abs(mip.objective)))
        throw InternalError("set partitioning: CBC's optimum " + std::to_string(mip.objective) +
                            " but the best plan known scores " + std::to_string(best_f));
      return finish(Status::Optimal, mip.objective);
    case Status::Infeasible:
      // The optimal plan's routes are all within the cap, so with a plan at hand this is a bug; without one
      // (no cap) it proves the day has no feasible plan.
      if (best) throw InternalError("set partitioning infeasible although a feasible plan exists");
      return finish(Status::Infeasible, kInf);
    default: {
      const double bound = std::max(simple_bound(), std::isfinite(mip.best_bound) ? mip.best_bound : -kInf);
      return finish(stopped_status(), bound);
    }
  }
}

}  // namespace nctd::exact
