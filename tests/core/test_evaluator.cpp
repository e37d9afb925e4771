// Hand-computed evaluator cases (SPEC §2-3), then a property test.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/route_rules.h"
#include "core/tolerance.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using testing::worked_example;
using testing::worked_example_spec;

constexpr int A = 1, B = 2, C = 3, D = 4;

Solution plan(std::vector<Route> routes) {
  Solution s;
  s.routes = std::move(routes);
  return s;
}

const Violation* find(const Evaluation& ev, ViolationKind k) {
  for (const auto& v : ev.violations)
    if (v.kind == k) return &v;
  return nullptr;
}

int count(const Evaluation& ev, ViolationKind k) {
  int n = 0;
  for (const auto& v : ev.violations) n += v.kind == k;
  return n;
}

TEST(Evaluator, WorkedExampleMatchesSpec) {
  Instance inst = worked_example();
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, D}}, {2, {}}}));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  const auto& v1 = ev.routes[0];
  EXPECT_NEAR(v1.schedule.pickups[0], 474, kTimeEps);  // 07:54
  EXPECT_NEAR(v1.schedule.pickups[1], 480, kTimeEps);  // 08:00
  EXPECT_NEAR(v1.schedule.travel, 17, kTimeEps);
  EXPECT_NEAR(v1.schedule.stay, 5, kTimeEps);
  EXPECT_NEAR(v1.schedule.return_time, 491, kTimeEps);  // 08:11
  EXPECT_NEAR(v1.ot, 15.8, 1e-9);
  const auto& v2 = ev.routes[1];
  EXPECT_NEAR(v2.schedule.pickups[0], 495, kTimeEps);  // 08:15
  EXPECT_NEAR(v2.schedule.pickups[1], 510, kTimeEps);  // 08:30
  EXPECT_NEAR(v2.schedule.waiting, 8, kTimeEps);
  EXPECT_NEAR(v2.schedule.stay, 11, kTimeEps);
  EXPECT_NEAR(v2.schedule.travel, 21, kTimeEps);
  EXPECT_NEAR(v2.schedule.return_time, 521, kTimeEps);  // 08:41
  EXPECT_NEAR(v2.ot, 20.0, 1e-9);
  EXPECT_EQ(ev.routes[2].ot, 0);
  EXPECT_NEAR(ev.mean_ot, (15.8 + 20.0) / 3, 1e-9);  // unused vehicle still divides
  EXPECT_NEAR(ev.max_ot, 20.0, 1e-9);
  EXPECT_NEAR(ev.ot, 31.933333333, 1e-6);
  EXPECT_EQ(ev.vehicles_used, 2);
}

TEST(Evaluator, OmittedVehicleCountsAsUnused) {
  Instance inst = worked_example();
  Evaluation ev = evaluate(inst, plan({{1, {C, D}}, {0, {A, B}}}));
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.mean_ot, 35.8 / 3, 1e-9);
}

TEST(Evaluator, WheelchairCapacityViolated) {
  Instance inst = worked_example();
  // b (wheelchair) on v2, which has no wheelchair seat.
  Evaluation ev = evaluate(inst, plan({{0, {A}}, {1, {C, B}}, {2, {D}}}));
  EXPECT_FALSE(ev.feasible);
  ASSERT_EQ(count(ev, ViolationKind::CapacityWheelchair), 1);
  EXPECT_EQ(ev.violations[0].vehicle, 1);
  EXPECT_EQ(ev.violations[0].amount, 1);
}

TEST(Evaluator, NormalCapacityViolated) {
  Instance inst = worked_example();
  // v3 has 2 normal seats: a, c, d need 3.
  Evaluation ev = evaluate(inst, plan({{0, {B}}, {2, {A, C, D}}}));
  EXPECT_EQ(count(ev, ViolationKind::CapacityNormal), 1);
}

