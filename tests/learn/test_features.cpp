// The policy's inputs (learn/features.h): hand-computed planar and lat/lng
// days, the refusal of matrix-only days, and the decoder's context.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "io/build_instance.h"
#include "learn/features.h"
#include "support/test_support.h"

namespace nctd {
namespace {

UserSpec user_at(std::string id, Point where, double pickup, double arrive_by, double task, bool wheel = false) {
  UserSpec u;
  u.id = std::move(id);
  u.location = where;
  u.pickup = pickup;
  u.arrive_by = arrive_by;
  u.task = task;
  u.wheelchair = wheel;
  return u;
}

// Facility (0, 0); users at (2, 1) and (4, 3) km: extents 4 (x) and 3 (y),
// d_max = 4. Windows 480 +- 10 and 500 +- 10, due 540 and 560: the day runs
// from 470 to 560, a horizon of 90 minutes.
Instance planar_day() {
  InstanceSpec s;
  s.name = "planar";
  s.coords = CoordKind::Planar;
  s.facility = Point{0, 0};
  s.users = {user_at("a", {2, 1}, 480, 540, 3, true), user_at("b", {4, 3}, 500, 560, 5)};
  s.vehicles = {{"v1", 1, 3}};
  s.incompatible = {{"a", "b"}};
  return io::build_instance(s);
}

TEST(Features, PlanarDayByHand) {
  const learn::Features f = learn::node_features(planar_day());
  ASSERT_EQ(f.num_nodes, 3);
  EXPECT_DOUBLE_EQ(f.extent_km, 4.0);
  EXPECT_DOUBLE_EQ(f.day_start, 470.0);
  EXPECT_DOUBLE_EQ(f.horizon, 90.0);
  const float expected[3][6] = {{0, 0, 0, 0, 0, 0},
                                {0.5f, 0.25f, 1, float(10.0 / 90), float(70.0 / 90), float(3.0 / 90)},
                                {1, 0.75f, 0, float(30.0 / 90), 1, float(5.0 / 90)}};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < learn::Features::kPerNode; ++k) EXPECT_FLOAT_EQ(f.at(i, k), expected[i][k]) << i << "," << k;
  const std::vector<float> inc = {0, 0, 0, 0, 0, 1, 0, 1, 0};
  EXPECT_EQ(f.incompatible, inc);
}

// 0.01 degrees east and north of the facility at latitude 36.39: about
// 0.896 km of longitude (111.32 km * cos 36.39) and 1.110 km of latitude.
TEST(Features, LatLngDayUsesGeodesicDistancesFromTheMinimumCorner) {
  InstanceSpec s;
  s.name = "latlng";
  s.coords = CoordKind::LatLng;
  s.facility = Point{36.39, 139.06};
  s.users = {user_at("east", {36.39, 139.07}, 480, 540, 2), user_at("north", {36.40, 139.06}, 490, 540, 2)};
  s.vehicles = {{"v1", 0, 4}};
  const learn::Features f = learn::node_features(io::build_instance(s));
  EXPECT_NEAR(f.extent_km, 1.110, 2e-3);
  EXPECT_NEAR(f.at(1, 0), 0.896 / 1.110, 3e-3);  // east: x
  EXPECT_NEAR(f.at(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(f.at(2, 0), 0.0, 1e-9);
  EXPECT_NEAR(f.at(2, 1), 1.0, 1e-6);  // north: y, the larger extent
  for (float v : f.node) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST(Features, DaysWithoutCoordinatesAreRefused) {
  try {
    learn::node_features(testing::worked_example());  // travel_minutes only
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coordinates"), std::string::npos) << e.what();
  }
}

TEST(Features, DecodeContextFollowsTheState) {
  const Instance inst = planar_day();
  const learn::Features f = learn::node_features(inst);
  learn::DecodeState s(inst);
  learn::DecodeContext c = learn::decode_context(f, s);
  EXPECT_FLOAT_EQ(c.values[0], 0);  // no wheelchair seat taken
  EXPECT_FLOAT_EQ(c.values[2], 0);  // at the day's start
  EXPECT_FLOAT_EQ(c.values[3], 1);  // every vehicle left
  EXPECT_FLOAT_EQ(c.values[4], 0);  // tanh(1 - 2*1 / (1*2))
  s.step(1);                        // a: wheelchair, earliest pickup 470
  c = learn::decode_context(f, s);
  EXPECT_FLOAT_EQ(c.values[0], 1);  // the one wheelchair seat
  EXPECT_FLOAT_EQ(c.values[1], 0);
  EXPECT_FLOAT_EQ(c.values[2], 0);  // picked up at 470, the day's start
  EXPECT_FLOAT_EQ(c.values[4], float(std::tanh(0.5)));
  EXPECT_EQ(s.incompatible_on_board()[2], 1);  // b may not ride with a
  EXPECT_EQ(s.allowed()[2], 0);
}

}  // namespace
}  // namespace nctd
