#pragma once
// The evolutionary baselines' encoding (paper sec. 5.3, issue 10): a plan as
// a giant tour, one permutation of the N users, cut into routes by a decoder
// (Prins 2004's split, for this problem's rules):
//
//   routes are contiguous pieces of the tour, driving the vehicles in
//   instance order (a vehicle may stay unused), each keeping every route rule
//   (window, arrival, visiting, pairs, its vehicle's seats); a user may be
//   left out (one cover violation each), which cuts the tour there. Among all
//   such splits the decoder takes one with the fewest users left out, then
//   the least SPEC objective w_mean sum OT / NV + w_max max OT.
//
// The sum adds up over pieces and the max does not, so the decoder runs a DP
// over (vehicle, tour position) for the least sum with every piece's OT under
// a cap, and lowers the cap while a lower objective is still possible (a split
// under a lower cap has a sum at least the last one's): usually one to a few
// DPs of O(NV x N x longest route) each.
//
// So a decoded plan is feasible exactly when some split of the tour (vehicles
// in instance order) is, and otherwise its violations are the users it could
// not place: SPEC's "most users served first" for days without a feasible
// plan, and a finer measure for Deb's rule than the routes a plan lacks
// vehicles for (which stalled NSGA-II one route short of feasibility on N = 20
// days: measured, docs/EVOLUTIONARY.md). Every plan is reachable: list its
// routes by vehicle as the tour, and the best split of that tour is at least
// as good by the objective. Why decoded and not carried in the genome: with
// the split carried, random plans almost never meet the windows and the
// paper's budgets found no feasible N = 20 plan. Exact when travel times keep
// the triangle inequality (pieces grow until their first broken rule).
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

// One of (each with probability 1/3): swap two random positions, reverse a
// random slice, move one user to a random position.
void mutate(Genome& genome, Rng& rng);

}  // namespace nctd::evo
