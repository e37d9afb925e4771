// Re-plans without relabelling (engine/stable_vehicles.h, issue 34): routes
// get back the vehicles their users had, seats and shifts permitting, with
// the score unchanged; and replan's churn rules (--change-cost,
// --max-changes, the call list).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/evaluator.h"
#include "core/rng.h"
#include "engine/replan.h"
#include "engine/solve.h"
#include "engine/stable_vehicles.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

// Where each user was, and when (by the evaluator's schedule).
std::map<std::string, engine::EarlierStop> vehicles_of(const Instance& day, const Solution& plan) {
  std::map<std::string, engine::EarlierStop> out;
  const Evaluation ev = evaluate(day, plan);
  for (const RouteResult& r : ev.routes)
    for (size_t p = 0; p < r.users.size(); ++p)
      out[day.user_id(r.users[p])] = {day.vehicle_id(r.vehicle), r.schedule.pickups[p]};
  return out;
}
constexpr double kCall = 5;

// Six users, four vehicles: V0-V2 seat 1W+3N, V3 seats 0W+4N; u1 uses a wheelchair.
Instance small_day(bool shifts = false) {
  InstanceSpec s;
  s.name = "stable";
  for (int i = 1; i <= 6; ++i) {
    UserSpec u;
    u.id = "u" + std::to_string(i);
    u.location = Point{double(i), 1.0};
    u.pickup = 480 + 5 * i;
    u.arrive_by = 600;
    u.task = 1;
    u.wheelchair = i == 1;
    s.users.push_back(u);
  }
  s.coords = CoordKind::Planar;
  s.facility = Point{0, 0};
  s.vehicles = {{"V0", 1, 3}, {"V1", 1, 3}, {"V2", 1, 3}, {"V3", 0, 4}};
  if (shifts) s.vehicles[2].available_from = 400;
  return io::build_instance(s);
}

TEST(KeepVehicles, GivesRoutesBackTheVehiclesTheirUsersHad) {
  const Instance day = small_day();
  const Objective obj(Objective::weights_of(day.params()));
  Solution before;
  before.routes = {{0, {1, 2}}, {1, {3, 4}}, {3, {5, 6}}};
  ASSERT_TRUE(evaluate(day, before).feasible);
  Solution relabelled;
  relabelled.routes = {{2, {1, 2}}, {3, {3, 4}}, {0, {5, 6}}};  // the same routes, other cars
  const Solution kept = engine::keep_vehicles(day, relabelled, vehicles_of(day, before), obj, kCall);
  EXPECT_EQ(kept.routes[0].vehicle, 0);
  EXPECT_EQ(kept.routes[1].vehicle, 1);
  EXPECT_EQ(kept.routes[2].vehicle, 3);
  EXPECT_NEAR(evaluate(day, kept).objective, evaluate(day, relabelled).objective, 1e-12);
}

TEST(KeepVehicles, MostUsersDecideAndSeatsLocksAndShiftsAreRespected) {
  const Instance day = small_day();
  const Objective obj(Objective::weights_of(day.params()));
  Solution before;
  before.routes = {{3, {2, 3, 4}}, {0, {1, 5, 6}}};
  // u1 (wheelchair) now rides with u2, u3, u6: V3 (no wheelchair seat) cannot take that route, so it goes back to
  // V0 (u1 and u6 were there); the other route (u4 from V3, u5 from V0) then keeps u4 on V3: 3 users keep their
  // vehicle, every other assignment keeps fewer.
  Solution changed;
  changed.routes = {{1, {1, 2, 3, 6}}, {2, {4, 5}}};
  ASSERT_TRUE(evaluate(day, changed).feasible);
  Solution kept = engine::keep_vehicles(day, changed, vehicles_of(day, before), obj, kCall);
  EXPECT_EQ(kept.routes[0].vehicle, 0);
  EXPECT_EQ(kept.routes[1].vehicle, 3);
  // A locked route keeps its vehicle, and no other route may take it: the second route keeps one user on V0 or
  // on V3 (a tie), never on V1.
  changed.routes[0].locked = true;
  kept = engine::keep_vehicles(day, changed, vehicles_of(day, before), obj, kCall);
  EXPECT_EQ(kept.routes[0].vehicle, 1);
  EXPECT_TRUE(kept.routes[1].vehicle == 0 || kept.routes[1].vehicle == 3) << kept.routes[1].vehicle;
  // With shifts, only a vehicle of the same shift: V2 starts at 06:40, the others have none.
  const Instance shifted = small_day(true);
  Solution on_v2;
  on_v2.routes = {{2, {1, 2}}, {3, {3, 4}}};
  Solution was;
  was.routes = {{0, {1, 2}}, {1, {3, 4}}};
  kept = engine::keep_vehicles(shifted, on_v2, vehicles_of(shifted, was),
                               Objective(Objective::weights_of(shifted.params())), kCall);
  EXPECT_EQ(kept.routes[0].vehicle, 2);  // V0 has another shift
  EXPECT_EQ(kept.routes[1].vehicle, 1);
}

