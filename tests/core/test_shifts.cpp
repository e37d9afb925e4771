// Vehicle shifts (docs/PROBLEM.md): a vehicle leaves the facility no earlier than available_from and is back by
// available_until. Hand cases on the worked example first, then the fast form (the segment fold and
// route_feasible) against the judge on random days.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "core/route_segment.h"
#include "core/tolerance.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "support/test_support.h"

namespace nctd {
namespace {

constexpr int A = 1, B = 2, C = 3, D = 4;

Solution plan(std::vector<Route> routes) {
  Solution s;
  s.routes = std::move(routes);
  return s;
}

// The worked example with v1's shift; v1 serves a then b (pickups 07:54 and 08:00, back 08:11 without a shift).
Evaluation with_v1_shift(std::optional<double> from, std::optional<double> until) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[0].available_from = from;
  s.vehicles[0].available_until = until;
  return evaluate(io::build_instance(s), plan({{0, {A, B}}, {1, {C, D}}}));
}

TEST(Shifts, ALateStartDelaysTheRouteWithinItsWindowsAtTheSameCost) {
  const Evaluation free_day = with_v1_shift(std::nullopt, std::nullopt);
  // v1 may leave at 08:00: a (5 min out) at 08:05, b at 08:05 + 2 + 4 = 08:11, back 08:11 + 3 + 8 = 08:22.
  const Evaluation ev = with_v1_shift(480, std::nullopt);
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  const RouteSchedule& v1 = ev.routes[0].schedule;
  EXPECT_NEAR(v1.depart, 480, kTimeEps);
  EXPECT_NEAR(v1.pickups[0], 485, kTimeEps);
  EXPECT_NEAR(v1.pickups[1], 491, kTimeEps);
  EXPECT_NEAR(v1.return_time, 502, kTimeEps);
  EXPECT_NEAR(v1.waiting, 0, kTimeEps);
  // Travel and stay do not change, so neither does the cost: time at the facility is not the route's.
  EXPECT_NEAR(ev.routes[0].ot, 15.8, 1e-9);
  EXPECT_NEAR(ev.objective, free_day.objective, 1e-9);
}

TEST(Shifts, AShiftThatStartsTooLateIsAShiftViolationAtTheDaysTimes) {
  // From 08:20, a (window 07:50-08:10) could be picked up at 08:25 at the earliest: the route keeps the day's
  // own times (leave 07:49) and the shift is what it breaks, by 31 min.
  const Evaluation ev = with_v1_shift(500, std::nullopt);
  ASSERT_FALSE(ev.feasible);
  ASSERT_EQ(ev.violations.size(), 1u) << ev.violations[1].detail;
  const Violation& v = ev.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Shift);
  EXPECT_EQ(std::string(to_string(v.kind)), "shift");
  EXPECT_EQ(v.vehicle, 0);
  EXPECT_NEAR(v.amount, 500 - 469, kTimeEps);
  EXPECT_NE(v.detail.find("v1 would leave at 07:49"), std::string::npos) << v.detail;
  EXPECT_NE(v.detail.find("before its shift starts at 08:20"), std::string::npos) << v.detail;
  EXPECT_NEAR(ev.routes[0].schedule.pickups[0], 474, kTimeEps);
}

TEST(Shifts, ReturningAfterTheShiftEndsIsAViolationByTheMinutesOver) {
  const Evaluation late = with_v1_shift(std::nullopt, 490);  // back at 08:11, the shift ends 08:10
  ASSERT_EQ(late.violations.size(), 1u);
  EXPECT_EQ(late.violations[0].kind, ViolationKind::Shift);
  EXPECT_NEAR(late.violations[0].amount, 1, kTimeEps);
  EXPECT_NE(late.violations[0].detail.find("returns at 08:11:00, 1 min after its shift ends at 08:10:00"),
            std::string::npos)
      << late.violations[0].detail;
  EXPECT_TRUE(with_v1_shift(std::nullopt, 491).feasible);  // exactly at the end: kept
  EXPECT_TRUE(with_v1_shift(469, 491).feasible);           // the whole route inside [07:49, 08:11]
  // Both ends: leaving at 08:00 brings it back at 08:22.
  EXPECT_FALSE(with_v1_shift(480, 500).feasible);
  EXPECT_TRUE(with_v1_shift(480, 502).feasible);
}

