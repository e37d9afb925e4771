// The paper's MILP on CBC (milp/milp.h) as a registered method.
#include <cmath>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "engine/registry.h"
#include "milp/milp.h"
#include "milp/model.h"

namespace nctd::engine {

using detail::fmtnum_or_dash;

MethodInfo milp_method() {
  MethodInfo m;
  m.name = "milp";
  m.plans_shifts = true;
  m.plans_under_locks = false;
  m.cbc_exclusive = true;
  m.labeller = true;
  m.bound_stats = {"best_bound", "gap", "lp_bound", "milp_objective"};
  m.summary = "the paper's MILP (sec. 3) on COIN-OR CBC, warm-started from the insertion heuristic; bound and gap";
  m.default_time_limit_s = 60;
  m.options = {"time-limit", "seed",      "warm-start",       "no-warm-start", "threads", "log-level",
               "export",     "export-lp", "use-all-vehicles", "tight-big-m",   "big-m",   "strengthen"};
  m.run = [](const MethodContext& c) {
    // Refuse, in O(N^2) and before any allocation, a model too large to hold.
    const milp::ModelSize size = milp::estimate_model_size(c.instance);
    if (size.nonzeros > milp::kMaxModelNonzeros)
      throw InputError("--method", "the MILP of this day (" + std::to_string(c.instance.num_users()) + " users, " +
                                       std::to_string(c.instance.num_vehicles()) + " vehicles) would have about " +
                                       fmtnum_or_dash(size.nonzeros / 1e6) +
                                       " million nonzeros, more than the limit of " +
                                       fmtnum_or_dash(milp::kMaxModelNonzeros / 1e6) +
                                       " million; use --method search for days this size");
    milp::MilpOptions opt;
    opt.threads = static_cast<int>(c.options.integer("threads", 1));
    opt.seed = c.seed;
    opt.log_level = static_cast<int>(c.options.integer("log-level", 0));
    opt.use_all_vehicles = c.options.flag("use-all-vehicles");
    opt.tight_big_m = c.options.flag("tight-big-m");
    opt.strengthen = c.options.flag("strengthen");
    opt.big_m = c.options.number("big-m", opt.big_m);
    opt.warm_start = c.initial;
    opt.warm_start_heuristic = !c.options.flag("no-warm-start");
    opt.export_mps = c.options.path("export");
    opt.export_lp = c.options.path("export-lp");
    opt.objective = c.objective;
    opt.on_progress = c.progress;
    milp::MilpResult r = milp::solve_milp(c.instance, opt, c.stop);
    if (!r.error.empty()) throw InternalError("CBC failed: " + r.error);
    MethodOutcome out;
    out.iterations = r.nodes;
    out.notes = r.notes;
    out.notes.insert(out.notes.begin(),
                     std::string(to_string(r.status)) + "; objective " + fmtnum_or_dash(r.objective) + ", bound " +
                         fmtnum_or_dash(r.best_bound) + ", gap " +
                         (std::isfinite(r.gap) ? fmtnum_or_dash(100 * r.gap) + "%" : "-") + ", LP bound " +
                         fmtnum_or_dash(r.lp_bound) + ", nodes " + std::to_string(r.nodes));
    out.notes.push_back(std::to_string(r.num_columns) + " columns, " + std::to_string(r.num_rows) +
                        " rows, M = " + fmtnum_or_dash(r.big_m_used) + "; warm start " +
                        (!r.warm_start_given ? std::string("none")
                         : r.warm_start_used ? "accepted (" + fmtnum_or_dash(r.warm_start_objective) + ")"
                                             : std::string("offered but not used")) +
                        "; built in " + fmtnum_or_dash(r.build_seconds) + " s, warm start in " +
                        fmtnum_or_dash(r.warm_start_seconds) + " s");
    out.status = r.status;
    out.run_stats = {{"lp_bound", r.lp_bound},
                     {"best_bound", r.best_bound},
                     {"nodes", static_cast<double>(r.nodes)},
                     {"seconds", r.seconds},
                     {"columns", static_cast<double>(r.num_columns)},
                     {"rows", static_cast<double>(r.num_rows)},
                     {"big_m", r.big_m_used},
                     {"warm_start_given", r.warm_start_given ? 1.0 : 0.0},
                     {"warm_start_used", r.warm_start_used ? 1.0 : 0.0},
                     {"warm_start_objective", r.warm_start_objective}};
    if (r.solution) {
      r.solution->stats["best_bound"] = r.best_bound;
      r.solution->stats["gap"] = r.gap;
      r.solution->stats["lp_bound"] = r.lp_bound;
      r.solution->stats["nodes"] = static_cast<double>(r.nodes);
      r.solution->stats["milp_objective"] = r.objective;
    }
    out.plan = std::move(r.solution);
    return out;
  };
  return m;
}

}  // namespace nctd::engine
