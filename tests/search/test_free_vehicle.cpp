// The search opens a route on the free vehicle that core's one free-vehicle
// rule (pick_free_vehicle, core/route_rules.h) prefers: a hand case where the
// rule and "fewest seats in total" differ, then every user alone on random
// fleets against pick_free_vehicle itself.
#include <gtest/gtest.h>

#include "core/route_rules.h"
#include "io/build_instance.h"
#include "search/search_state.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

TEST(FreeVehicle, WalkingUserKeepsWheelchairSeatsFree) {
  InstanceSpec spec = testing::worked_example_spec();
  // wa has the fewest seats in all but a wheelchair seat; wb none.
  spec.vehicles = {{"wa", 1, 1}, {"wb", 0, 3}, {"wc", 2, 4}};
  const Instance inst = io::build_instance(spec);
  const SegmentModel model(inst);
  SearchState s(model);
  const Move walk = s.best_insertion_anywhere(1, true);  // a: walking
  ASSERT_TRUE(walk.valid);
  EXPECT_EQ(walk.to_a, 1);                                // wb, not wa
  const Move wheel = s.best_insertion_anywhere(2, true);  // b: wheelchair
  ASSERT_TRUE(wheel.valid);
  EXPECT_EQ(wheel.to_a, 0);  // wa: fewest seats among those with a wheelchair seat
}

TEST(FreeVehicle, NewRoutesTakeCoresPreferredVehicle) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 8;
    opt.vehicles = 6;
    opt.wheelchair_share = 0.4;
    opt.max_wheelchair_seats = 3;
    opt.max_normal_seats = 5;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    SearchState s(model);
    // Occupy a few slots, so that some vehicles are not free.
    for (int u = 1; u <= 2; ++u)
      if (const Move m = s.best_insertion_anywhere(u, true); m.valid) s.insert(m);
    for (int u = 3; u <= inst.num_users(); ++u) {
      if (!model.feasible(model.node(u))) continue;
      const Move m = s.best_insertion(u, {}, true);  // no neighbours: a route of its own only
      const int expected = pick_free_vehicle(inst, seats_of(inst, u), [&](int k) { return s.size(k) == 0; });
      ASSERT_EQ(m.valid, expected != kNoVehicle) << "seed " << seed << " user " << u;
      if (m.valid) {
        EXPECT_EQ(m.to_a, expected) << "seed " << seed << " user " << u;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
}

}  // namespace
}  // namespace nctd
