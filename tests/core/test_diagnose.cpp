// Feasibility diagnosis: hand-made instances with one known reason each, the
// worked example (feasible: nothing to report), and a property linking the
// per-user findings to the evaluator's single-user route check.
#include <gtest/gtest.h>

#include <random>

#include "core/diagnose.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using testing::worked_example_spec;

std::vector<std::string> kinds(const std::vector<Diagnosis>& ds) {
  std::vector<std::string> k;
  for (const Diagnosis& d : ds) k.push_back(d.kind);
  return k;
}

bool has_text(const Diagnosis& d, const std::string& text) { return d.message.find(text) != std::string::npos; }

// One user "u" (pickup 08:00, arrive_by 09:00, task 2) and the facility,
// `back` minutes apart; vehicles as given.
InstanceSpec one_user(double back, std::vector<VehicleSpec> vehicles = {{"car", 1, 3}}) {
  InstanceSpec s;
  s.name = "one-user";
  UserSpec u;
  u.id = "u";
  u.pickup = 480;
  u.arrive_by = 540;
  u.task = 2;
  s.users = {u};
  s.vehicles = std::move(vehicles);
  s.travel_minutes = std::vector<std::vector<double>>{{0, back}, {back, 0}};
  return s;
}

TEST(Diagnose, WorkedExampleHasNoFinding) { EXPECT_TRUE(diagnose(testing::worked_example()).empty()); }

TEST(Diagnose, WheelchairUserWithoutWheelchairSeats) {
  InstanceSpec s = worked_example_spec();
  s.vehicles[0].wheelchair_seats = 0;  // b needs one; now nobody has any
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"wheelchair_seats", "fleet_wheelchair_seats"}));
  EXPECT_EQ(ds[0].user, 2);
  EXPECT_TRUE(has_text(ds[0], "user b needs 1 wheelchair seat(s), but no vehicle has more than 0")) << ds[0].message;
  EXPECT_EQ(ds[1].user, 0);
  EXPECT_TRUE(has_text(ds[1], "need 1 wheelchair seats in all, but the fleet has 0")) << ds[1].message;
}

TEST(Diagnose, CompanionNeedsMoreSeatsThanAnyVehicle) {
  InstanceSpec s = worked_example_spec();
  s.users[1].seats = 2;                // b + companion: 2 wheelchair seats; v1 has 1
  s.vehicles[1].wheelchair_seats = 1;  // fleet total 2: enough in all, not in one vehicle
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"wheelchair_seats"}));
  EXPECT_EQ(ds[0].user, 2);
  EXPECT_TRUE(has_text(ds[0], "needs 2 wheelchair seat(s), but no vehicle has more than 1")) << ds[0].message;
}

TEST(Diagnose, WalkingUserNeedsMoreNormalSeats) {
  InstanceSpec s = worked_example_spec();
  s.users[3].seats = 4;  // d + 3 companions; the largest vehicle has 3 normal seats
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"normal_seats"}));
  EXPECT_EQ(ds[0].user, 4);
  EXPECT_TRUE(has_text(ds[0], "needs 4 normal seat(s), but no vehicle has more than 3")) << ds[0].message;
}

TEST(Diagnose, FleetShortOfWheelchairSeats) {
  InstanceSpec s = worked_example_spec();
  s.users[0].wheelchair = s.users[2].wheelchair = true;  // a, b, c in wheelchairs
  s.vehicles[1].wheelchair_seats = 1;                    // 2 in the fleet
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"fleet_wheelchair_seats"}));
  EXPECT_TRUE(has_text(ds[0], "need 3 wheelchair seats in all, but the fleet has 2")) << ds[0].message;
}

TEST(Diagnose, FleetShortOfNormalSeats) {
  InstanceSpec s = worked_example_spec();
  s.vehicles = {{"v1", 1, 1}, {"v2", 0, 1}};  // a, c, d walk: 3 normal seats needed, 2 available
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"fleet_normal_seats"}));
  EXPECT_TRUE(has_text(ds[0], "need 3 normal seats in all, but the fleet has 2")) << ds[0].message;
}

