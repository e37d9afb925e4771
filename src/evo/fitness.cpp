#include "evo/fitness.h"

#include <algorithm>
#include <cmath>

#include "core/evaluator.h"

namespace nctd::evo {

Fitness score(const Instance& inst, const Genome& genome, const Objective& objective) {
  const Evaluation ev = evaluate(inst, decode_genome(inst, objective, genome), objective);
  Fitness f;
  f.violations = static_cast<int>(ev.violations.size());
  f.mean_ot = ev.mean_ot;
  f.max_ot = ev.max_ot;
  f.objective = ev.objective;
  return f;
}

bool dominates(const Fitness& a, const Fitness& b) {
  return a.mean_ot <= b.mean_ot && a.max_ot <= b.max_ot && (a.mean_ot < b.mean_ot || a.max_ot < b.max_ot);
}

bool constrained_dominates(const Fitness& a, const Fitness& b) {
  if (a.feasible() != b.feasible()) return a.feasible();
  if (!a.feasible()) return a.violations < b.violations;
  return dominates(a, b);
}

bool deb_better(const Fitness& a, double scalar_a, const Fitness& b, double scalar_b) {
  if (a.feasible() != b.feasible()) return a.feasible();
  if (!a.feasible()) return a.violations < b.violations;
  return scalar_a <= scalar_b;
}

double tchebycheff(const Fitness& f, const std::vector<double>& lambda, const std::vector<double>& ideal) {
  return std::max(lambda[0] * std::abs(f.mean_ot - ideal[0]), lambda[1] * std::abs(f.max_ot - ideal[1]));
}

}  // namespace nctd::evo
