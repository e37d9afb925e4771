// The two route searches as registered methods: the trajectory search
// (search/search.h) and the population search (search/hgs.h). They read the
// same options the same way and report through one outcome.
#include "engine/registry.h"
#include "exact/route_recombination.h"
#include "search/hgs.h"
#include "search/search.h"

namespace nctd::engine {

namespace {

// The options both searches read, into either's options.
template <class Options>
Options search_options(const MethodContext& c) {
  Options opt;
  opt.seed = c.seed;
  opt.objective = c.objective;
  opt.initial = c.initial;
  opt.neighbours = static_cast<int>(c.options.integer("neighbours", opt.neighbours));
  opt.on_progress = c.progress;
  return opt;
}

MethodOutcome outcome_of(search::SearchResult r, const MethodContext& c) {
  MethodOutcome out;
  out.iterations = r.iterations;
  out.status = r.best ? Status::Feasible : Status::NoSolution;
  if (!r.best)
    out.notes.push_back(r.unassigned > 0
                            ? "the best plan found leaves " + std::to_string(r.unassigned) + " users unassigned"
                            : std::string("no plan found that keeps every rule"));
  if (!r.best && c.options.flag("allow-unassigned")) out.partial = std::move(r.best_partial);
  out.plan = std::move(r.best);
  return out;
}

}  // namespace

MethodInfo search_method() {
  MethodInfo m;
  m.name = "search";
  m.labeller = true;
  m.plans_shifts = true;
  m.plans_trips = true;
  m.summary = "iterated local search with ruin-and-recreate over exact O(1) segment moves";
  m.default_time_limit_s = 2;
  m.options = {"time-limit", "max-iterations", "max-no-improvement", "seed",
               "warm-start", "neighbours",     "allow-unassigned"};
  m.run = [](const MethodContext& c) {
    const auto opt = search_options<search::SearchOptions>(c);
    return outcome_of(search::solve_search(c.instance, opt, c.stop), c);
  };
  return m;
}

MethodInfo hgs_method() {
  MethodInfo m;
  m.name = "hgs";
  m.summary = "hybrid genetic search: penalised infeasible plans, a population with route-exchange crossover";
  m.default_time_limit_s = 2;
  m.prices_deviation = false;  // segment figures only (search/penalised_state.h)
  m.plans_shifts = true;
  m.options = {"time-limit", "max-iterations", "max-no-improvement", "seed", "warm-start", "neighbours", "threads"};
  m.run = [](const MethodContext& c) {
    auto opt = search_options<search::PopulationSearchOptions>(c);
    opt.threads = static_cast<int>(c.options.integer("threads", opt.threads));
    const Objective objective = opt.objective ? *opt.objective : Objective::of(c.instance);
    if (exact::recombination_applies(c.instance, objective))
      opt.route_pool = std::make_shared<exact::RouteRecombination>(c.instance, objective, c.seed);
    return outcome_of(search::solve_population_search(c.instance, opt, c.stop), c);
  };
  return m;
}

}  // namespace nctd::engine
