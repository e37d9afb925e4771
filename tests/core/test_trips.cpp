// Second trips (docs/PROBLEM.md "Multi-trip"): with params.max_trips > 1 a vehicle may make several trips, in
// the order the plan lists its routes, each leaving no earlier than the last one's return plus the turnaround.
// Hand cases on the worked example with v1 alone (docs/PROBLEM.md gives the numbers), then the file forms.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/tolerance.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/solution_json.h"
#include "support/expect_error.h"
#include "support/test_support.h"

namespace nctd {
namespace {

constexpr int A = 1, B = 2, C = 3, D = 4;

// The worked example's users with v1 alone (1 wheelchair seat, 2 normal), two trips, the given turnaround.
InstanceSpec one_vehicle_day(int max_trips, double turnaround) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles.resize(1);
  s.params.max_trips = max_trips;
  s.params.turnaround = turnaround;
  return s;
}

Evaluation evaluate_routes(const InstanceSpec& spec, std::vector<Route> routes) {
  Solution sol;
  sol.routes = std::move(routes);
  return evaluate(io::build_instance(spec), sol);
}

TEST(Trips, ASecondTripLeavesAfterTheFirstReturnPlusTheTurnaround) {
  // Trip 1 a -> b -> c: pickups 07:54, 08:00, 08:10, back 08:18; travel 5 + 4 + 7 + 6 = 22, stay 7, OT 20.5.
  // Trip 2 d: its own earliest departure is 08:20 (d at 08:30), but v1 is ready at 08:18 + 5 = 08:23 only: it
  // leaves then, d at 08:33 (window to 08:50), back 08:44; travel 20, stay 1, OT 18.1.
  const Evaluation ev = evaluate_routes(one_vehicle_day(2, 5), {{0, {A, B, C}}, {0, {D}}});
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  ASSERT_EQ(ev.routes.size(), 2u);
  EXPECT_EQ(ev.routes[0].trip, 1);
  EXPECT_EQ(ev.routes[1].trip, 2);
  const RouteSchedule& first = ev.routes[0].schedule;
  EXPECT_NEAR(first.pickups[0], 474, kTimeEps);
  EXPECT_NEAR(first.pickups[2], 490, kTimeEps);
  EXPECT_NEAR(first.return_time, 498, kTimeEps);
  EXPECT_NEAR(ev.routes[0].ot, 20.5, 1e-9);
  const RouteSchedule& second = ev.routes[1].schedule;
  EXPECT_NEAR(second.depart, 503, kTimeEps);
  EXPECT_NEAR(second.pickups[0], 513, kTimeEps);
  EXPECT_NEAR(second.return_time, 524, kTimeEps);
  EXPECT_NEAR(ev.routes[1].ot, 18.1, 1e-9);
  // OT_k sums the vehicle's trips: mean over the one vehicle 38.6, max 38.6.
  EXPECT_NEAR(ev.mean_ot, 38.6, 1e-9);
  EXPECT_NEAR(ev.max_ot, 38.6, 1e-9);
  EXPECT_NEAR(ev.objective, 77.2, 1e-9);
}

TEST(Trips, ATurnaroundTheWindowsCannotAbsorbIsAViolationAtTheDaysTimes) {
  // Ready at 08:18 + 17 = 08:35: d at 08:45 would be back at 08:56, after 09:00 - beta. The trip keeps its own
  // times (leave 08:20) and breaks the turnaround by 15 min.
  const Evaluation ev = evaluate_routes(one_vehicle_day(2, 17), {{0, {A, B, C}}, {0, {D}}});
  ASSERT_EQ(ev.violations.size(), 1u) << ev.violations[1].detail;
  const Violation& v = ev.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Turnaround);
  EXPECT_EQ(std::string(to_string(v.kind)), "turnaround");
  EXPECT_NEAR(v.amount, 15, kTimeEps);
  EXPECT_NE(v.detail.find("v1's trip 2 would leave at 08:20:00, 15 min before v1 is back from trip 1 (08:18:00) "
                          "plus the turnaround of 17 min"),
            std::string::npos)
      << v.detail;
  EXPECT_NEAR(ev.routes[1].schedule.pickups[0], 510, kTimeEps);
  // 15 min of turnaround: d at 08:43, back 08:54, in time.
  EXPECT_TRUE(evaluate_routes(one_vehicle_day(2, 15), {{0, {A, B, C}}, {0, {D}}}).feasible);
}

