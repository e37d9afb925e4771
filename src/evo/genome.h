#pragma once
// The evolutionary baselines' encoding (paper sec. 5.3, issue 10): a plan as
// one permutation of N users and NV - 1 route separators, the split carried
// in the genome. Route k is the users between separator k-1 and separator k,
// on vehicle k (instance order); a route may be empty. Separators are the
// tokens -1 .. -(NV-1), so every token is distinct and the genome is a plain
// permutation that order crossover and swap / inversion mutation keep valid.
//
// Why carried, not decoded: an optimal split of a giant tour (Prins) needs an
// objective that adds up over routes; MaxOT does not, and heterogeneous seats
// make the split vehicle-dependent. Carrying the split keeps the baseline
// what the paper describes (a GA over plans, feasibility by Deb's rule)
// rather than a stronger hybrid.
#include <vector>

#include "core/instance.h"
#include "core/rng.h"
#include "core/solution.h"

namespace nctd::evo {

using Genome = std::vector<int>;

// A uniformly random permutation of the N users and NV - 1 separators.
Genome random_genome(const Instance& inst, Rng& rng);

// The plan the genome encodes: NV routes (empty ones dropped), route k on vehicle k.
Solution decode_genome(const Genome& genome);

// Order crossover (OX, Davis 1985): the child keeps a random slice of `a` in
// place and fills the other positions with the remaining tokens in b's
// order, starting after the slice.
Genome order_crossover(const Genome& a, const Genome& b, Rng& rng);

// Swap two random positions, or reverse a random slice (each with
// probability 1/2).
void mutate(Genome& genome, Rng& rng);

}  // namespace nctd::evo
