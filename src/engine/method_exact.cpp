// The exact method (exact/exact.h: route enumeration + set partitioning on
// CBC) as a registered method.
#include <cmath>

#include "core/fmt_detail.h"
#include "engine/registry.h"
#include "exact/exact.h"

namespace nctd::engine {

using detail::fmtnum_or_dash;

MethodInfo exact_method() {
  MethodInfo m;
  m.name = "exact";
  m.plans_under_locks = false;
  m.cbc_exclusive = true;
  m.labeller = true;
  m.bound_stats = {"best_bound", "gap", "cg_bound"};
  m.plans_fixed_vehicles = false;
  m.general_objective = false;
  m.summary = "proves the optimum: every feasible route under a valid OT cap, set partitioning on CBC; bound and gap";
  m.default_time_limit_s = 300;
  m.options = {"time-limit", "seed", "warm-start", "threads", "max-routes", "search-time", "bound-only"};
  m.run = [](const MethodContext& c) {
    exact::ExactOptions o;
    o.objective = c.objective;
    o.initial = c.initial;
    o.seed = c.seed;
    o.threads = static_cast<int>(c.options.integer("threads", 1));
    o.max_routes = static_cast<size_t>(c.options.integer("max-routes", static_cast<int64_t>(o.max_routes)));
    o.search_seconds = c.options.number("search-time", o.search_seconds);
    o.bound_only = c.options.flag("bound-only");
    o.on_progress = c.progress;
    exact::ExactResult r = exact::solve_exact(c.instance, o, c.stop);
    MethodOutcome out;
    out.status = r.status;
    out.iterations = r.nodes;
    out.notes.push_back(std::string(to_string(r.status)) + "; objective " + fmtnum_or_dash(r.objective) + ", bound " +
                        fmtnum_or_dash(r.best_bound) + ", gap " +
                        (std::isfinite(r.gap) ? fmtnum_or_dash(100 * r.gap) + "%" : "-") +
                        "; upper bound from the search " + fmtnum_or_dash(r.upper_bound));
    if (!o.bound_only)
      out.notes.push_back(std::to_string(r.routes) + " routes within the OT cap " + fmtnum_or_dash(r.ot_cap) + " (" +
                          (r.pool_complete ? "all of them" : "incomplete") + ", " + std::to_string(r.sequences) +
                          " sequences visited); total-OT bound " + fmtnum_or_dash(r.total_ot_bound) + "; enumeration " +
                          fmtnum_or_dash(r.enumerate_seconds) + " s, LP " + fmtnum_or_dash(r.lp_seconds) +
                          " s, set partitioning " + fmtnum_or_dash(r.mip_seconds) + " s, " + std::to_string(r.nodes) +
                          " nodes");
    out.notes.insert(out.notes.end(), r.notes.begin(), r.notes.end());
    if (r.solution) {
      r.solution->stats["best_bound"] = r.best_bound;
      r.solution->stats["gap"] = r.gap;
      r.solution->stats["routes"] = static_cast<double>(r.routes);
      r.solution->stats["nodes"] = static_cast<double>(r.nodes);
      if (r.cg_iterations > 0) {
        r.solution->stats["cg_bound"] = r.cg_bound;
        r.solution->stats["cg_seconds"] = r.cg_seconds;
        r.solution->stats["cg_converged"] = r.cg_converged ? 1 : 0;
      }
    }
    out.plan = std::move(r.solution);
    return out;
  };
  return m;
}

}  // namespace nctd::engine
