// Plans as visiting sequences (learn/sequence.h): routes moved onto vehicles
// 0..R-1 by seats without changing the objective, the sequence written in
// that order, and the inverse with errors that name the position.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "learn/sequence.h"
#include "support/test_support.h"

namespace nctd::learn {
namespace {

// Users a, b, c walk, w uses a wheelchair (nodes 1..4); every trip takes 5
// minutes, so any grouping below is feasible. Vehicles as given.
Instance four_users(std::vector<VehicleSpec> vehicles) {
  InstanceSpec s;
  s.name = "four-users";
  auto user = [](std::string id, double pickup, bool wheel) {
    UserSpec u;
    u.id = std::move(id);
    u.pickup = pickup;
    u.arrive_by = 600;
    u.task = 1;
    u.wheelchair = wheel;
    return u;
  };
  s.users = {user("a", 480, false), user("b", 490, false), user("c", 500, false), user("w", 485, true)};
  s.vehicles = std::move(vehicles);
  std::vector<std::vector<double>> t(5, std::vector<double>(5, 5.0));
  for (int i = 0; i < 5; ++i) t[i][i] = 0;
  s.travel_minutes = t;
  return io::build_instance(s);
}

constexpr int a = 1, b = 2, c = 3, w = 4;

TEST(InVehicleOrder, MovesRoutesOntoTheFirstVehiclesAndKeepsTheObjective) {
  // Worked example: the optimal plan, written on v3 and v1, becomes v1, v2.
  const Instance inst = testing::worked_example();
  Solution plan;
  plan.routes = {{2, {3, 4}}, {0, {1, 2}}};
  const Evaluation before = evaluate(inst, plan);
  ASSERT_TRUE(before.feasible);
  const auto ordered = in_vehicle_order(inst, plan, RouteOrder::PlanVehicles);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {1, 2}}, {1, {3, 4}}}));
  const Evaluation after = evaluate(inst, *ordered);
  EXPECT_TRUE(after.feasible);
  EXPECT_NEAR(after.ot, 31.9333333333, 1e-9);
  EXPECT_NEAR(after.objective, before.objective, 1e-12);
  EXPECT_EQ(plan_to_sequence(*ordered), (std::vector<int>{1, 2, 0, 3, 4, 0}));
}

TEST(InVehicleOrder, LooksAheadSoThatEveryRouteGetsASeatFittingVehicle) {
  // V0 (1W,3N) could take a-b-c, but then V1 (0W) could not take w: so V0
  // takes w and V1 takes a-b-c, although a-b-c comes first in plan order.
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 0, 3}, {"V2", 1, 1}});
  Solution plan;
  plan.routes = {{1, {a, b, c}}, {2, {w}}};
  ASSERT_TRUE(evaluate(inst, plan).feasible);
  const auto ordered = in_vehicle_order(inst, plan, RouteOrder::PlanVehicles);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {w}}, {1, {a, b, c}}}));
  EXPECT_NEAR(evaluate(inst, *ordered).objective, evaluate(inst, plan).objective, 1e-12);
  EXPECT_EQ(plan_to_sequence(*ordered), (std::vector<int>{w, 0, a, b, c, 0}));
}

TEST(InVehicleOrder, PlanVehiclesKeepsTheAssignmentOfAPlanAlreadyOnTheFirstVehicles) {
  // Both vehicles could take either route; the plan's choice stands.
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 1, 3}, {"V2", 1, 1}});
  Solution plan;
  plan.routes = {{1, {w}}, {0, {b, c}}};
  const auto ordered = in_vehicle_order(inst, plan, RouteOrder::PlanVehicles);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {b, c}}, {1, {w}}}));
  // The canonical order puts w (requested 08:05) before b (08:10).
  const auto canonical = in_vehicle_order(inst, plan);
  ASSERT_TRUE(canonical);
  EXPECT_EQ(canonical->routes, (std::vector<Route>{{0, {w}}, {1, {b, c}}}));
}

TEST(InVehicleOrder, FirstPickupRanksRoutesByTheMinuteOfTheirFirstPickup) {
  // Homogeneous fleet, so the rank alone decides. Each single-user route's
  // pickup is its window's opening (SPEC §2: requested - alpha), so the order
  // is a (08:00), w (08:05), b (08:10), c (08:20), whatever vehicles the plan
  // used; ties would go to the smaller first user index.
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 1, 3}, {"V2", 1, 3}, {"V3", 1, 3}});
  Solution plan;
  plan.routes = {{3, {c}}, {0, {b}}, {2, {w}}, {1, {a}}};
  const Evaluation ev = evaluate(inst, plan);
  ASSERT_TRUE(ev.feasible);
  const auto ordered = in_vehicle_order(inst, plan, RouteOrder::FirstPickup);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {a}}, {1, {w}}, {2, {b}}, {3, {c}}}));
  const Evaluation after = evaluate(inst, *ordered);
  for (size_t r = 1; r < after.routes.size(); ++r)
    EXPECT_LE(after.routes[r - 1].schedule.pickups.front(), after.routes[r].schedule.pickups.front());
  EXPECT_NEAR(after.objective, ev.objective, 1e-12);
}

