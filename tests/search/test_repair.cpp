// Algorithm 3 (post-processing) on hand cases of the SPEC §3 worked example:
// users a=1, b=2 (wheelchair), c=3, d=4; vehicles v1 (1W,2N), v2 (0W,3N), v3 (0W,2N).
#include <gtest/gtest.h>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/repair.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

constexpr int a = 1, b = 2, c = 3, d = 4;

TEST(Repair, WithinFleetRoutesAreKept) {
  const Instance inst = testing::worked_example();
  const RepairResult r = repair_vehicle_number(inst, {{0, {a, b}}, {1, {c, d}}});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_routes, 0);
  EXPECT_EQ(r.routes, (std::vector<Route>{{0, {a, b}}, {1, {c, d}}}));
}

TEST(Repair, DropsSmallestRouteAndReinsertsAtCheapestTravelIncrease) {
  const Instance inst = testing::worked_example();
  // Four one-user routes, three vehicles: {a} is the first of the smallest and
  // goes. a's travel increases: before b 5+4-8 = 1, after b 4+5-8 = 1 (tie:
  // the earlier position), into c's or d's route at least 7.
  const RepairResult r = repair_vehicle_number(inst, {{0, {a}}, {kNoVehicle, {b}}, {1, {c}}, {2, {d}}});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_routes, 1);
  EXPECT_EQ(r.reinserted_users, 1);
  // b takes the freed wheelchair vehicle v1.
  EXPECT_EQ(r.routes, (std::vector<Route>{{0, {a, b}}, {1, {c}}, {2, {d}}}));
  Solution sol;
  sol.routes = r.routes;
  EXPECT_TRUE(evaluate(inst, sol).feasible);
}

TEST(Repair, MatchingMovesVehiclesToSeatEveryRoute) {
  const Instance inst = testing::worked_example();
  // {a,b} needs v1's wheelchair seat, which {c} names; c moves to v2 and d to v3.
  const RepairResult r = repair_vehicle_number(inst, {{kNoVehicle, {a, b}}, {0, {c}}, {1, {d}}});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_routes, 0);
  EXPECT_EQ(r.routes, (std::vector<Route>{{0, {a, b}}, {1, {c}}, {2, {d}}}));
}

TEST(Repair, FailsWhenARemovedUserFitsNowhere) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.incompatible = {{"b", "a"}, {"b", "c"}, {"b", "d"}};
  const Instance inst = io::build_instance(spec);
  const RepairResult r = repair_vehicle_number(inst, {{0, {b}}, {1, {a}}, {2, {c}}, {kNoVehicle, {d}}});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_user, b);
  EXPECT_EQ(r.reinserted_users, 0);
}

// A route no vehicle can seat is dissolved; its users may open the vehicles
// left free (found by review: they were limited to the kept routes).
TEST(Repair, DissolvedRouteUsersMayOpenFreeVehicles) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.vehicles = {{"n3", 0, 3}, {"w1", 1, 0}};
  const Instance inst = io::build_instance(spec);
  // [a, b]: a walks, b needs a wheelchair seat; neither vehicle seats both.
  const RepairResult r = repair_vehicle_number(inst, {{kNoVehicle, {a, b}}, {0, {c, d}}});
  ASSERT_TRUE(r.ok) << "failed user " << r.failed_user;
  Solution sol;
  sol.routes = r.routes;
  const Evaluation ev = evaluate(inst, sol);
  EXPECT_TRUE(ev.feasible);
}

}  // namespace
}  // namespace nctd
