// The table of route rules (core/route_check.h): its order, the lookup by
// kind, a hand case on the SPEC §3 worked example, and on random routes the
// order of the violations and the early stop without a listener.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/evaluator.h"
#include "core/rng.h"
#include "core/route_check.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

constexpr int A = 1, B = 2, C = 3, D = 4;

size_t table_index(ViolationKind kind) {
  const auto rules = route_rules();
  for (size_t i = 0; i < rules.size(); ++i)
    if (rules[i].kind == kind) return i;
  return rules.size();
}

TEST(RouteCheck, TableOrderAndLookup) {
  std::vector<ViolationKind> kinds;
  for (const RouteRule& rule : route_rules()) kinds.push_back(rule.kind);
  EXPECT_EQ(kinds, (std::vector<ViolationKind>{
                       ViolationKind::GivenTime, ViolationKind::Window, ViolationKind::Arrival, ViolationKind::MaxRide,
                       ViolationKind::FixedVehicle, ViolationKind::Shift, ViolationKind::Visiting,
                       ViolationKind::CapacityWheelchair, ViolationKind::CapacityNormal, ViolationKind::Incompatible}));
  ASSERT_NE(route_rule(ViolationKind::Visiting), nullptr);
  EXPECT_EQ(route_rule(ViolationKind::Visiting)->kind, ViolationKind::Visiting);
  EXPECT_NE(route_rule(ViolationKind::Window)->dropoff_detail, nullptr);        // times: told in drop-off words
  EXPECT_EQ(route_rule(ViolationKind::Incompatible)->dropoff_detail, nullptr);  // no times: the same words
  // Plan-level kinds are no route rule.
  EXPECT_EQ(route_rule(ViolationKind::Uncovered), nullptr);
  EXPECT_EQ(route_rule(ViolationKind::Duplicate), nullptr);
  EXPECT_EQ(route_rule(ViolationKind::VehicleNumber), nullptr);
}

// The names plans and messages carry (docs/PROBLEM.md lists them): route
// kinds from their table entry, plan-level kinds from to_string itself.
TEST(RouteCheck, EveryKindKeepsItsName) {
  const std::vector<std::pair<ViolationKind, std::string>> names = {
      {ViolationKind::Window, "window"},
      {ViolationKind::Arrival, "arrival"},
      {ViolationKind::Visiting, "visiting"},
      {ViolationKind::CapacityWheelchair, "capacity_wheelchair"},
      {ViolationKind::CapacityNormal, "capacity_normal"},
      {ViolationKind::Incompatible, "incompatible"},
      {ViolationKind::Uncovered, "uncovered"},
      {ViolationKind::Duplicate, "duplicate"},
      {ViolationKind::VehicleNumber, "vehicle_number"},
      {ViolationKind::GivenTime, "given_time"},
      {ViolationKind::MaxRide, "max_ride"},
      {ViolationKind::FixedVehicle, "fixed_vehicle"},
      {ViolationKind::Shift, "shift"},
  };
  for (const auto& [kind, name] : names) EXPECT_EQ(to_string(kind), name);
  EXPECT_EQ(route_rules().size() + 3, names.size());  // every route kind has its entry
}

// a b c d on v3 (0 wheelchair and 2 normal seats), c and d incompatible:
// b needs the wheelchair seat v3 lacks, a c d three normal seats for two,
// and c-d is one pair; seats before pairs, as in the table.
TEST(RouteCheck, SeatsThenPairsOnTheWorkedExample) {
  InstanceSpec s = testing::worked_example_spec();
  s.incompatible = {{"c", "d"}};
  const Instance inst = io::build_instance(s);
  const std::vector<int> users = {A, B, C, D};
  const RouteSchedule schedule = min_wait_schedule(inst, users);
  std::vector<Violation> found;
  EXPECT_FALSE(check_route(inst, 2, users, schedule, false, &found));
  ASSERT_GE(found.size(), 3u);
  const Violation* last3 = &found[found.size() - 3];
  EXPECT_EQ(last3[0].kind, ViolationKind::CapacityWheelchair);
  EXPECT_EQ(last3[0].amount, 1);
  EXPECT_EQ(last3[0].detail, "1 wheelchair seats needed, v3 has 0");
  EXPECT_EQ(last3[1].kind, ViolationKind::CapacityNormal);
  EXPECT_EQ(last3[1].amount, 1);
  EXPECT_EQ(last3[1].detail, "3 normal seats needed, v3 has 2");
  EXPECT_EQ(last3[2].kind, ViolationKind::Incompatible);
  EXPECT_EQ(last3[2].user, D);
  EXPECT_EQ(last3[2].detail, "c and d must not ride together");
  // Without a listener the answer is the same, found at the first violation.
  EXPECT_FALSE(check_route(inst, 2, users, schedule, false, nullptr));
  // Without a vehicle there are no seats to check; the pair stays.
  found.clear();
  check_route(inst, kNoVehicle, users, schedule, false, &found);
  for (const Violation& v : found) EXPECT_NE(v.kind, ViolationKind::CapacityNormal);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found.back().kind, ViolationKind::Incompatible);
}

TEST(RouteCheck, EmptyAndKeptRoutes) {
  const Instance inst = testing::worked_example();
  std::vector<Violation> found;
  EXPECT_TRUE(check_route(inst, 0, {}, RouteSchedule{}, false, &found));
  const std::vector<int> alone = {A};
  EXPECT_TRUE(check_route(inst, 0, alone, min_wait_schedule(inst, alone), false, &found));
  EXPECT_TRUE(found.empty());
}

// On random routes a route's violations come in table order, and the check
// without a listener says feasible exactly when the listened one found none.
TEST(RouteCheckProperty, ViolationsInTableOrder) {
  int broken = 0, kept = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 7;
    opt.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    Rng rng(seed);
    const Solution plan = testing::random_solution(inst, rng);
    for (const Route& r : plan.routes) {
      const RouteSchedule schedule = min_wait_schedule(inst, r.users);
      std::vector<Violation> found;
      const bool ok = check_route(inst, r.vehicle, r.users, schedule, false, &found);
      EXPECT_EQ(ok, found.empty());
      EXPECT_EQ(check_route(inst, r.vehicle, r.users, schedule, false, nullptr), ok);
      for (size_t i = 1; i < found.size(); ++i)
        EXPECT_LE(table_index(found[i - 1].kind), table_index(found[i].kind)) << to_string(found[i].kind);
      (ok ? kept : broken) += 1;
    }
  }
  EXPECT_GT(broken, 0);
  EXPECT_GT(kept, 0);
}

}  // namespace
}  // namespace nctd
