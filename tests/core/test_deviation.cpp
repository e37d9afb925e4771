// The deviation weight (SPEC §8, docs/DEVIATION.md): hand-computed schedules
// on the SPEC §3 worked example, then properties of the schedule.
#include <gtest/gtest.h>

#include <cmath>

#include "core/deviation_schedule.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "core/route_segment.h"
#include "core/tolerance.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

constexpr int A = 1, B = 2, C = 3, D = 4;

Solution worked_plan() {
  Solution s;
  s.routes = {{0, {A, B}}, {1, {C, D}}, {2, {}}};
  return s;
}

Objective with_deviation(double w_dev) {
  Weights w;
  w.deviation = w_dev;
  return Objective(w);
}

// docs/DEVIATION.md, worked example, w_dev = 0.05. v1 (a -> b): a is asked
// for at 08:00 and b at 08:10, but 6 min apart b cannot follow a by 10
// without waiting 4 (0.4); sliding the route without waiting, a at 08:00 +x
// and b at 08:06 +x, deviates 4 min for any x in [0, 4] (0.2): the tie goes
// to the earliest end, a 08:00, b 08:06, OT = 15.3 + 0.5 + 0.2 = 16.0. v2 (c -> d): c is at its
// window's close already and d waits for 08:30 -- moving d later costs 0.1
// per min of waiting and saves 0.05 of deviation: the min-waiting schedule
// stays, deviation 10 + 10, OT = 18.9 + 1.1 + 1.0 = 21.0.
TEST(Deviation, WorkedExampleLightWeight) {
  const Instance inst = testing::worked_example();
  const Evaluation ev = evaluate(inst, worked_plan(), with_deviation(0.05));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  const RouteSchedule& v1 = ev.routes[0].schedule;
  EXPECT_NEAR(v1.pickups[0], 480, kTimeEps);  // 08:00
  EXPECT_NEAR(v1.pickups[1], 486, kTimeEps);  // 08:06
  EXPECT_NEAR(v1.waiting, 0, kTimeEps);
  EXPECT_NEAR(v1.deviation, 4, kTimeEps);
  EXPECT_NEAR(v1.return_time, 497, kTimeEps);  // 08:17
  EXPECT_NEAR(ev.routes[0].ot, 16.0, 1e-9);
  const RouteSchedule& v2 = ev.routes[1].schedule;
  EXPECT_NEAR(v2.pickups[0], 495, kTimeEps);  // 08:15
  EXPECT_NEAR(v2.pickups[1], 510, kTimeEps);  // 08:30
  EXPECT_NEAR(v2.deviation, 20, kTimeEps);
  EXPECT_NEAR(ev.routes[1].ot, 21.0, 1e-9);
  EXPECT_NEAR(ev.deviation, 24, kTimeEps);
  EXPECT_NEAR(ev.mean_ot, 37.0 / 3, 1e-9);
  EXPECT_NEAR(ev.max_ot, 21.0, 1e-9);
  EXPECT_NEAR(ev.objective, 37.0 / 3 + 21.0, 1e-9);
}

// w_dev = 0.2: a minute of deviation now costs more than a minute of
// waiting, so every user is fetched at its requested time: v1 a 08:00, b
// 08:10 (4 min waiting), OT = 15.3 + 0.9 = 16.2; v2 c 08:05, d 08:40 (28 min
// waiting), OT = 18.9 + 3.1 = 22.0.
TEST(Deviation, WorkedExampleHeavyWeightFetchesEveryoneAtTheRequestedTime) {
  const Instance inst = testing::worked_example();
  const Evaluation ev = evaluate(inst, worked_plan(), with_deviation(0.2));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  EXPECT_NEAR(ev.routes[0].schedule.pickups[0], 480, kTimeEps);
  EXPECT_NEAR(ev.routes[0].schedule.pickups[1], 490, kTimeEps);
  EXPECT_NEAR(ev.routes[0].schedule.waiting, 4, kTimeEps);
  EXPECT_NEAR(ev.routes[0].ot, 16.2, 1e-9);
  EXPECT_NEAR(ev.routes[1].schedule.pickups[0], 485, kTimeEps);
  EXPECT_NEAR(ev.routes[1].schedule.pickups[1], 520, kTimeEps);
  EXPECT_NEAR(ev.routes[1].schedule.waiting, 28, kTimeEps);
  EXPECT_NEAR(ev.routes[1].ot, 22.0, 1e-9);
  EXPECT_NEAR(ev.deviation, 0, kTimeEps);
}

