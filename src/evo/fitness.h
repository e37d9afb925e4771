#pragma once
// What the evolutionary baselines compare (paper sec. 5.3): the shared
// evaluator's count of violated constraints and its two objectives, MeanOT
// and MaxOT, and Deb's feasibility rule (Deb 2000) exactly as the paper states
// it: of two violators the one with fewer violated constraints wins; a
// feasible one beats a violator; two feasible ones are compared by the
// objectives (Pareto dominance in NSGA-II, the Tchebycheff value in MOEA/D).
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "evo/genome.h"

namespace nctd::evo {

struct Fitness {
  int violations = 0;  // the evaluator's violations of the decoded plan
  double mean_ot = 0, max_ot = 0;
  double objective = 0;  // the SPEC objective (weights applied), for the reported plan
  bool feasible() const { return violations == 0; }
};

Fitness score(const Instance& inst, const Genome& genome, const Objective& objective);

// Pareto dominance on (MeanOT, MaxOT): no worse in both, better in one.
bool dominates(const Fitness& a, const Fitness& b);
// Deb's rule with Pareto dominance for two feasible ones (NSGA-II's order).
bool constrained_dominates(const Fitness& a, const Fitness& b);
// MOEA/D's replacement test: Deb's rule with a scalar for two feasible ones,
// true when a may replace b: a feasible one beats a violator, of two
// violators strictly fewer violations, of two feasible ones a scalar no
// larger (Zhang & Li 2007 replace on <=).
bool deb_better(const Fitness& a, double scalar_a, const Fitness& b, double scalar_b);

// Tchebycheff value max_j lambda_j |f_j - z_j| over (MeanOT, MaxOT).
double tchebycheff(const Fitness& f, const std::vector<double>& lambda, const std::vector<double>& ideal);

}  // namespace nctd::evo
