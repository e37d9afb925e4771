// Cheapest feasible insertion: hand cases on the SPEC §3 worked example, then
// properties on random instances.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

// Worked example nodes and vehicles.
constexpr int a = 1, b = 2, c = 3, d = 4;
constexpr int v1 = 0, v2 = 1, v3 = 2;

TEST(InsertCheapest, WheelchairUserOpensTheOnlyWheelchairVehicle) {
  const Instance inst = testing::worked_example();
  std::vector<Route> routes;
  ASSERT_TRUE(insert_cheapest(inst, routes, b));
  EXPECT_EQ(routes, (std::vector<Route>{{v1, {b}}}));
}

TEST(InsertCheapest, WalkingUserOpensTheSmallestVehicleWithoutWheelchairSeats) {
  const Instance inst = testing::worked_example();
  std::vector<Route> routes;
  ASSERT_TRUE(insert_cheapest(inst, routes, a));
  // v1 has a wheelchair seat to spare; v2 (3 seats) and v3 (2 seats) have none: v3 is smallest.
  EXPECT_EQ(routes, (std::vector<Route>{{v3, {a}}}));
}

TEST(InsertCheapest, NewRouteFillsAnEmptyRouteOfTheChosenVehicle) {
  const Instance inst = testing::worked_example();
  std::vector<Route> routes{{v3, {}}};
  ASSERT_TRUE(insert_cheapest(inst, routes, a));
  EXPECT_EQ(routes, (std::vector<Route>{{v3, {a}}}));
}

TEST(InsertCheapest, TakesTheCheapestFeasiblePosition) {
  const Instance inst = testing::worked_example();
  // Into v1 = (a, b): before a costs 6+9-5 = 10, between 9+7-4 = 12, after b
  // 7+6-8 = 5 (c picked 08:10, back 08:18). A new route would cost 6+6 = 12.
  for (bool allow_new : {false, true}) {
    std::vector<Route> routes{{v1, {a, b}}};
    ASSERT_TRUE(insert_cheapest(inst, routes, c, {.allow_new_route = allow_new}));
    EXPECT_EQ(routes, (std::vector<Route>{{v1, {a, b, c}}}));
  }
}

TEST(InsertCheapest, IncompatiblePairIsSplit) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.incompatible = {{"a", "c"}};
  const Instance inst = io::build_instance(spec);
  std::vector<Route> routes{{v1, {a, b}}};
  ASSERT_TRUE(insert_cheapest(inst, routes, c));
  EXPECT_EQ(routes, (std::vector<Route>{{v1, {a, b}}, {v3, {c}}}));
}

TEST(InsertCheapest, FailsAndLeavesRoutesUnchangedWhenNothingFits) {
  const Instance inst = testing::worked_example();
  // b needs a wheelchair seat; v2 has none and no new route is allowed.
  std::vector<Route> routes{{v2, {c}}};
  EXPECT_FALSE(insert_cheapest(inst, routes, b, {.allow_new_route = false}));
  EXPECT_EQ(routes, (std::vector<Route>{{v2, {c}}}));
  // A route without a vehicle is never a target.
  std::vector<Route> orphan{{kNoVehicle, {a}}};
  EXPECT_FALSE(insert_cheapest(inst, orphan, c, {.allow_new_route = false}));
  EXPECT_EQ(orphan, (std::vector<Route>{{kNoVehicle, {a}}}));
}

TEST(InsertCheapest, FailsOnTimeWhenTheVisitingRestrictionForbidsTheOnlyOrder) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.params.gamma = 20;  // a -> d: 40 min apart > 2 + 12 + 20
  const Instance inst = io::build_instance(spec);
  // d before a: d is picked 08:30 at the earliest, a's window closes 08:10.
  std::vector<Route> routes{{v2, {a}}};
  EXPECT_FALSE(insert_cheapest(inst, routes, d, {.allow_new_route = false}));
  EXPECT_EQ(routes, (std::vector<Route>{{v2, {a}}}));
  // With a new route allowed, d goes alone to the smallest free vehicle.
  ASSERT_TRUE(insert_cheapest(inst, routes, d));
  EXPECT_EQ(routes, (std::vector<Route>{{v2, {a}}, {v3, {d}}}));
}

TEST(InsertCheapest, TieGoesToTheEarliestPosition) {
  const Instance inst = testing::worked_example();
  // Every vehicle is taken. a into v1 = (b): before b 5+4-8 = 1, after b
  // 4+5-8 = 1 (both feasible); v2 = (c) costs at least 5+9-6 = 8, v3 = (d)
  // at least 5+12-10 = 7. The tie at 1 goes to the front position.
  std::vector<Route> routes{{v1, {b}}, {v2, {c}}, {v3, {d}}};
  ASSERT_TRUE(insert_cheapest(inst, routes, a));
  EXPECT_EQ(routes, (std::vector<Route>{{v1, {a, b}}, {v2, {c}}, {v3, {d}}}));
}