TEST(InVehicleOrder, FirstPickupBreaksTiesByTheFirstUserIndex) {
  // b and c requested at the same minute: b (node 2) before c (node 3).
  InstanceSpec s = four_users({{"V0", 1, 3}, {"V1", 1, 3}, {"V2", 1, 3}}).spec();
  s.users[2].pickup = s.users[1].pickup;
  const Instance inst = io::build_instance(s);
  Solution plan;
  plan.routes = {{0, {c}}, {1, {b}}, {2, {a, w}}};
  const auto ordered = in_vehicle_order(inst, plan);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {a, w}}, {1, {b}}, {2, {c}}}));
}

TEST(RouteOrder, NamesRoundTripAndUnknownNamesAreRefused) {
  for (RouteOrder o : {RouteOrder::FirstPickup, RouteOrder::PlanVehicles})
    EXPECT_EQ(parse_route_order(route_order_name(o)), o);
  EXPECT_FALSE(parse_route_order("vehicle"));
}

TEST(InVehicleOrder, DropsEmptyRoutesAndMovesLaterRoutesUp) {
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 0, 3}, {"V2", 1, 3}});
  Solution plan;
  plan.routes = {{0, {w, a}}, {1, {}}, {2, {b, c}}};
  const auto ordered = in_vehicle_order(inst, plan, RouteOrder::PlanVehicles);
  ASSERT_TRUE(ordered);
  EXPECT_EQ(ordered->routes, (std::vector<Route>{{0, {w, a}}, {1, {b, c}}}));
}

TEST(InVehicleOrder, NoneWhenTheFirstVehiclesCannotSeatTheRoutes) {
  // R = 2 routes must go on V0 and V1, and V0 (0W,1N) fits neither.
  const Instance inst = four_users({{"V0", 0, 1}, {"V1", 1, 1}, {"V2", 0, 3}});
  Solution plan;
  plan.routes = {{1, {w}}, {2, {a, b, c}}};
  ASSERT_TRUE(evaluate(inst, plan).feasible);
  EXPECT_FALSE(in_vehicle_order(inst, plan));
}

TEST(PlanToSequence, RefusesAPlanNotInVehicleOrder) {
  Solution plan;
  plan.routes = {{1, {1}}};
  EXPECT_THROW(plan_to_sequence(plan), InternalError);
}

TEST(SequenceToPlan, IsTheInverseAndGivesExtraRoutesNoVehicle) {
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 0, 3}});
  const std::vector<int> seq{w, 0, a, b, 0, c, 0};
  const Solution plan = sequence_to_plan(inst, seq);
  EXPECT_EQ(plan.routes, (std::vector<Route>{{0, {w}}, {1, {a, b}}, {kNoVehicle, {c}}}));
  const std::vector<int> two_routes{w, a, 0, c, b, 0};
  EXPECT_EQ(plan_to_sequence(sequence_to_plan(inst, two_routes)), two_routes);
}

void expect_error(const Instance& inst, const std::vector<int>& seq, const std::string& path,
                  const std::string& words) {
  try {
    sequence_to_plan(inst, seq);
    ADD_FAILURE() << "accepted a sequence broken at " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SequenceToPlan, ErrorsNameThePosition) {
  const Instance inst = four_users({{"V0", 1, 3}, {"V1", 0, 3}});
  expect_error(inst, {a, b, 5, 0}, "sequence[2]", "must be a user index in 1..4");
  expect_error(inst, {a, -1, 0}, "sequence[1]", "got -1");
  expect_error(inst, {a, b, 0, c, a, 0}, "sequence[4]", "user 1 (\"a\") again (first at sequence[0])");
  expect_error(inst, {0, a, b, c, w, 0}, "sequence[0]", "0 at the start");
  expect_error(inst, {a, b, 0, 0, c, w, 0}, "sequence[3]", "0 right after 0");
  expect_error(inst, {a, b, 0, c, w}, "sequence[4]", "not closed by 0");
  expect_error(inst, {a, b, 0, w, 0}, "sequence", "user 3 (\"c\") never appears");
  expect_error(inst, {}, "sequence", "user 1 (\"a\") never appears");
}

}  // namespace
}  // namespace nctd::learn
