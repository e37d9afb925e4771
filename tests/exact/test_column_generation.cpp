// Column generation's bound (src/exact/column_generation.h): converged, it is
// the LP relaxation of the set-partitioning model over every route (solved
// here over the full enumeration); every bound it reports on the way (the
// Lagrangian ones) lies below that; with the exact method's cap it stays
// below the optimum; stopped, it never claims more than it knows.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/evaluator.h"
#include "exact/column_generation.h"
#include "exact/exact.h"
#include "exact/route_pool.h"
#include "exact/set_partition.h"
#include "exact_fixtures.h"
#include "io/build_instance.h"
#include "milp/cbc_solve.h"
#include "search/insertion.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using testing::distorted_day;
using testing::random_day;

// The LP relaxation of the set-partitioning model over every route of the day.
double full_lp(const Instance& day) {
  StopToken stop;
  const exact::RoutePool pool = exact::enumerate_routes(day, Objective::of(day), {}, stop);
  EXPECT_TRUE(pool.complete);
  const exact::SetPartitionModel m = exact::build_set_partition(day, Objective::of(day), pool, false);
  milp::CbcSettings cs;
  cs.stop = &stop;
  cs.dual_simplex = true;
  const milp::CbcOutcome out = milp::run_cbc(m.lp, cs);
  return out.status == Status::Infeasible ? std::numeric_limits<double>::infinity() : out.lp_bound;
}

// Without cuts unless asked: the LP of the model, which the first tests compare with CBC's.
exact::ColumnGenerationResult bound(const Instance& day, int per_pass = 200, std::vector<double>* passes = nullptr,
                                    double cap = std::numeric_limits<double>::infinity(), int cut_rounds = 0) {
  exact::ColumnGenerationOptions o;
  o.objective = Objective::of(day);
  o.columns_per_pass = per_pass;
  o.cut_rounds = cut_rounds;
  o.ot_cap = cap;
  if (passes) o.on_progress = [passes](const ProgressEvent& e) { passes->push_back(e.bound); };
  StopToken stop({.time_limit_s = 60});
  return exact::column_generation_bound(day, o, stop);
}

TEST(ColumnGeneration, ConvergedItIsTheLpOfTheFullSetPartitioningModel) {
  int compared = 0;
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    const Instance day = random_day(seed, 7 + static_cast<int>(seed % 4), 2 + static_cast<int>(seed % 3));
    const double want = full_lp(day);
    if (!std::isfinite(want)) continue;  // no plan: the master keeps an artificial column
    const exact::ColumnGenerationResult r = bound(day, 1 + static_cast<int>(seed % 5) * 10);
    ASSERT_TRUE(r.converged) << day.name();
    EXPECT_NEAR(r.bound, want, 1e-6 * std::max(1.0, want)) << day.name();
    EXPECT_NEAR(r.lp_value, want, 1e-6 * std::max(1.0, want)) << day.name();
    EXPECT_GT(r.complete_passes, 0);
    ++compared;
  }
  EXPECT_GE(compared, 8);
}

TEST(ColumnGeneration, TheSameWhenTravelTimesBreakTheTriangleInequality) {
  int compared = 0, broken = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const Instance day = distorted_day(seed, 8, 4);
    const double want = full_lp(day);
    if (!std::isfinite(want)) continue;
    broken += !exact::triangle_inequality_holds(day);
    const exact::ColumnGenerationResult r = bound(day, 5);
    ASSERT_TRUE(r.converged) << day.name();
    EXPECT_FALSE(r.triangle && !exact::triangle_inequality_holds(day));
    EXPECT_NEAR(r.bound, want, 1e-6 * std::max(1.0, want)) << day.name();
    ++compared;
  }
  EXPECT_GE(compared, 6);
  EXPECT_GE(broken, 3);  // the path without OT pruning was exercised
}

TEST(ColumnGeneration, EveryBoundOnTheWayIsBelowTheLp) {
  // Few columns per pass: many iterations, and the Lagrangian bound of each complete pass.
  int lagrangian = 0;
  for (uint64_t seed = 20; seed <= 35; ++seed) {
    const Instance day = random_day(seed, 10, 5);
    const double lp = full_lp(day);
    if (!std::isfinite(lp)) continue;
    std::vector<double> passes;
    const exact::ColumnGenerationResult r = bound(day, 2 + static_cast<int>(seed % 3), &passes);
    ASSERT_TRUE(r.converged);
    for (double b : passes) {
      EXPECT_LE(b, lp + 1e-6 * std::max(1.0, lp)) << day.name();
      lagrangian += std::isfinite(b) && b < lp - 1e-6;
    }
  }
  EXPECT_GT(lagrangian, 0);  // some passes gave a bound strictly below the LP, i.e. before convergence
}

TEST(ColumnGeneration, BelowTheOptimumWithTheExactMethodsCapAndWithoutItWithAndWithoutCuts) {
  int checked = 0;
  size_t cuts = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const Instance day = random_day(seed, 3 + static_cast<int>(seed % 4), 1 + static_cast<int>(seed % 3));
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    if (!ex.best) continue;
    const Objective obj = Objective::of(day);
    const double cap = exact::route_ot_cap(day, obj, ex.objective, exact::arc_bound_total_ot(day, obj));
    for (double c : {std::numeric_limits<double>::infinity(), cap}) {
      const exact::ColumnGenerationResult r = bound(day, 200, nullptr, c);
      ASSERT_TRUE(r.converged);
      EXPECT_LE(r.bound, ex.objective + 1e-6) << day.name();
      // With subset-row cuts: still below the optimum, never below the LP.
      const exact::ColumnGenerationResult cut = bound(day, 200, nullptr, c, 20);
      EXPECT_LE(cut.bound, ex.objective + 1e-6) << day.name();
      EXPECT_GE(cut.bound, r.bound - 1e-6) << day.name();
      cuts += cut.cuts;
    }
    ++checked;
  }
  EXPECT_GT(checked, 15);
  EXPECT_GT(cuts, 0u);  // cuts were found and added on some days
}