TEST(Diagnose, HomeTooFar) {
  // Picked up at 07:50 (08:00 - alpha), task 2, 66 min back: 08:58 > 08:55.
  const auto ds = diagnose(io::build_instance(one_user(66)));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"too_far"}));
  EXPECT_EQ(ds[0].user, 1);
  EXPECT_TRUE(has_text(ds[0], "07:50")) << ds[0].message;
  EXPECT_TRUE(has_text(ds[0], "task 2 min and 66 min back reach the facility at 08:58, after 08:55")) << ds[0].message;
  EXPECT_TRUE(has_text(ds[0], "arrive_by 09:00 - beta 5")) << ds[0].message;
}

TEST(Diagnose, HomeJustReachableIsNotReported) {
  EXPECT_TRUE(diagnose(io::build_instance(one_user(63))).empty());  // back at 08:55 exactly
  const auto ds = diagnose(io::build_instance(one_user(63.5)));     // half a minute late
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"too_far"}));
  EXPECT_TRUE(has_text(ds[0], "08:55:30, after 08:55")) << ds[0].message;  // seconds shown, never two equal clocks
}

TEST(Diagnose, TooFarUsesTheWindowOpening) {
  InstanceSpec s = one_user(40);
  s.users[0].pickup.reset();
  s.users[0].window = {{500, 520}};  // opens 08:20: 08:20 + 2 + 40 = 09:02 > 08:55
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"too_far"}));
  EXPECT_TRUE(has_text(ds[0], "window opening 08:20")) << ds[0].message;
  EXPECT_TRUE(has_text(ds[0], "09:02")) << ds[0].message;
}

TEST(Diagnose, SeveralFindingsAtOnce) {
  InstanceSpec s = one_user(70, {{"car", 0, 3}});
  s.users[0].wheelchair = true;
  const auto ds = diagnose(io::build_instance(s));
  EXPECT_EQ(kinds(ds), (std::vector<std::string>{"wheelchair_seats", "fleet_wheelchair_seats", "too_far"}));
}

// A user has a per-user finding exactly when no vehicle can serve them alone,
// as the evaluator judges a one-user route.
// An explicit matrix may break the triangle inequality: riding home via j is
// faster than the direct leg, so i is servable (found by review).
TEST(Diagnose, TooFarAllowsFasterPathsViaOtherHomes) {
  InstanceSpec s;
  s.name = "triangle";
  UserSpec i, j;
  i.id = "i";
  i.pickup = 480;
  i.arrive_by = 520;  // deadline 08:35; direct home 60 min, via j 1 + 1 min
  j.id = "j";
  j.pickup = 480;
  j.arrive_by = 580;
  s.users = {i, j};
  s.vehicles = {{"car", 0, 3}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 1, 1}, {60, 0, 1}, {1, 1, 0}};
  EXPECT_TRUE(diagnose(io::build_instance(s)).empty());
  // Via j costs its task too: with task_j = 40, i -> j -> 0 returns 07:50 + 1 + 40 + 1 = 08:32, still on time;
  // with task_j = 50 it is 08:42, too late both ways.
  s.users[1].task = 40;
  EXPECT_TRUE(diagnose(io::build_instance(s)).empty());
  s.users[1].task = 50;
  const auto ds = diagnose(io::build_instance(s));
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].kind, "too_far");
  EXPECT_TRUE(has_text(ds[0], "52 min back")) << ds[0].message;
}

TEST(Diagnose, UserFindingsMatchSingleUserRoutes) {
  int flagged = 0, clear = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.side_km = 40;  // far homes, so that "too_far" happens
    opt.max_wheelchair_seats = 1;
    opt.max_normal_seats = 2;
    InstanceSpec s = testing::random_instance_spec(seed, opt);
    std::mt19937_64 rng(seed);
    for (UserSpec& u : s.users) u.seats = std::uniform_int_distribution<int>(1, 2)(rng);
    const Instance inst = io::build_instance(s);
    std::vector<bool> found(inst.num_nodes(), false);
    for (const Diagnosis& d : diagnose(inst)) found[d.user] = true;
    for (int i = 1; i <= inst.num_users(); ++i) {
      bool servable = false;
      const int alone[] = {i};
      for (int k = 0; k < inst.num_vehicles(); ++k) servable = servable || route_feasible(inst, k, alone);
      EXPECT_EQ(found[i], !servable) << "seed " << seed << " user " << inst.user_id(i);
      (found[i] ? flagged : clear)++;
    }
  }
  EXPECT_GT(flagged, 20);  // both sides exercised
  EXPECT_GT(clear, 20);
}

}  // namespace
}  // namespace nctd
