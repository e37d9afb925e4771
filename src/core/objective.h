#pragma once
// The one objective of SPEC §3, apart from the data (docs/ARCHITECTURE.md, after
// PyVRP's CostEvaluator): its weights, the cost of a route from its figures,
// the cost of a plan from the sum and max of route costs, deltas, the
// (MeanOT, MaxOT) vector for multi-objective methods, and the tolerance that
// decides whether a cost change counts. The evaluator, the segments, the
// search, the MILP builder and (later) the policy's reward all take one, so
// a method can change the weights without rebuilding the Instance.
//
// The instance file's `params` weights are the default (Objective::of); a
// solve may override them (SPEC §8), and the solution records the weights it
// was scored with.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "core/params.h"

namespace nctd {

class Instance;

class Objective {
 public:
  // Two plan costs closer than this are equal (search moves, tie-breaks).
  // Times keep their own tolerance, kTimeEps (core/tolerance.h).
  static constexpr double kCostEps = 1e-9;

  // Throws InputError("weights.<name>", ...) for a weight out of its bound
  // (core/param_fields.h).
  explicit Objective(const Weights& w = {});
  // The instance's own weights (its params).
  static Objective of(const Instance& inst);
  static Weights weights_of(const Params& p);

  const Weights& weights() const { return w_; }

  // Routes fixed outside the ones being planned (solve --lock: the locked
  // routes, on vehicles of their own): their OT sum and max and how many
  // vehicles they hold. An objective with a fixed part prices the whole plan
  // while a method plans the rest: the mean over all vehicles, the max with
  // the fixed routes'. None by default.
  struct Fixed {
    double sum_ot = 0, max_ot = 0;
    int vehicles = 0;
    bool operator==(const Fixed&) const = default;
  };
  Objective with_fixed(const Fixed& fixed) const {
    Objective o = *this;
    o.fixed_ = fixed;
    return o;
  }
  const Fixed& fixed() const { return fixed_; }

  // Whether route costs depend on the pickup times beyond waiting: then a
  // route's schedule trades waiting against deviation and its cost is not a
  // segment figure (core/deviation_schedule.h, route_cost() in route_segment.h).
  bool prices_deviation() const { return w_.deviation > 0; }
  // Whether the objective is the paper's form (mean and max, no vehicle
  // cost): what the exact method's route caps assume.
  bool is_mean_max() const { return w_.aggregate == Aggregate::MeanMax && w_.vehicle == 0; }
  // OT_k of a used vehicle = w_t * travel + w_s * stay + w_dev * deviation
  // (deviation: sum over the route's users of |pickup - requested|) + the
  // vehicle cost; each extra term is 0 when its weight is. An unused
  // vehicle's OT is 0.
  double route_cost(double travel, double stay, double deviation) const {
    double ot = w_.travel * travel + w_.stay * stay;
    if (w_.deviation > 0) ot += w_.deviation * deviation;
    if (w_.vehicle > 0) ot += w_.vehicle;
    return ot;
  }
  // f = sum_weight * sum_ot + max_weight * max_ot: the paper's w_mean / NV
  // (NV: vehicles available, the fixed part's included) and w_max, or 1 and
  // 0 for the total. What model builders write as coefficients.
  double sum_weight(int num_vehicles) const {
    return w_.aggregate == Aggregate::Total ? 1.0 : w_.mean / (num_vehicles + fixed_.vehicles);
  }
  double max_weight() const { return w_.aggregate == Aggregate::Total ? 0.0 : w_.max; }
  // f, with the fixed part's routes.
  double plan_cost(double sum_ot, double max_ot, int num_vehicles) const {
    if (w_.aggregate == Aggregate::Total) return sum_ot + fixed_.sum_ot;
    return w_.mean * (sum_ot + fixed_.sum_ot) / (num_vehicles + fixed_.vehicles) +
           w_.max * std::max(max_ot, fixed_.max_ot);
  }
  // Change of f when (sum, max) of route costs go from before to after.
  double delta(double sum_before, double max_before, double sum_after, double max_after, int num_vehicles) const {
    if (w_.aggregate == Aggregate::Total) return sum_after - sum_before;
    return w_.mean * (sum_after - sum_before) / (num_vehicles + fixed_.vehicles) +
           w_.max * (std::max(max_after, fixed_.max_ot) - std::max(max_before, fixed_.max_ot));
  }
  // The largest cost one route may have in a plan of cost at most `budget`
  // whose route costs sum to at least `sum_lower` (the exact method's route
  // cap, docs/EXACT.md): MaxOT is at least each route's cost, so
  // w_max * OT <= budget - w_mean (sum_lower + fixed) / NV; without a max
  // term OT <= sum <= budget NV / w_mean - fixed; for the total, OT <= budget
  // - fixed. Infinite when nothing bounds it.
  double route_cost_cap(double budget, double sum_lower, int num_vehicles) const {
    if (!std::isfinite(budget)) return std::numeric_limits<double>::infinity();
    const double sw = sum_weight(num_vehicles), mw = max_weight();
    if (mw > 0) return (budget - sw * (sum_lower + fixed_.sum_ot)) / mw;
    if (sw > 0) return budget / sw - fixed_.sum_ot;
    return std::numeric_limits<double>::infinity();
  }
  // An upper bound on the cost of a used route whose travel + stay minutes are
  // at most `minutes`, deviation aside (each minute weighted at most max(w_t, w_s)).
  double route_cost_bound(double minutes) const {
    return std::max(w_.travel, w_.stay) * minutes + (w_.vehicle > 0 ? w_.vehicle : 0.0);
  }
  // (MeanOT, MaxOT): the two objectives of NSGA-II / MOEA/D, unweighted by
  // w_mean / w_max (the route weights w_t, w_s are inside OT).
  static std::array<double, 2> vector(double sum_ot, double max_ot, int num_vehicles) {
    return {sum_ot / num_vehicles, max_ot};
  }

 private:
  Weights w_;
  Fixed fixed_;
};

// Parses "travel=0.9,stay=0.1,mean=1,max=1,deviation=0,vehicle=0,objective=mean-max"
// (any subset, any order) on top of
// base. Throws InputError(option, ...) naming the bad key or value.
Weights parse_weights(std::string_view text, const Weights& base, const std::string& option = "--weights");
std::string format_weights(const Weights& w);

}  // namespace nctd
