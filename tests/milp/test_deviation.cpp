// The deviation weight (SPEC §8, docs/DEVIATION.md) checked against CBC:
// the schedule's dynamic program against the route's linear program solved
// by CBC, and the MILP's deviation rows against the exhaustive optimum.
#include <gtest/gtest.h>

#include <cmath>

#include "core/deviation_schedule.h"
#include "core/evaluator.h"
#include "core/route_segment.h"
#include "io/build_instance.h"
#include "milp/cbc_solve.h"
#include "milp/milp.h"
#include "milp_fixtures.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;

// min w_s * (t_m - t_1) + w_dev * sum |t_j - TS_j| over the route's rules, as
// an LP written straight from SPEC §2 and §8 (not from the dynamic program).
double route_lp_optimum(const Instance& inst, double w_stay, double w_dev, const std::vector<int>& users) {
  LinearProgram lp;
  const size_t m = users.size();
  std::vector<int> t(m), d(m);
  double min_arrive_by = kInf;
  for (size_t p = 0; p < m; ++p) {
    const int u = users[p];
    t[p] = lp.add_col("t" + std::to_string(p), inst.earliest(u), inst.latest(u), 0, false);
    d[p] = lp.add_col("d" + std::to_string(p), 0, kInf, w_dev, false);
    lp.add_row("dlo" + std::to_string(p), {{d[p], 1}, {t[p], -1}}, -inst.requested(u), kInf);
    lp.add_row("dhi" + std::to_string(p), {{d[p], 1}, {t[p], 1}}, inst.requested(u), kInf);
    if (p > 0)
      lp.add_row("seq" + std::to_string(p), {{t[p], 1}, {t[p - 1], -1}},
                 inst.task(users[p - 1]) + inst.travel(users[p - 1], u), kInf);
    min_arrive_by = std::min(min_arrive_by, inst.arrive_by(u));
  }
  const int last = users.back();
  const double tail = inst.task(last) + inst.travel(last, 0);
  lp.add_row("arrival", {{t[m - 1], 1}}, -kInf, min_arrive_by - inst.params().beta - tail);
  for (size_t p = 0; p < m; ++p)
    if (std::isfinite(inst.max_ride(users[p])))
      lp.add_row("ride" + std::to_string(p), {{t[m - 1], 1}, {t[p], -1}}, -kInf, inst.max_ride(users[p]) - tail);
  // w_s * (t_m - t_1) as column costs
  lp.obj[t[m - 1]] += w_stay;
  lp.obj[t[0]] -= w_stay;
  StopToken stop({.time_limit_s = 30});
  CbcSettings settings;
  settings.stop = &stop;
  const CbcOutcome out = run_cbc(lp, settings);
  EXPECT_EQ(out.status, Status::Optimal) << out.error;
  return out.objective;
}

// The same objective at the dynamic program's pickups, and their feasibility.
double schedule_value(const Instance& inst, double w_stay, double w_dev, const std::vector<int>& users,
                      const std::vector<double>& t) {
  const size_t m = users.size();
  double min_arrive_by = kInf;
  for (size_t p = 0; p < m; ++p) {
    const int u = users[p];
    EXPECT_GE(t[p], inst.earliest(u) - 1e-6);
    EXPECT_LE(t[p], inst.latest(u) + 1e-6);
    if (p > 0) {
      EXPECT_GE(t[p] - t[p - 1], inst.task(users[p - 1]) + inst.travel(users[p - 1], u) - 1e-6);
    }
    min_arrive_by = std::min(min_arrive_by, inst.arrive_by(u));
  }
  const double back = t[m - 1] + inst.task(users.back()) + inst.travel(users.back(), 0);
  EXPECT_LE(back, min_arrive_by - inst.params().beta + 1e-6);
  for (size_t p = 0; p < m; ++p) EXPECT_LE(back - t[p], inst.max_ride(users[p]) + 1e-6);
  return w_stay * (t[m - 1] - t[0]) + w_dev * deviation_of(inst, users, t);
}

