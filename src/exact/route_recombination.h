#pragma once
// Set partitioning over the routes a search has seen (issue 30): the best
// plan whose every route is one of them, by the set-partitioning model of
// exact/set_partition.h (the objective's max term exact, vehicles by Hall's
// rows). The population search offers it every route that keeps every rule
// and asks for a plan when it stalls (search/hgs.h, RoutePoolSolver): a plan
// there often needs one route from each of several plans, which no crossover
// of two parents and no local move reaches (maebashi-sim N = 50, day 9: ten of
// the optimum's eleven routes were among the 2,151 seen, spread over the
// population). After Subramanian et al.'s ILS-SP and the set-partitioning
// step of the EURO-NeurIPS 2022 VRPTW entries.
//
// Days of at most kMaxUsers users (routes are 64-bit user sets) whose users
// may ride in any vehicle (the model has no fixed vehicles); the engine gives
// the search none otherwise.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"
#include "core/stop.h"
#include "exact/route_pool.h"
#include "search/hgs.h"

namespace nctd::exact {

// True when route recombination can model the day.
bool recombination_applies(const Instance& inst, const Objective& objective);

class RouteRecombination : public search::RoutePoolSolver {
 public:
  RouteRecombination(const Instance& inst, const Objective& objective, uint64_t seed);

  // A route that keeps every rule (the kernel's check; others are ignored).
  // Each user set is kept once, in the lowest-OT order offered.
  void add(const std::vector<int>& route) override;
  size_t size() const override { return pool_.routes.size(); }
  // The best plan of the pooled routes within the token's time (CBC warm-
  // started from `best`, whose routes must have been added); nullopt when it
  // is not better than `best` or CBC found none.
  std::optional<Solution> solve(const Solution& best, StopToken& stop) override;

 private:
  const Instance& inst_;
  Objective objective_;
  uint64_t seed_;
  RoutePool pool_;
  std::unordered_map<UserMask, size_t> index_;
  std::vector<SeatCount> capacities_;
  bool broken_ = false;  // the fleet has too many seat kinds for the model
};

}  // namespace nctd::exact
