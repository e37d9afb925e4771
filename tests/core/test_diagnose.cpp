// Feasibility diagnosis: hand-made instances with one known reason each, the
// worked example (feasible: nothing to report), and a property linking the
// per-user findings to the evaluator's single-user route check.
#include <gtest/gtest.h>

#include <random>

#include "core/diagnose.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "support/exhaustive.h"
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
  // No vehicle seats two of them either: 3 users pairwise apart, 2 vehicles.
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"fleet_normal_seats", "conflict_clique"}));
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

// The day: one car, three users, an incompatible pair: no plan exists, and check says why.
TEST(Diagnose, AnIncompatiblePairOnASingleCarIsACliqueLargerThanTheFleet) {
  InstanceSpec s = worked_example_spec();
  s.users.pop_back();            // a, b, c
  s.vehicles = {{"car", 1, 3}};  // seats for all three
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 8, 6}, {5, 0, 4, 9}, {8, 4, 0, 7}, {6, 9, 7, 0}};
  s.incompatible = {{"a", "c"}};
  const Instance inst = io::build_instance(s);
  const auto ds = diagnose(inst);
  ASSERT_EQ(kinds(ds), (std::vector<std::string>{"conflict_clique"}));
  EXPECT_TRUE(has_text(ds[0], "2 users pairwise cannot share a vehicle (a, c)")) << ds[0].message;
  EXPECT_TRUE(has_text(ds[0], "the fleet has 1")) << ds[0].message;
  const VehicleBound b = vehicle_lower_bound(inst);
  EXPECT_EQ(b.vehicles, 2);
  EXPECT_EQ(b.clique, (std::vector<int>{1, 3}));
  EXPECT_FALSE(testing::solve_exhaustive(inst).best);
}

TEST(Diagnose, WindowsThatNoOrderMeetsAreAConflict) {
  // u1: window 07:50-08:10, due back 08:10 (arrive_by 08:15 - beta 5); u2: window 08:10-08:30.
  // u1 then u2: u2 reached 08:05 at the earliest, picked up 08:10, back 08:15 > 08:10.
  // u2 then u1: u1 reached 08:25 at the earliest, after its window closes at 08:10.
  InstanceSpec s;
  s.name = "two-windows";
  UserSpec u1, u2;
  u1.id = "u1", u1.pickup = 480, u1.arrive_by = 495;
  u2.id = "u2", u2.pickup = 500, u2.arrive_by = 540;
  s.users = {u1, u2};
  s.vehicles = {{"car", 0, 4}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 5}, {5, 0, 15}, {5, 15, 0}};
  const Instance inst = io::build_instance(s);
  ASSERT_EQ(kinds(diagnose(inst)), (std::vector<std::string>{"conflict_clique"}));
  EXPECT_FALSE(testing::solve_exhaustive(inst).best);
  // u1 due back at 08:20 instead: u1 07:50 -> u2 08:10 -> back 08:15 fits.
  s.users[0].arrive_by = 505;
  const Instance relaxed = io::build_instance(s);
  EXPECT_TRUE(diagnose(relaxed).empty());
  EXPECT_EQ(vehicle_lower_bound(relaxed).vehicles, 1);
  EXPECT_TRUE(testing::solve_exhaustive(relaxed).best);
}

TEST(Diagnose, TheSeatBoundTakesTheLargestVehiclesFirst) {
  InstanceSpec s = worked_example_spec();  // 3 normal-seat users (a, c, d), 1 wheelchair user (b)
  s.vehicles = {{"v1", 1, 1}, {"v2", 0, 1}, {"v3", 0, 1}, {"v4", 0, 2}};
  const VehicleBound b = vehicle_lower_bound(io::build_instance(s));
  EXPECT_EQ(b.vehicles, 2);  // v4 (2) + one more (1) cover 3 normal seats
  EXPECT_TRUE(b.reason.find("3 normal seats") != std::string::npos) << b.reason;
}

// Soundness on random days: the bound never exceeds the vehicles of an optimal plan found by enumeration, and a
// clique larger than the fleet only ever appears on days enumeration proves infeasible.
TEST(Diagnose, TheVehicleBoundNeverExceedsAFeasiblePlansVehicles) {
  int cliques = 0, bounded = 0, above_one = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 5;
    opt.vehicles = 2 + static_cast<int>(seed % 2);
    opt.horizon = 150;  // spread windows: time conflicts
    opt.side_km = 20;
    opt.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const VehicleBound b = vehicle_lower_bound(inst);
    const auto ds = diagnose(inst);
    const bool clique =
        std::any_of(ds.begin(), ds.end(), [](const Diagnosis& d) { return d.kind == "conflict_clique"; });
    const testing::ExhaustiveResult best = testing::solve_exhaustive(inst);
    if (clique) {
      ++cliques;
      EXPECT_FALSE(best.best) << "seed " << seed << ": " << b.reason;
    }
    if (best.best) {
      ++bounded;
      above_one += b.vehicles > 1;
      EXPECT_LE(b.vehicles, evaluate(inst, *best.best).vehicles_used) << "seed " << seed << ": " << b.reason;
    }
  }
  EXPECT_GT(cliques, 5);  // both sides exercised
  EXPECT_GT(bounded, 20);
  EXPECT_GT(above_one, 5);
}

}  // namespace
}  // namespace nctd
