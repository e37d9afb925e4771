// The route-search engine (search/search.h) as a registered method.
#include "engine/registry.h"
#include "search/search.h"

namespace nctd::engine {

MethodInfo search_method() {
  MethodInfo m;
  m.name = "search";
  m.summary = "iterated local search with ruin-and-recreate over exact O(1) segment moves";
  m.default_time_limit_s = 2;
  m.options = {"time-limit", "max-iterations", "max-no-improvement", "seed",
               "warm-start", "neighbours",     "allow-unassigned"};
  m.run = [](const MethodContext& c) {
    search::SearchOptions opt;
    opt.seed = c.seed;
    opt.objective = c.objective;
    opt.initial = c.initial;
    opt.neighbours = static_cast<int>(c.options.integer("neighbours", opt.neighbours));
    opt.on_progress = c.progress;
    search::SearchResult r = search::solve_search(c.instance, opt, c.stop);
    MethodOutcome out;
    out.iterations = r.iterations;
    out.status = r.best ? Status::Feasible : Status::NoSolution;
    if (!r.best && r.unassigned > 0)
      out.notes.push_back("the best plan found leaves " + std::to_string(r.unassigned) + " users unassigned");
    if (!r.best && c.options.flag("allow-unassigned")) out.partial = std::move(r.best_partial);
    out.plan = std::move(r.best);
    return out;
  };
  return m;
}

}  // namespace nctd::engine
