#pragma once
// The population search (issue 30): a hybrid genetic search after HGS-CVRP /
// HGS-TW (Vidal et al. 2012, 2013; Vidal 2022) and PyVRP, for this problem's
// rules and its min-max objective.
//
//   - The plans it works on may break the windows, the facility arrival, the
//     ride limits, the visiting restriction, the seats and the incompatible
//     pairs, priced by penalty weights (search/penalised_state.h); users
//     fixed to a vehicle stay hard.
//   - Each new plan is educated by the penalised local search
//     (search/penalised_ls.h); one that still breaks a rule is, with
//     probability repair_probability, educated again at ten times the
//     penalties (repair), and added again when that makes it feasible.
//   - The weights follow the share of feasible plans among the last 100
//     educated ones, per kind of rule: below target_feasible - 0.05 a weight
//     rises by 1.2, above target_feasible + 0.05 it falls by 0.85.
//   - The population (search/population.h) keeps feasible and infeasible
//     plans apart; parents by binary tournament, children by selective route
//     exchange and cheapest insertion (search/crossover.h).
//   - After restart_after iterations without a new best, the population is
//     rebuilt from new random plans (the best is kept apart).
//
// The min-max objective is the cost: a route that breaks a rule counts in
// MeanOT and MaxOT with its OT, and its penalty is added once to the plan's
// cost (not folded into the max), so penalties price the break and never
// what the max term would make of it. Only a plan that keeps every rule and
// that nctd::evaluate finds feasible becomes the answer.
//
// Large days (more than trajectory_start_above users): random first plans
// are poor and their descents long (some 30 ms each at N = 1000), so the
// first population also holds the plan of a short run of the trajectory
// search (search.h), which every island receives.
//
// Iterations: each educated plan counts one, those of the first population
// included, so that --max-iterations bounds the work from the start (the
// trajectory start of a large day has its own budget, see the options).
// Deterministic per seed and iteration budget.
//
// Threads (threads > 1): that many islands, each a whole search of its own
// (island 0 with the run's seed, island t with derived_seed(seed, t)), run
// in epochs of `epoch` iterations each, one thread per island. At the end of
// an epoch every island whose best is worse than the best of all receives a
// copy of it (the lowest island wins ties). The iteration budget is shared
// out among the islands (island t gets budget / threads, the first
// budget % threads one more), so a run with --max-iterations is
// deterministic per seed, budget and thread count; under a time limit it
// ends when the limit does, as with one thread. --max-no-improvement is
// checked at the ends of epochs. With one thread no epochs are drawn.
#include <cstdint>
#include <memory>
#include <optional>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/stop.h"
#include "search/neighbours.h"
#include "search/population.h"
#include "search/search.h"

namespace nctd::search {

// What combines the routes a search has seen into a plan: the engine gives
// the population search one where it can (set partitioning,
// exact/route_recombination.h); the search itself knows none. A pool
// belongs to one run: it keeps the routes it was given.
class RoutePoolSolver {
 public:
  virtual ~RoutePoolSolver() = default;
  virtual void add(const std::vector<int>& route) = 0;  // a route (users in order) of a plan
  virtual size_t size() const = 0;                      // routes pooled
  // A plan of pooled routes better than `best`, within the token's time.
  virtual std::optional<Solution> solve(const Solution& best, StopToken& stop) = 0;
};

struct PopulationSearchOptions {
  uint64_t seed = 1;
  std::optional<Objective> objective;  // default: the instance's weights
  std::optional<Solution> initial;     // a plan to start from (joins the first population)
  ProgressFn on_progress;
  int neighbours = 20;  // granular neighbourhood size
  Proximity proximity = Proximity::TimeWindows;
  PopulationParams population;
  int initial_size = 0;          // random plans of the first population; 0: 4 * mu
  int max_exchanged_routes = 5;  // the crossover's k at most (0: any)
  double target_feasible = 0.2;
  double repair_probability = 0.5;
  long restart_after = 20000;
  // Days of more users than this start from the trajectory search's plan
  // (search.h): a share of the time, and at most iterations_per_user * N of
  // its iterations (so that a run with --max-iterations stays deterministic).
  int trajectory_start_above = 300;
  double trajectory_share = 0.3;
  long trajectory_iterations_per_user = 5;
  // Route recombination (RoutePoolSolver, island 0 only): every route that
  // keeps every rule in an educated plan is pooled; after recombine_after
  // iterations without a new best, and again after as many more while the
  // pool grows, the pool's best plan (at most recombine_share of the time
  // left, and recombine_max_s) is educated and joins the population.
  std::shared_ptr<RoutePoolSolver> route_pool;
  long recombine_after = 1000;
  double recombine_share = 0.1;
  double recombine_max_s = 2;
  int threads = 1;
  long epoch = 200;  // iterations per island between exchanges (threads > 1)
};

SearchResult solve_population_search(const Instance& inst, const PopulationSearchOptions& opt, StopToken& stop);

}  // namespace nctd::search