TEST(KeepVehiclesProperty, APermutedPlanGetsEveryVehicleBack) {
  int tested = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 10;
    opt.vehicles = 4;
    const Instance day = io::build_instance(testing::random_instance_spec(seed, opt));
    engine::SolveRequest req;
    req.options.set("max-iterations", int64_t{300});
    const engine::SolveReport rep = engine::solve(day, req);
    if (!rep.solution || !rep.evaluation->feasible) continue;
    const Solution& plan = *rep.solution;
    // Permute the vehicles of the routes where seats allow (a random permutation, kept only if feasible).
    Rng rng(seed);
    std::vector<int> perm(static_cast<size_t>(day.num_vehicles()));
    for (int k = 0; k < day.num_vehicles(); ++k) perm[static_cast<size_t>(k)] = k;
    Solution permuted;
    for (int attempt = 0; attempt < 20; ++attempt) {
      rng.shuffle(perm);
      permuted = plan;
      for (Route& r : permuted.routes)
        if (r.vehicle != kNoVehicle) r.vehicle = perm[static_cast<size_t>(r.vehicle)];
      if (evaluate(day, permuted).feasible) break;
      permuted = plan;
    }
    const Solution kept =
        engine::keep_vehicles(day, permuted, vehicles_of(day, plan), Objective(rep.evaluation->weights), kCall);
    for (size_t r = 0; r < plan.routes.size(); ++r)
      if (!plan.routes[r].users.empty()) {
        EXPECT_EQ(kept.routes[r].vehicle, plan.routes[r].vehicle) << "seed " << seed;
      }
    ++tested;
  }
  EXPECT_GE(tested, 20);
}

// A morning re-planned before anyone left: with a huge change cost the routes stay; --max-changes 0 likewise
// unless nobody needs a call; the call list is exactly the moved, added and far-retimed users.
TEST(ReplanChurn, AChangeCostOrACapKeepsTheRoutesAndTheCallListIsExact) {
  int tested = 0;
  for (uint64_t seed = 1; seed <= 30 && tested < 6; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 12;
    opt.vehicles = 5;
    opt.horizon = 120;
    const Instance day = io::build_instance(testing::random_instance_spec(seed, opt));
    engine::SolveRequest quick;
    quick.options.set("max-iterations", int64_t{50});  // a poor plan, so re-optimising gains
    quick.method = "search";
    const engine::SolveReport rep = engine::solve(day, quick);
    if (!rep.solution) continue;
    engine::ReplanRequest req;
    req.now = day.day_start() - 120;
    req.min_gain = 0;
    req.change_cost = 0;
    req.solve.method = "search";
    req.solve.options.set("max-iterations", int64_t{3000});
    const engine::ReplanResult free = engine::replan(day, *rep.solution, req);
    if (!free.reoptimised) continue;  // nothing to gain on this day
    ++tested;
    ASSERT_TRUE(free.reoptimised_calls);
    int calls = 0;
    for (const engine::PlanChange& c : free.changes) {
      const bool far = std::fabs(c.to_time - c.from_time) >= req.call_minutes;
      EXPECT_EQ(c.call, c.kind == "moved" || c.kind == "added" || (c.kind == "retimed" && far)) << c.user;
      calls += c.call;
    }
    EXPECT_EQ(calls, *free.reoptimised_calls);
    req.change_cost = 1e6;
    const engine::ReplanResult costly = engine::replan(day, *rep.solution, req);
    if (*free.reoptimised_calls > 0) {
      EXPECT_FALSE(costly.reoptimised) << "seed " << seed;
      EXPECT_TRUE(costly.changes.empty());
    }
    req.change_cost = 0;
    req.max_changes = 0;
    const engine::ReplanResult capped = engine::replan(day, *rep.solution, req);
    for (const engine::PlanChange& c : capped.changes) EXPECT_FALSE(c.call) << "seed " << seed << " " << c.user;
  }
  EXPECT_GE(tested, 3);
}

}  // namespace
}  // namespace nctd