TEST(Evaluator, WindowViolatedByLateArrival) {
  InstanceSpec s = worked_example_spec();
  (*s.travel_minutes)[1][2] = (*s.travel_minutes)[2][1] = 30;  // a -> b now 30 min
  Instance inst = io::build_instance(s);
  // a earliest 07:50 + task 2 + 30 = 08:22 > b's latest 08:20.
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, D}}}));
  ASSERT_EQ(count(ev, ViolationKind::Window), 1);
  EXPECT_EQ(ev.violations[0].user, B);
  EXPECT_NEAR(ev.violations[0].amount, 2, kTimeEps);
}

TEST(Evaluator, ArrivalViolated) {
  InstanceSpec s = worked_example_spec();
  s.users[3].pickup = 500;  // d requested 08:20 (window 08:10-08:30)
  // a, b, d on v1: a 07:50 -> b max(08:00, 07:56) = 08:00 -> d max(08:10, 08:09) = 08:10;
  // return 08:10 + 1 + 10 = 08:21. d arrive_by 08:23 -> deadline 08:18: 3 min late.
  s.users[3].arrive_by = 503;
  Instance tight = io::build_instance(s);
  Evaluation ev = evaluate(tight, plan({{0, {A, B, D}}, {1, {C}}}));
  ASSERT_EQ(count(ev, ViolationKind::Arrival), 1);
  const Violation& v = *find(ev, ViolationKind::Arrival);
  EXPECT_NEAR(v.amount, 3, kTimeEps);
  EXPECT_EQ(v.user, D);
  EXPECT_EQ(v.vehicle, 0);
  s.users[3].arrive_by = 506;  // deadline 08:21: exactly on time
  EXPECT_TRUE(evaluate(io::build_instance(s), plan({{0, {A, B, D}}, {1, {C}}})).feasible);
}

TEST(Evaluator, VisitingRestrictionViolated) {
  InstanceSpec s = worked_example_spec();
  s.users[3].pickup = 560;  // d at 09:20: |560-485| = 75 > 2 + 5 + 30
  for (auto& u : s.users) u.arrive_by = 600;
  Instance inst = io::build_instance(s);
  EXPECT_FALSE(inst.arc_allowed(C, D));
  EXPECT_TRUE(inst.arc_allowed(0, D));
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, D}}}));
  ASSERT_EQ(count(ev, ViolationKind::Visiting), 1);
  EXPECT_NEAR(find(ev, ViolationKind::Visiting)->amount, 75 - 37, kTimeEps);
  EXPECT_EQ(ev.violations.size(), 1u);
}

TEST(Evaluator, IncompatiblePairViolated) {
  InstanceSpec s = worked_example_spec();
  s.incompatible = {{"c", "d"}};
  Instance inst = io::build_instance(s);
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, D}}}));
  ASSERT_EQ(count(ev, ViolationKind::Incompatible), 1);
  EXPECT_EQ(ev.violations[0].user, D);
  EXPECT_TRUE(evaluate(inst, plan({{0, {A, B}}, {1, {C}}, {2, {D}}})).feasible);
}

TEST(Evaluator, CoverAndDuplicateAndVehicleNumber) {
  Instance inst = worked_example();
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, A}}}));
  EXPECT_EQ(count(ev, ViolationKind::Duplicate), 1);
  EXPECT_EQ(count(ev, ViolationKind::Uncovered), 1);
  ev = evaluate(inst, plan({{0, {A, B}}, {0, {C}}, {kNoVehicle, {D}}}));
  EXPECT_EQ(count(ev, ViolationKind::VehicleNumber), 2);
  EXPECT_FALSE(ev.feasible);
}

TEST(Evaluator, EmptyRoutesAreUnusedVehiclesAndNeverClash) {
  Instance inst = worked_example();
  Evaluation ev = evaluate(inst, plan({{0, {A, B}}, {1, {C, D}}, {2, {}}, {2, {}}, {0, {}}}));
  EXPECT_TRUE(ev.feasible);
  EXPECT_EQ(ev.vehicles_used, 2);
  EXPECT_NEAR(ev.ot, 31.933333333, 1e-6);
}