TEST(ConstructCheapestInsertion, WorkedExampleIsFeasibleAndCoversEveryone) {
  const Instance inst = testing::worked_example();
  const auto sol = construct_cheapest_insertion(inst);
  ASSERT_TRUE(sol.has_value());
  EXPECT_EQ(sol->method, "insertion");
  const Evaluation ev = evaluate(inst, *sol);
  EXPECT_TRUE(ev.feasible);
  EXPECT_GE(ev.ot, 31.9333 - 1e-3);  // never better than the optimum
  const auto wheel = std::find_if(sol->routes.begin(), sol->routes.end(),
                                  [](const Route& r) { return std::ranges::count(r.users, b) == 1; });
  ASSERT_NE(wheel, sol->routes.end());
  EXPECT_EQ(wheel->vehicle, v1);
}

TEST(ConstructCheapestInsertion, ReturnsNulloptWhenNoPlanExists) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.vehicles = {{"v2", 0, 3}};  // b needs a wheelchair seat nobody has
  const Instance inst = io::build_instance(spec);
  EXPECT_FALSE(construct_cheapest_insertion(inst).has_value());
}

// ---- properties on random instances ----

testing::RandomInstanceOptions random_options(uint64_t seed) {
  testing::RandomInstanceOptions opt;
  opt.users = 5 + static_cast<int>(seed % 6);
  opt.vehicles = 3 + static_cast<int>(seed % 2);
  opt.horizon = 60;
  return opt;
}

double total_travel(const Instance& inst, const std::vector<Route>& routes) {
  double sum = 0;
  for (const Route& r : routes) sum += min_wait_schedule(inst, r.users).travel;
  return sum;
}

TEST(ConstructCheapestInsertion, PlansOnRandomInstancesAreFeasibleAndCoverEveryUserOnce) {
  int built = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, random_options(seed)));
    const auto sol = construct_cheapest_insertion(inst);
    if (!sol) continue;
    ++built;
    EXPECT_TRUE(evaluate(inst, *sol).feasible) << "seed " << seed;
    std::vector<int> seen(inst.num_users() + 1, 0), vehicle_used(inst.num_vehicles(), 0);
    for (const Route& r : sol->routes) {
      EXPECT_FALSE(r.users.empty());
      ASSERT_GE(r.vehicle, 0);
      EXPECT_EQ(++vehicle_used[r.vehicle], 1) << "seed " << seed;
      for (int u : r.users) ++seen[u];
    }
    for (int u = 1; u <= inst.num_users(); ++u) EXPECT_EQ(seen[u], 1) << "seed " << seed << " user " << u;
  }
  EXPECT_GT(built, 100);  // the property is exercised, not vacuous
}

// Against brute force: the applied insertion is feasible, and no feasible
// position anywhere is cheaper; when none exists, routes stay as they were.
TEST(InsertCheapest, MatchesBruteForceOnRandomPartialPlans) {
  int inserted = 0, refused = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, random_options(seed)));
    Rng rng(seed);
    Solution partial = testing::random_solution(inst, rng);
    // Keep only feasible routes, then take one user out to re-insert.
    std::erase_if(partial.routes, [&](const Route& r) { return !route_feasible(inst, r.vehicle, r.users); });
    std::vector<Route> routes = partial.routes;
    int user = 0;
    for (Route& r : routes)
      if (!r.users.empty()) {
        user = r.users.back();
        r.users.pop_back();
        break;
      }
    if (user == 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const Route& r : routes) {
      if (r.users.empty()) continue;
      for (size_t p = 0; p <= r.users.size(); ++p) {
        std::vector<int> t = r.users;
        t.insert(t.begin() + static_cast<std::ptrdiff_t>(p), user);
        if (route_feasible(inst, r.vehicle, t))
          best = std::min(best, min_wait_schedule(inst, t).travel - min_wait_schedule(inst, r.users).travel);
      }
    }
    const double before = total_travel(inst, routes);
    std::vector<Route> after = routes;
    const bool ok = insert_cheapest(inst, after, user, {.allow_new_route = false});
    EXPECT_EQ(ok, best < std::numeric_limits<double>::infinity()) << "seed " << seed;
    if (!ok) {
      ++refused;
      EXPECT_EQ(after, routes);
      continue;
    }
    ++inserted;
    for (const Route& r : after) EXPECT_TRUE(route_feasible(inst, r.vehicle, r.users)) << "seed " << seed;
    EXPECT_NEAR(total_travel(inst, after) - before, best, 1e-9) << "seed " << seed;
  }
  EXPECT_GT(inserted, 20);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace nctd
