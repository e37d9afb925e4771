#pragma once
// NSGA-II (Deb et al. 2002) and MOEA/D (Zhang & Li 2007) over the genome of
// evo/genome.h with Deb's feasibility rule (evo/fitness.h), the paper's
// evolutionary baselines (sec. 5.3). Operators: order crossover with
// probability 0.9 (else the first parent is copied), then one swap,
// inversion or move mutation on every child (the paper names neither; swap
// and inversion are pymoo's permutation defaults, the move lowered the mean
// N = 20 OT by 2% over 10 days, docs/results/evolutionary.md). Initial population: uniform random
// permutations. Deterministic by seed.
//
// NSGA-II: fast non-dominated sorting by constrained dominance, crowding
// distance, binary tournament on (rank, crowding), (mu + lambda) survival;
// population 200, 400 generations. MOEA/D: `population` weight vectors
// (i/(P-1), 1 - i/(P-1)) over (MeanOT, MaxOT), neighbourhoods of the T = 20
// nearest weights, parents from the neighbourhood, Tchebycheff scalarisation
// with the ideal point updated by every feasible evaluation, a child replacing each
// neighbour it is not worse than by Deb's rule (evo/fitness.h); 80,000
// evaluations. MOEA/D keeps no external archive: --front reads the final
// population. Binary tournaments draw with replacement.
#include <functional>
#include <optional>
#include <vector>

#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/stop.h"
#include "evo/fitness.h"

namespace nctd::evo {

struct Member {
  Genome genome;
  Fitness fitness;
};

struct EvolutionOptions {
  int population = 200;
  long generations = 400;     // NSGA-II
  long evaluations = 80'000;  // MOEA/D (the initial population counts and is always evaluated whole)
  int neighbours = 20;        // MOEA/D's T
  uint64_t seed = 1;
  Objective objective;
  ProgressFn on_progress;
};

struct EvolutionResult {
  std::vector<Member> population;  // the final population
  long evaluations = 0;
  long generations = 0;
};

// Indices of each front, best first, by constrained dominance. O(n^2); polls stop (when given) per member
// and returns no fronts once it trips.
std::vector<std::vector<int>> non_dominated_fronts(const std::vector<Fitness>& fitness, StopToken* stop = nullptr);
// Crowding distance of each member of one front (same order); boundary members +inf.
std::vector<double> crowding_distance(const std::vector<Fitness>& fitness, const std::vector<int>& front);

// Each generation counts as one iteration of the stop token. The token is polled throughout, the set-up
// too (the initial population, MOEA/D's neighbourhoods): a stop there returns the members scored so far
// (possibly fewer than the population, possibly none).
EvolutionResult run_nsga2(const Instance& inst, const EvolutionOptions& options, StopToken& stop);
EvolutionResult run_moead(const Instance& inst, const EvolutionOptions& options, StopToken& stop);

// The reported plan: the feasible member with the lowest SPEC objective (nullopt: none feasible).
std::optional<Member> best_feasible(const std::vector<Member>& population);
// The feasible members no other feasible member dominates, by MeanOT (duplicates of a point kept once).
std::vector<Member> feasible_front(const std::vector<Member>& population);

}  // namespace nctd::evo