TEST(Shifts, GivenTimesOutsideTheShiftAreShiftViolations) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[0].available_from = 470;
  const Instance inst = io::build_instance(s);
  Solution p = plan({{0, {A, B}}, {1, {C, D}}});
  p.routes[0].pickups = {472, 480};  // leaves at 07:47, 3 min early
  const Evaluation ev = evaluate(inst, p);
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Shift);
  EXPECT_NEAR(ev.violations[0].amount, 3, kTimeEps);
}

TEST(Shifts, AreValidatedNamingTheVehicleField) {
  auto refused = [](std::optional<double> from, std::optional<double> until) {
    InstanceSpec s = testing::worked_example_spec();
    s.vehicles[1].available_from = from;
    s.vehicles[1].available_until = until;
    try {
      io::build_instance(s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(-5, std::nullopt).find("vehicles[1].available_from: must be >= 0"), std::string::npos);
  EXPECT_NE(refused(std::nullopt, NAN).find("vehicles[1].available_until: must be a finite number"), std::string::npos);
  EXPECT_NE(refused(540, 480).find("vehicles[1].available_until: 08:00 is before available_from 09:00"),
            std::string::npos)
      << refused(540, 480);
  EXPECT_EQ(refused(480, 480), "");
}

TEST(Shifts, RoundTripThroughTheInstanceFileAsClockTimes) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[2].available_from = 450;
  s.vehicles[2].available_until = 600.5;
  const nlohmann::json j = io::instance_to_json(s);
  EXPECT_FALSE(j["vehicles"][0].contains("available_from"));
  EXPECT_EQ(io::parse_instance(j).vehicles, s.vehicles);
  nlohmann::json text = j;
  text["vehicles"][2]["available_from"] = "07:30";
  EXPECT_EQ(io::parse_instance(text).vehicles[2].available_from, 450);
  text["vehicles"][2]["shift"] = "07:30";
  try {
    io::parse_instance(text);
    ADD_FAILURE() << "an unknown vehicle key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "vehicles[2]");
  }
}

// The fast form (route_feasible: the segment fold with the vehicle's shift) says a route is feasible exactly when
// the judge finds no violation in it, on random days whose vehicles have random shifts.
TEST(ShiftsProperty, TheFastFormAgreesWithTheJudge) {
  int feasible = 0, shift_broken = 0, checked = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 7;
    ro.vehicles = 3;
    ro.horizon = 60;
    InstanceSpec s = testing::random_instance_spec(seed, ro);
    Rng rng(seed * 7919);
    for (VehicleSpec& v : s.vehicles) {
      if (rng.bernoulli(0.7)) v.available_from = 450 + rng.uniform_int(0, 60);
      if (rng.bernoulli(0.7))
        v.available_until = (v.available_from ? *v.available_from : 450) + rng.uniform_int(20, 120);
    }
    const Instance inst = io::build_instance(s);
    for (int trial = 0; trial < 30; ++trial) {
      std::vector<int> users;
      for (int u = 1; u <= inst.num_users(); ++u)
        if (rng.bernoulli(0.35)) users.push_back(u);
      if (users.empty()) continue;
      rng.shuffle(users);
      const int k = rng.uniform_int(0, inst.num_vehicles() - 1);
      std::vector<Violation> found;
      const Evaluation ev = evaluate(inst, plan({{k, users}}));
      for (const Violation& v : ev.violations)
        if (v.kind != ViolationKind::Uncovered) found.push_back(v);
      ++checked;
      EXPECT_EQ(route_feasible(inst, k, users), found.empty())
          << "seed " << seed << " trial " << trial << (found.empty() ? "" : ": " + found[0].detail);
      feasible += found.empty();
      for (const Violation& v : found) shift_broken += v.kind == ViolationKind::Shift;
    }
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(feasible, 40) << checked;
  EXPECT_GT(shift_broken, 40) << checked;
}

}  // namespace
}  // namespace nctd