TEST(DeviationSchedule, DynamicProgramMatchesTheRoutesLinearProgram) {
  int routes = 0, with_rides = 0, moved = 0;
  const double weights[][2] = {{0.1, 0.05}, {0.1, 0.2}, {0.1, 1.0}, {0, 0.3}, {1, 0.01}};
  for (uint64_t seed = 1; seed <= 120; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed % 4);
    ro.vehicles = 2;
    ro.horizon = 40 + 10 * static_cast<double>(seed % 5);  // close times: routes of several users keep their rules
    InstanceSpec spec = testing::random_instance_spec(seed, ro);
    Rng rng(seed);
    const bool rides = seed % 2 == 0;
    if (rides)
      for (UserSpec& u : spec.users)
        if (rng.uniform_int(0, 2) > 0) u.max_ride = 25 + rng.uniform_int(0, 30);
    const Instance inst = io::build_instance(spec);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<int> order(static_cast<size_t>(inst.num_users()));
      for (int u = 1; u <= inst.num_users(); ++u) order[static_cast<size_t>(u - 1)] = u;
      rng.shuffle(order);
      order.resize(static_cast<size_t>(rng.uniform_int(1, std::min(5, inst.num_users()))));
      if (!route_timing(inst, segment_of(inst, order)).timing_feasible) continue;
      const auto& w = weights[(seed + static_cast<uint64_t>(trial)) % 5];
      std::vector<double> t;
      const DeviationChoice d = deviation_schedule(inst, w[0], w[1], order, &t);
      ASSERT_EQ(t.size(), order.size());
      const double dp = schedule_value(inst, w[0], w[1], order, t);
      EXPECT_NEAR(dp, route_lp_optimum(inst, w[0], w[1], order), 1e-6) << "seed " << seed << " trial " << trial;
      EXPECT_NEAR(d.deviation, deviation_of(inst, order, t), 1e-9);
      ++routes;
      with_rides += rides;
      moved += std::fabs(t.back() - min_wait_schedule(inst, order).pickups.back()) > 1e-6;
    }
  }
  EXPECT_GE(routes, 400);
  EXPECT_GE(with_rides, 150);
  EXPECT_GE(moved, 50);  // the weight changes the schedule, not just its price
  RecordProperty("routes", routes);
}

TEST(DeviationMilp, RandomTinyDaysMatchTheExhaustiveOptimum) {
  int feasible = 0;
  for (uint64_t seed = 1; feasible < 16 && seed <= 80; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 3 + static_cast<int>(seed % 3);
    ro.vehicles = 2 + static_cast<int>(seed % 2);
    InstanceSpec spec = testing::random_instance_spec(seed, ro);
    spec.params.weights.deviation = seed % 3 == 0 ? 0.05 : seed % 3 == 1 ? 0.3 : 2.0;
    if (seed % 4 == 0) spec.params.max_ride = 45;
    const Instance inst = io::build_instance(spec);
    const auto ex = testing::solve_exhaustive(inst);
    const MilpResult r = testing::solve_milp_within(inst, testing::exact_options());
    if (!ex.best) {
      EXPECT_EQ(r.status, Status::Infeasible) << "seed " << seed;
      continue;
    }
    ++feasible;
    ASSERT_EQ(r.status, Status::Optimal) << "seed " << seed << ": " << r.error;
    const Evaluation ev = evaluate(inst, *r.solution);
    EXPECT_TRUE(ev.feasible) << "seed " << seed;
    EXPECT_NEAR(ev.objective, ex.objective, 1e-6) << "seed " << seed;
    EXPECT_NEAR(r.objective, ev.objective, 1e-6) << "seed " << seed;  // CBC's own times price it the same
  }
  EXPECT_GE(feasible, 14);
}

}  // namespace
}  // namespace nctd