TEST(Trips, TheTripsAreInPlanOrder) {
  // d first (back 08:41), then a -> b -> c, which cannot leave after 08:46: its windows close by 08:20.
  const Evaluation ev = evaluate_routes(one_vehicle_day(2, 5), {{0, {D}}, {0, {A, B, C}}});
  ASSERT_FALSE(ev.feasible);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Turnaround);
  EXPECT_EQ(ev.routes[1].trip, 2);
}

TEST(Trips, MoreRoutesThanTripsBreakTheVehicleNumber) {
  const Evaluation one = evaluate_routes(one_vehicle_day(1, 5), {{0, {A, B, C}}, {0, {D}}});
  ASSERT_EQ(one.violations.size(), 1u);
  EXPECT_EQ(one.violations[0].kind, ViolationKind::VehicleNumber);
  EXPECT_NE(one.violations[0].detail.find("given more than one route"), std::string::npos);
  const Evaluation two = evaluate_routes(one_vehicle_day(2, 0), {{0, {A, B}}, {0, {C}}, {0, {D}}});
  ASSERT_FALSE(two.feasible);
  bool named = false;
  for (const Violation& v : two.violations)
    named |= v.kind == ViolationKind::VehicleNumber &&
             v.detail.find("more than 2 routes (params.max_trips)") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Trips, TheMaxIsOverVehiclesEachTheSumOfItsTrips) {
  InstanceSpec s = testing::worked_example_spec();  // v1, v2, v3
  s.params.max_trips = 2;
  // v1: a -> b (15.8) then d alone; v2: c alone. d after v1's 08:11 return: ready 08:16, d at 08:30 (its own
  // earliest), travel 20, stay 1, OT 18.1. c alone: 07:55, travel 12, stay 2, OT 11.
  const Evaluation ev = evaluate_routes(s, {{0, {A, B}}, {1, {C}}, {0, {D}}});
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  EXPECT_NEAR(ev.max_ot, 15.8 + 18.1, 1e-9);
  EXPECT_NEAR(ev.mean_ot, (15.8 + 18.1 + 11.0) / 3, 1e-9);
  EXPECT_NEAR(ev.routes[2].schedule.pickups[0], 510, kTimeEps);
}

TEST(Trips, TheDayFileCarriesTripsOnlyWhenUsedAndRefusesBadOnes) {
  InstanceSpec s = one_vehicle_day(2, 7.5);
  const auto j = io::instance_to_json(s);
  EXPECT_EQ(j["params"]["max_trips"], 2);
  EXPECT_EQ(j["params"]["turnaround"], 7.5);
  EXPECT_EQ(io::parse_instance(j).params, s.params);
  const auto plain = io::instance_to_json(testing::worked_example_spec());
  EXPECT_FALSE(plain["params"].contains("max_trips"));
  EXPECT_FALSE(plain["params"].contains("turnaround"));
  for (int bad : {0, -1, 9}) {
    InstanceSpec b = s;
    b.params.max_trips = bad;
    testing::expect_input_error([&] { validate_spec(b); }, "params.max_trips", "whole number of trips in 1..8");
  }
  InstanceSpec negative = s;
  negative.params.turnaround = -1;
  testing::expect_input_error([&] { validate_spec(negative); }, "params.turnaround", ">= 0");
  InstanceSpec dropoff = testing::dropoff_example_spec();
  dropoff.params.max_trips = 2;
  testing::expect_input_error([&] { validate_spec(dropoff); }, "params.max_trips", "pick-up days only");
}

TEST(Trips, PlanFilesNumberTheTripsAndCheckTheNumbers) {
  const Instance day = io::build_instance(one_vehicle_day(2, 5));
  Solution sol;
  sol.routes = {{0, {A, B, C}}, {0, {D}}};
  const auto j = io::solution_to_json(day, sol, evaluate(day, sol));
  EXPECT_EQ(j["routes"][0]["trip"], 1);
  EXPECT_EQ(j["routes"][1]["trip"], 2);
  const Solution back = io::parse_solution(j, day);  // with the written times, which are the schedule's own
  ASSERT_EQ(back.routes.size(), 2u);
  for (size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(back.routes[r].vehicle, sol.routes[r].vehicle);
    EXPECT_EQ(back.routes[r].users, sol.routes[r].users);
  }
  EXPECT_NEAR(evaluate(day, back).objective, 77.2, 1e-9);  // the delayed trip reads back as computed
  auto swapped = j;
  swapped["routes"][0]["trip"] = 2;
  testing::expect_input_error([&] { io::parse_solution(swapped, day); }, "routes[0].trip",
                              "says 2, but this is trip 1");
}

}  // namespace
}  // namespace nctd
