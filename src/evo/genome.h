#pragma once
// The evolutionary baselines' encoding (paper sec. 5.3, issue 10): a plan as
// a giant tour, one permutation of the N users, split into at most NV routes
// by a decoder (Prins 2004's split, for this problem's rules):
//
//   routes are contiguous pieces of the tour, driven by the vehicles in
//   instance order (a vehicle may stay unused); among all such splits the
//   decoder takes one with the fewest infeasible routes, then the least total
//   OT (= NV x MeanOT), by dynamic programming over (vehicle, tour position).
//
// A route is feasible when the evaluator's route rules hold (seats, pairs,
// window, arrival, visiting: the one segment kernel). A piece that breaks a
// rule stays breakable only as a whole: it counts one infeasible route and no
// OT, so when no feasible split exists the decoder still returns a plan (with
// the fewest broken routes) for Deb's rule to rank by the evaluator's
// violations. Why a decoded split and not one carried in the genome: with the
// split carried, uniformly random plans almost never meet the windows and the
// paper's budgets found no feasible N = 20 plan (measured, docs/RESULTS.md);
// the paper's NSGA-II did. MaxOT does not add up over routes, so the split
// optimises the mean only; MaxOT is the second objective the GA trades off.
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/rng.h"
#include "core/solution.h"

namespace nctd::evo {

using Genome = std::vector<int>;  // the users 1..N in tour order

Genome random_genome(const Instance& inst, Rng& rng);

// The plan the split decoder makes of the tour (empty routes left out).
Solution decode_genome(const Instance& inst, const Objective& objective, const Genome& tour);

// Order crossover (OX, Davis 1985): the child keeps a random slice of `a` in
// place and fills the other positions with the remaining tokens in b's
// order, starting after the slice.
Genome order_crossover(const Genome& a, const Genome& b, Rng& rng);

// Swap two random positions, or reverse a random slice (each with
// probability 1/2).
void mutate(Genome& genome, Rng& rng);

}  // namespace nctd::evo