TEST(Evaluator, ForcedWaitingScheduleByHand) {
  // Three users on one route, windows force a wait before the last one.
  InstanceSpec s;
  s.name = "wait";
  s.travel_minutes = std::vector<std::vector<double>>{{0, 3, 4, 5}, {3, 0, 2, 6}, {4, 2, 0, 3}, {5, 6, 3, 0}};
  auto user = [](std::string id, double pickup, double task) {
    UserSpec u;
    u.id = std::move(id);
    u.pickup = pickup;
    u.arrive_by = 600;
    u.task = task;
    return u;
  };
  // p: window [470,490], q: [475,495], r: [510,530].
  s.users = {user("p", 480, 1), user("q", 485, 2), user("r", 520, 1)};
  s.vehicles = {{"v", 0, 3}};
  Instance inst = io::build_instance(s);
  Evaluation ev = evaluate(inst, plan({{0, {1, 2, 3}}}));
  ASSERT_TRUE(ev.feasible);
  // Forward: p 470, q max(475, 470+1+2)=475, r max(510, 475+2+3)=510.
  // Backward from r=510: q = min(495, 510-2-3)=495 ... = 495; p = min(490, 495-1-2) = 490.
  const auto& sc = ev.routes[0].schedule;
  EXPECT_NEAR(sc.pickups[0], 490, kTimeEps);
  EXPECT_NEAR(sc.pickups[1], 495, kTimeEps);
  EXPECT_NEAR(sc.pickups[2], 510, kTimeEps);
  // Waiting: before q 495-(490+1+2)=2, before r 510-(495+2+3)=10 -> 12.
  EXPECT_NEAR(sc.waiting, 12, kTimeEps);
  EXPECT_NEAR(sc.stay, 12 + 1 + 2 + 1, kTimeEps);
  EXPECT_NEAR(sc.travel, 3 + 2 + 3 + 5, kTimeEps);
  EXPECT_NEAR(sc.return_time, 510 + 1 + 5, kTimeEps);
  EXPECT_NEAR(ev.routes[0].ot, 0.9 * 13 + 0.1 * 16, 1e-9);
  EXPECT_NEAR(ev.mean_ot, ev.routes[0].ot, 1e-9);
  EXPECT_NEAR(ev.ot, 2 * ev.routes[0].ot, 1e-9);
}