// Without the weight nothing changes: the SPEC §3 schedule and OT 31.933.
TEST(Deviation, ZeroWeightIsThePapersObjective) {
  const Instance inst = testing::worked_example();
  const Evaluation ev = evaluate(inst, worked_plan(), with_deviation(0));
  EXPECT_NEAR(ev.routes[0].schedule.pickups[0], 474, kTimeEps);
  EXPECT_NEAR(ev.ot, 31.933333333, 1e-6);
  EXPECT_NEAR(ev.deviation, 16 + 20, kTimeEps);  // reported all the same
}

// A ride limit binds: c -> d at 08:05 / 08:40 rides c 46 min; with max_ride
// 40 the gap t_d - t_c may be 29 at most. Raising c or lowering d costs the
// same (0.2 - 0.1 per minute), so the tie goes to the earlier last pickup:
// d at 08:34, c at 08:05; waiting 22, deviation 6, OT = 18.9 + 2.5 + 1.2.
TEST(Deviation, RideLimitBindsAndTiesGoToTheEarlierEnd) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.users[C - 1].max_ride = 40;
  const Instance inst = io::build_instance(spec);
  const Evaluation ev = evaluate(inst, worked_plan(), with_deviation(0.2));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  const RouteSchedule& v2 = ev.routes[1].schedule;
  EXPECT_NEAR(v2.pickups[0], 485, kTimeEps);
  EXPECT_NEAR(v2.pickups[1], 514, kTimeEps);
  EXPECT_NEAR(v2.rides[0], 40, kTimeEps);
  EXPECT_NEAR(ev.routes[1].ot, 18.9 + 2.5 + 1.2, 1e-9);
}

// One user alone is fetched at the requested time (the min-waiting schedule
// takes the window's opening, 10 min early), deadline permitting.
TEST(Deviation, AUserAloneIsFetchedAtTheRequestedTime) {
  const Instance inst = testing::worked_example();
  std::vector<double> t;
  deviation_schedule(inst, 0.1, 0.01, std::vector<int>{D}, &t);
  EXPECT_NEAR(t[0], 520, kTimeEps);
  EXPECT_NEAR(min_wait_schedule(inst, std::vector<int>{D}).pickups[0], 510, kTimeEps);
  // The deadline (09:00 - 5 - task 1 - 10 min home) caps it at 08:44 when 08:50 is asked for.
  InstanceSpec spec = testing::worked_example_spec();
  spec.users[D - 1].pickup = 530;
  spec.users[D - 1].window = std::make_pair(520.0, 540.0);
  deviation_schedule(io::build_instance(spec), 0.1, 0.01, std::vector<int>{D}, &t);
  EXPECT_NEAR(t[0], 524, kTimeEps);
}

// The evaluator, the search's route cost and a written plan read back agree.
TEST(Deviation, RouteCostIsTheEvaluatorsAndAWrittenPlanReadsBackTheSame) {
  const Instance inst = testing::worked_example();
  const Objective objective = with_deviation(0.05);
  const Evaluation ev = evaluate(inst, worked_plan(), objective);
  for (const RouteResult& rr : ev.routes) {
    const RouteFigures timing = route_timing(inst, segment_of(inst, rr.users));
    EXPECT_EQ(route_cost(inst, objective, rr.users, timing), rr.ot);  // bit for bit
  }
  Solution written = worked_plan();
  for (size_t r = 0; r < written.routes.size(); ++r) written.routes[r].pickups = ev.routes[r].schedule.pickups;
  const Evaluation again = evaluate(inst, written, objective);
  EXPECT_EQ(again.objective, ev.objective);
  EXPECT_EQ(again.routes[0].schedule.pickups, ev.routes[0].schedule.pickups);
  // The segment-only figures cannot price deviation: refused, not silently cheaper.
  EXPECT_THROW(route_figures(inst, objective, segment_of(inst, std::vector<int>{A, B})), InternalError);
}