TEST(ColumnGeneration, SplittingTheMaxOtRangeStaysBelowTheOptimumAndAboveTheRoot) {
  int checked = 0, raised = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed)
    for (const auto& [w_mean, w_max] : {std::pair{1.0, 1.0}, std::pair{1.0, 3.0}, std::pair{0.2, 1.0}}) {
      testing::RandomInstanceOptions ro;
      ro.users = 4 + static_cast<int>(seed % 3);
      ro.vehicles = 2 + static_cast<int>(seed % 2);
      InstanceSpec spec = testing::random_instance_spec(seed, ro);
      spec.params.weights.mean = w_mean;
      spec.params.weights.max = w_max;
      const Instance day = io::build_instance(spec);
      const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
      if (!ex.best) continue;
      const Objective obj = Objective::of(day);
      exact::ColumnGenerationOptions o;
      o.objective = obj;
      o.initial = ex.best;
      o.ot_cap = exact::route_ot_cap(day, obj, ex.objective, exact::arc_bound_total_ot(day, obj));
      StopToken stop;
      const exact::ColumnGenerationResult root = exact::column_generation_bound(day, o, stop);
      ASSERT_TRUE(root.converged);
      const exact::MaxTermSplit split = exact::max_term_split_bound(day, o, root.bound, ex.objective, 12, stop);
      EXPECT_GE(split.bound, root.bound - 1e-12);
      EXPECT_LE(split.bound, ex.objective + 1e-6) << day.name() << " w_max " << w_max;
      raised += split.bound > root.bound + 1e-6;
      ++checked;
    }
  EXPECT_GT(checked, 30);
  EXPECT_GT(raised, 0);
}

TEST(ColumnGeneration, AFleetWithTooManyVehicleRowsGetsTheTotalRowAndAValidBound) {
  // 13 vehicles with incomparable seat counts (i, 12 - i): more than kMaxVehicleRows unions of fits-sets.
  testing::RandomInstanceOptions ro;
  ro.users = 14;
  ro.vehicles = 13;
  InstanceSpec spec = testing::random_instance_spec(17, ro);
  for (int i = 0; i < 13; ++i) spec.vehicles[i] = {"v" + std::to_string(i), i, 12 - i};
  for (size_t u = 0; u < spec.users.size(); ++u) {
    spec.users[u].wheelchair = u % 2 == 0;
    spec.users[u].seats = 2;  // companions: seat needs up to the largest vehicle of each kind
  }
  const Instance day = io::build_instance(spec);
  exact::ExactOptions eo;  // the exact method proves it (its own Hall rows come from the routes that exist)
  eo.objective = Objective::of(day);
  eo.search_seconds = 0.05;
  StopToken limit({.time_limit_s = 60});
  const exact::ExactResult ex = exact::solve_exact(day, eo, limit);
  ASSERT_EQ(ex.status, Status::Optimal);
  exact::ColumnGenerationOptions o;
  o.objective = Objective::of(day);
  StopToken stop;
  const exact::ColumnGenerationResult r = exact::column_generation_bound(day, o, stop);
  EXPECT_FALSE(r.all_vehicle_rows);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.bound, ex.objective + 1e-6);
  EXPECT_GT(r.bound, 0);
  eo.bound_only = true;  // and through the exact method: a bound, not a refusal
  StopToken again({.time_limit_s = 60});
  const exact::ExactResult b = exact::solve_exact(day, eo, again);
  EXPECT_LE(b.best_bound, ex.objective + 1e-6);
}

TEST(ColumnGeneration, StartsFromAPlanAndIsRefusedBeyond64Users) {
  uint64_t seed = 1;
  std::optional<Solution> plan;
  for (; seed < 50 && !(plan && evaluate(random_day(seed, 10, 3), *plan).feasible); ++seed)
    plan = search::construct_cheapest_insertion(random_day(seed, 10, 3));
  const Instance day = random_day(seed - 1, 10, 3);
  ASSERT_TRUE(plan && evaluate(day, *plan).feasible);
  exact::ColumnGenerationOptions o;
  o.objective = Objective::of(day);
  o.initial = plan;
  o.cut_rounds = 0;
  StopToken stop;
  const exact::ColumnGenerationResult r = exact::column_generation_bound(day, o, stop);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.bound, full_lp(day), 1e-6 * std::max(1.0, r.bound));
  const Instance big = random_day(6, 65, 20);
  EXPECT_THROW(exact::column_generation_bound(big, o, stop), InputError);
}

TEST(ColumnGeneration, AStoppedRunReportsNoMoreThanItKnows) {
  const Instance day = random_day(7, 12, 4);
  const double lp = full_lp(day);
  for (double seconds : {0.0, 0.001, 0.01}) {
    exact::ColumnGenerationOptions o;
    o.objective = Objective::of(day);
    o.columns_per_pass = 1;
    StopToken stop({.time_limit_s = seconds});
    const exact::ColumnGenerationResult r = exact::column_generation_bound(day, o, stop);
    if (!r.converged) {
      EXPECT_LE(r.bound, lp + 1e-6 * std::max(1.0, lp));
    }
    if (seconds == 0) {
      EXPECT_EQ(r.bound, -std::numeric_limits<double>::infinity());
    }
  }
}

}  // namespace
}  // namespace nctd