// Property: whatever the evaluator calls satisfied holds for the reported pickups.
TEST(EvaluatorProperty, ReportedPickupsSatisfyWhatIsClaimed) {
  Rng rng(7);
  int feasible_routes = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 3 + seed % 8;
    opt.vehicles = 1 + seed % 4;
    Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    Solution sol = testing::random_solution(inst, rng);
    Evaluation ev = evaluate(inst, sol);
    for (size_t r = 0; r < ev.routes.size(); ++r) {
      const auto& rr = ev.routes[r];
      if (rr.users.empty()) continue;
      auto violated = [&](ViolationKind k) {
        for (const auto& v : ev.violations)
          if (v.kind == k && v.vehicle == rr.vehicle) return true;
        return false;
      };
      const auto& t = rr.schedule.pickups;
      const Params& p = inst.params();
      double travel = inst.travel(0, rr.users[0]), stay = 0, min_tg = 1e18;
      for (size_t i = 0; i < rr.users.size(); ++i) {
        const int u = rr.users[i];
        min_tg = std::min(min_tg, inst.arrive_by(u));
        if (!violated(ViolationKind::Window)) {
          EXPECT_GE(t[i], inst.earliest(u) - kTimeEps);
          EXPECT_LE(t[i], inst.latest(u) + kTimeEps);
        }
        if (i > 0) {
          const int prev = rr.users[i - 1];
          const double ready = t[i - 1] + inst.task(prev) + inst.travel(prev, u);
          EXPECT_GE(t[i], ready - kTimeEps);  // sequence always holds
          stay += t[i] - ready;
          travel += inst.travel(prev, u);
          if (!violated(ViolationKind::Visiting)) {
            EXPECT_LE(std::fabs(inst.requested(u) - inst.requested(prev)),
                      inst.task(prev) + inst.travel(prev, u) + p.gamma + kTimeEps);
          }
        }
        stay += inst.task(u);
      }
      travel += inst.travel(rr.users.back(), 0);
      const double ret = t.back() + inst.task(rr.users.back()) + inst.travel(rr.users.back(), 0);
      EXPECT_NEAR(travel, rr.schedule.travel, 1e-9);
      // The figures come from the segment fold; where every window can be met
      // the reported pickups add up to them exactly. (A late route's pickups
      // are the forward pass's, its figures the segment's, see evaluator.h.)
      if (!violated(ViolationKind::Window)) {
        EXPECT_NEAR(ret, rr.schedule.return_time, 1e-9);
        EXPECT_NEAR(stay, rr.schedule.stay, 1e-6);
        EXPECT_NEAR(rr.ot, p.weights.travel * travel + p.weights.stay * stay, 1e-9);
      }
      if (!violated(ViolationKind::Arrival)) {
        EXPECT_LE(ret, min_tg - p.beta + kTimeEps);
      }
      if (!violated(ViolationKind::CapacityWheelchair) && !violated(ViolationKind::CapacityNormal)) {
        int w = 0, n = 0;
        for (int u : rr.users) (inst.wheelchair(u) ? w : n) += inst.seats(u);
        EXPECT_LE(w, inst.wheelchair_seats(rr.vehicle));
        EXPECT_LE(n, inst.normal_seats(rr.vehicle));
      }
      if (!violated(ViolationKind::Incompatible)) {
        for (int a : rr.users)
          for (int b : rr.users) EXPECT_FALSE(inst.incompatible(a, b));
      }
      // route_feasible (the segment fold) and the evaluator's per-rule checks
      // agree on every route.
      bool any_route_violation = false;
      for (const auto& v : ev.violations)
        any_route_violation |= v.vehicle == rr.vehicle && v.kind != ViolationKind::Uncovered &&
                               v.kind != ViolationKind::Duplicate && v.kind != ViolationKind::VehicleNumber;
      EXPECT_EQ(route_feasible(inst, rr.vehicle, rr.users), !any_route_violation) << "seed " << seed;
      if (route_feasible(inst, rr.vehicle, rr.users)) ++feasible_routes;
    }
  }
  EXPECT_GT(feasible_routes, 50);  // the property was exercised on feasible routes too
}

// Min-waiting: no other feasible schedule of the same sequence waits less.
TEST(EvaluatorProperty, ScheduleWaitingIsMinimalByGridSearch) {
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 3;
    opt.vehicles = 1;
    opt.horizon = 30;
    Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    std::vector<int> seq{1, 2, 3};
    RouteSchedule s = min_wait_schedule(inst, seq);
    if (s.window_excess > kTimeEps) continue;
    // Try every integer-minute start for the first pickup and go greedy.
    for (double t0 = inst.earliest(1); t0 <= inst.latest(1) + kTimeEps; t0 += 0.5) {
      double t = t0, wait = 0;
      bool ok = true;
      for (int p = 1; p < 3; ++p) {
        double ready = t + inst.task(seq[p - 1]) + inst.travel(seq[p - 1], seq[p]);
        double nt = std::max(ready, inst.earliest(seq[p]));
        if (nt > inst.latest(seq[p]) + kTimeEps) ok = false;
        wait += nt - ready;
        t = nt;
      }
      if (ok) {
        EXPECT_GE(wait, s.waiting - 1e-9) << "seed " << seed;
      }
    }
  }
}