// Properties on random routes: the weighted schedule never costs more than
// the min-waiting one, keeps every rule, and a loose ride limit (the second
// algorithm) gives the same cost as none.
TEST(Deviation, PropertiesOnRandomRoutes) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 6;
    ro.horizon = 45;
    InstanceSpec spec = testing::random_instance_spec(seed, ro);
    const Instance inst = io::build_instance(spec);
    for (UserSpec& u : spec.users) u.max_ride = 1e4;
    const Instance loose = io::build_instance(spec);
    Rng rng(seed);
    for (int trial = 0; trial < 30; ++trial) {
      std::vector<int> order{1, 2, 3, 4, 5, 6};
      rng.shuffle(order);
      order.resize(static_cast<size_t>(rng.uniform_int(1, 4)));
      if (!route_timing(inst, segment_of(inst, order)).timing_feasible) continue;
      const double w_stay = 0.1, w_dev = 0.02 + 0.1 * rng.uniform_int(0, 5);
      std::vector<double> t, t_loose;
      const DeviationChoice d = deviation_schedule(inst, w_stay, w_dev, order, &t);
      const DeviationChoice dl = deviation_schedule(loose, w_stay, w_dev, order, &t_loose);
      const RouteSchedule mw = min_wait_schedule(inst, order);
      const double cost = w_stay * d.waiting + w_dev * d.deviation;
      EXPECT_LE(cost, w_stay * mw.waiting + w_dev * mw.deviation + 1e-9);
      EXPECT_NEAR(cost, w_stay * dl.waiting + w_dev * dl.deviation, 1e-9) << "seed " << seed;
      Solution one;
      one.routes = {{kNoVehicle, order}};
      one.routes[0].pickups = t;  // held as given times: every rule checked on them
      const Evaluation ev = evaluate(inst, one, Objective({0.9, w_stay, 1, 1, w_dev}));
      for (const Violation& v : ev.violations)
        EXPECT_TRUE(v.kind == ViolationKind::VehicleNumber || v.kind == ViolationKind::Uncovered ||
                    v.kind == ViolationKind::Incompatible)
            << v.detail;
      ++checked;
    }
  }
  EXPECT_GE(checked, 300);
}

TEST(Deviation, WeightsAreChecked) {
  EXPECT_THROW(Objective({0.9, 0.1, 1, 1, -1}), InputError);
  EXPECT_EQ(parse_weights("deviation=0.5", Weights{}).deviation, 0.5);
  EXPECT_THROW(parse_weights("deviation=x", Weights{}), InputError);
  EXPECT_EQ(format_weights(Weights{}), "travel=0.9,stay=0.1,mean=1,max=1");
  EXPECT_EQ(format_weights(parse_weights("deviation=0.25", Weights{})),
            "travel=0.9,stay=0.1,mean=1,max=1,deviation=0.25");
  InstanceSpec spec = testing::worked_example_spec();
  spec.params.weights.deviation = -0.1;
  try {
    io::build_instance(spec);
    ADD_FAILURE() << "a negative w_dev was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "params.w_dev");
  }
}

// docs/VRPTW.md's objective parameters through --weights and the day file.
TEST(TotalObjective, WeightsAndParamsRoundTrip) {
  const Weights w = parse_weights("objective=total,vehicle=100,travel=1,stay=0", Weights{});
  EXPECT_EQ(w.aggregate, Aggregate::Total);
  EXPECT_EQ(w.vehicle, 100);
  EXPECT_EQ(parse_weights(format_weights(w), Weights{}), w);
  EXPECT_THROW(parse_weights("objective=sum", Weights{}), InputError);
  EXPECT_THROW(parse_weights("objective=total,objective=total", Weights{}), InputError);
  // With the total, mean and max may both be 0 (they are unused).
  EXPECT_NO_THROW(parse_weights("objective=total,mean=0,max=0", Weights{}));
  const Objective o(w);
  EXPECT_DOUBLE_EQ(o.plan_cost(30, 20, 5), 30);
  EXPECT_DOUBLE_EQ(o.route_cost(10, 4, 0), 110);  // travel, no stay weight, the vehicle
  EXPECT_FALSE(o.is_mean_max());
  const Instance inst = testing::worked_example();
  // SPEC's plan as a total with stay 0.1: 15.8 + 20.0, and a vehicle cost of 100 each.
  const Evaluation ev =
      evaluate(inst, worked_plan(), Objective(parse_weights("objective=total,vehicle=100", Weights{})));
  EXPECT_NEAR(ev.objective, 15.8 + 20.0 + 200, 1e-9);
}

}  // namespace
}  // namespace nctd
