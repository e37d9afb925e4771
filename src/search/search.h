#pragma once
// The route-search engine: an iterated local search (ILS) with ruin-and-
// recreate perturbation and a decreasing threshold acceptance.
//
// Why ILS and not HGS or a population ALNS: routes here are short (a few
// seats) and tightly timed, so most of the quality comes from the local
// search's exact, O(1)-scored inter-route moves and from freeing or opening
// vehicles; a population adds crossover machinery (and a split procedure that
// must respect time windows and incompatibilities) for little gain at the
// 1-second budgets of the benchmark. Ruin-and-recreate gives the large steps
// that the min-max term needs (moving several users off the longest route at
// once), and the state stays feasible throughout: instead of penalty weights,
// users that fit nowhere stay unassigned, and solutions are compared
// lexicographically by (unassigned users, objective). Only a solution that
// covers everybody and passes nctd::evaluate is ever returned.
//
// Objective: w_mean * MeanOT + w_max * MaxOT over all NV vehicles (unused
// ones count 0 in the mean), scored exactly per move (segments); ties are
// broken by sum OT^2 (min-max-aware: prefers balanced routes, which opens the
// way to lowering the max). Hard limit on vehicles: one route per vehicle
// slot; a move may swap the two vehicles involved or move a route onto a free
// vehicle when seats require it (heterogeneous fleet).
//
// Stopping: the caller's StopToken (time, iterations, no improvement,
// interrupt). One ruin-and-recreate iteration counts as one iteration.
// Deterministic per seed and iteration budget: with max_iterations set, the
// acceptance schedule follows the iteration count, not the clock, so the same
// seed and budget give the same plan on any machine (unless the time limit
// or an interrupt stops the run first).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/instance.h"
#include "core/objective.h"
#include "core/progress.h"
#include "core/solution.h"
#include "core/stop.h"

namespace nctd::search {

struct SearchOptions {
  uint64_t seed = 1;
  std::optional<Objective> objective;  // default: the instance's weights
  std::optional<Solution> initial;     // a plan to start from (repaired / partly kept if infeasible)
  // Called after every iteration (improved marks a new best); callers throttle.
  ProgressFn on_progress;
  int neighbours = 20;            // granular neighbourhood size k
  int max_ruin = 0;               // users removed per iteration at most; 0: min(N, max(3, min(40, N/10)))
  double start_threshold = 0.01;  // acceptance: worse by up to this share of the best objective, falling to 0
  int restart_after = 300;        // iterations without a new best before going back to the best plan
};

struct SearchResult {
  std::optional<Solution> best;  // feasible per nctd::evaluate; nullopt when none was found
  long iterations = 0;
  double seconds = 0;
  double objective = 0;  // of best, from nctd::evaluate (0 when none)
  int unassigned = 0;    // users the best plan found leaves out when best is nullopt
  // When best is nullopt: the best plan found, which serves all but `unassigned` users (routes of the served
  // ones, each route feasible; the evaluator reports only the uncovered users). For --allow-unassigned.
  std::optional<Solution> best_partial;
  Status status = Status::NoSolution;         // Feasible, or NoSolution
  std::map<std::string, long> moves_applied;  // per operator
};

SearchResult solve_search(const Instance& inst, const SearchOptions& opt, StopToken& stop);

}  // namespace nctd::search