// Seats at the documented limit: sums are 64-bit, so many large companions
// can never wrap around and "fit" (issue 8's overflow, at the largest legal
// counts).
TEST(Evaluator, SeatSumsAtTheLimitDoNotWrap) {
  InstanceSpec s = testing::worked_example_spec();
  for (UserSpec& u : s.users) {
    u.seats = kMaxSeats;
    u.wheelchair = false;
  }
  s.vehicles = {{"big", 0, kMaxSeats}};
  const Instance inst = io::build_instance(s);
  Solution plan;
  plan.routes = {{0, {1, 2, 3, 4}}};
  const Evaluation ev = evaluate(inst, plan);
  EXPECT_FALSE(ev.feasible);
  bool capacity = false;
  for (const Violation& v : ev.violations)
    if (v.kind == ViolationKind::CapacityNormal) {
      capacity = true;
      EXPECT_DOUBLE_EQ(v.amount, 3.0 * kMaxSeats);
    }
  EXPECT_TRUE(capacity);
  EXPECT_EQ(seats_of(inst, plan.routes[0].users).normal, 4 * int64_t{kMaxSeats});
}

// Pickup times given with the plan (issue 14: promises) are held fixed, by hand on SPEC §3's worked example.
TEST(GivenPickups, TheMinWaitingTimesGivenBackScoreTheSame) {
  const Instance inst = worked_example();
  const Evaluation computed = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}}}));
  const Evaluation given = evaluate(inst, plan({{0, {1, 2}, {474, 480}}, {1, {3, 4}, {495, 510}}}));
  EXPECT_TRUE(given.feasible);
  EXPECT_NEAR(given.ot, computed.ot, 1e-9);
  EXPECT_NEAR(given.ot, 31.9333333333, 1e-6);
}

TEST(GivenPickups, AnEarlierPromiseMeansWaitingAndAHigherOt) {
  // c promised 08:10 instead of 08:15: at d (given 08:30) the car waits 08:30 - (08:10 + 2 + 5) = 13 min;
  // stay 13 + 2 + 1 = 16, travel 21: OT 0.9 * 21 + 0.1 * 16 = 20.5 (computed: 20.0).
  const Instance inst = worked_example();
  const Evaluation ev = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}, {490, 510}}}));
  EXPECT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.routes[1].schedule.waiting, 13, 1e-9);
  EXPECT_NEAR(ev.routes[1].schedule.stay, 16, 1e-9);
  EXPECT_NEAR(ev.routes[1].ot, 20.5, 1e-9);
  EXPECT_NEAR(ev.routes[1].schedule.return_time, 521, 1e-9);  // 08:30 + 1 + 10
  EXPECT_EQ(ev.routes[1].schedule.pickups, (std::vector<double>{490, 510}));
}

TEST(GivenPickups, TimesThatCannotBeKeptAreViolationsNotCorrected) {
  const Instance inst = worked_example();
  // c at 08:20: after its window (07:55-08:15) closes.
  Evaluation ev = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}, {500, 515}}}));
  ASSERT_FALSE(ev.feasible);
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Window);
  EXPECT_NE(ev.violations[0].detail.find("given pickup 08:20:00 is 5 min after"), std::string::npos)
      << ev.violations[0].detail;
  // d at 08:12: before its window opens (08:30), and c (08:15 + 2 min task) and 5 min of travel reach d at 08:22.
  ev = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}, {495, 492}}}));
  ASSERT_EQ(ev.violations.size(), 2u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::GivenTime);
  EXPECT_NEAR(ev.violations[0].amount, 18, 1e-9);  // 08:30 - 08:12
  EXPECT_EQ(ev.violations[1].kind, ViolationKind::GivenTime);
  EXPECT_NEAR(ev.violations[1].amount, 10, 1e-9);  // 08:22 - 08:12
  EXPECT_NE(ev.violations[1].detail.find("cannot be kept"), std::string::npos) << ev.violations[1].detail;
  EXPECT_STREQ(to_string(ViolationKind::GivenTime), "given_time");
  // A late return is an arrival violation as always: a promised 08:50 for d (window 08:30-08:50) returns 09:01.
  ev = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}, {495, 530}}}));
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Arrival);
}

}  // namespace
}  // namespace nctd
