// The decoding state and masks of the learned dispatcher (learn/decode_state.h):
// hand-checked steps on the worked example, then property tests on random
// days: random decoding never builds a route that breaks a route rule, the
// mask is exactly the evaluator's route rule, and feasible plans decode back.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "io/build_instance.h"
#include "learn/decode_state.h"
#include "search/insertion.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using learn::decode_sequence;
using learn::DecodeState;

std::vector<int> allowed_nodes(const DecodeState& s) {
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(s.allowed().size()); ++v)
    if (s.allowed()[v]) out.push_back(v);
  return out;
}

// Worked example: a(480), b(490, wheelchair), c(485), d(520), all due 540
// (deadline 535); v1 1W+2N, v2 0W+3N, v3 0W+2N.
TEST(DecodeState, WorkedExampleStepByStep) {
  const Instance inst = testing::worked_example();
  DecodeState s(inst);
  EXPECT_EQ(allowed_nodes(s), (std::vector<int>{1, 2, 3, 4}));  // each fits v1 alone; no empty route
  EXPECT_EQ(s.vehicle(), 0);
  EXPECT_DOUBLE_EQ(s.vehicle_sufficiency(), 0.0);  // tanh(1 - 4*3 / (3*4))
  EXPECT_DOUBLE_EQ(s.vehicles_left_share(), 1.0);
  EXPECT_DOUBLE_EQ(s.current_time(), inst.day_start());

  s.step(2);  // b: earliest pickup 480
  EXPECT_EQ(allowed_nodes(s), (std::vector<int>{0, 1, 3, 4}));
  EXPECT_DOUBLE_EQ(s.wheelchair_share(), 1.0);
  EXPECT_DOUBLE_EQ(s.normal_share(), 0.0);
  EXPECT_DOUBLE_EQ(s.current_time(), 480.0);
  EXPECT_DOUBLE_EQ(s.deadline(), 535.0);
  EXPECT_DOUBLE_EQ(s.vehicle_sufficiency(), std::tanh(0.25));

  s.step(1);                                  // a: 480 + 3 + 4 = 487, inside [470, 490]
  EXPECT_DOUBLE_EQ(s.current_time(), 487.0);  // the forward pass
  EXPECT_DOUBLE_EQ(s.normal_share(), 0.5);
  // c: 487 + 2 + c(a,c) = 9 -> 498, after its window [475, 495]: masked;
  // d: 487 + 2 + 8 = 497 -> waits to 510; return 521 <= 535.
  EXPECT_EQ(allowed_nodes(s), (std::vector<int>{0, 4}));
  s.step(4);
  EXPECT_EQ(allowed_nodes(s), (std::vector<int>{0}));  // v1's normal seats are full
  s.step(0);
  EXPECT_EQ(s.route_index(), 1);
  EXPECT_EQ(s.vehicle(), 1);
  EXPECT_EQ(allowed_nodes(s), (std::vector<int>{3}));  // c on v2; no empty route
  s.step(3);
  s.step(0);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(allowed_nodes(s), std::vector<int>{});
  const Solution plan = s.plan();
  ASSERT_EQ(plan.routes.size(), 2u);
  EXPECT_EQ(plan.routes[0], (Route{0, {2, 1, 4}}));
  EXPECT_EQ(plan.routes[1], (Route{1, {3}}));
  EXPECT_TRUE(evaluate(inst, plan).feasible);
  EXPECT_EQ(s.sequence(), (std::vector<int>{2, 1, 4, 0, 3, 0}));
  EXPECT_THROW(s.step(0), InternalError);
}

TEST(DecodeState, AVehicleThatFitsNoOneIsSkipped) {
  // One wheelchair user; the first vehicle has no wheelchair seat.
  InstanceSpec spec = testing::worked_example_spec();
  spec.users = {spec.users[1]};  // b only
  spec.travel_minutes = std::vector<std::vector<double>>{{0, 8}, {8, 0}};
  spec.vehicles = {{"plain", 0, 4}, {"lift", 1, 2}};
  const Instance inst = io::build_instance(spec);
  DecodeState s(inst);
  EXPECT_EQ(allowed_nodes(s), std::vector<int>{0});  // only the facility: skip "plain"
  s.step(0);
  EXPECT_EQ(s.vehicle(), 1);
  EXPECT_EQ(allowed_nodes(s), std::vector<int>{1});
  s.step(1);
  s.step(0);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.plan().routes, (std::vector<Route>{{1, {1}}}));
}

TEST(DecodeState, EndsWhenNoVehicleTakesAnyUserLeft) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.users = {spec.users[1]};  // a wheelchair user, and no vehicle with a wheelchair seat
  spec.travel_minutes = std::vector<std::vector<double>>{{0, 8}, {8, 0}};
  spec.vehicles = {{"p1", 0, 4}, {"p2", 0, 4}};
  const Instance inst = io::build_instance(spec);
  DecodeState s(inst);
  s.step(0);
  EXPECT_FALSE(s.finished());
  s.step(0);
  EXPECT_TRUE(s.finished());  // a whole round of the fleet took no one
  EXPECT_TRUE(s.plan().routes.empty());
  EXPECT_FALSE(evaluate(inst, s.plan()).feasible);  // the user is not served
}

TEST(DecodeState, RoutesBeyondTheFleetHaveNoVehicleAndReuseItsSeats) {
  const Instance inst = testing::worked_example();
  // One user per route: four routes for three vehicles.
  const Solution plan = decode_sequence(inst, {1, 0, 3, 0, 4, 0, 2, 0});
  ASSERT_EQ(plan.routes.size(), 4u);
  EXPECT_EQ(plan.routes[2], (Route{2, {4}}));
  EXPECT_EQ(plan.routes[3], (Route{kNoVehicle, {2}}));            // masked with v1 (route 3 mod 3), which has the lift
  EXPECT_THROW(decode_sequence(inst, {1, 0, 2, 0}), InputError);  // b on v2: no wheelchair seat
}

TEST(DecodeState, DecodeSequenceNamesThePositionOfABadNode) {
  const Instance inst = testing::worked_example();
  auto message = [&](const std::vector<int>& seq) {
    try {
      decode_sequence(inst, seq);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({0, 1, 0}).find("sequence[0]"), std::string::npos) << message({0, 1, 0});
  EXPECT_NE(message({1, 1, 0}).find("picked up already"), std::string::npos);
  EXPECT_NE(message({1, 9}).find("sequence[1]: node 9"), std::string::npos);
  EXPECT_NE(message({1, 0, 2}).find("sequence[2]: not allowed here: user b breaks a route rule"), std::string::npos)
      << message({1, 0, 2});  // b on v2, which has no wheelchair seat
  EXPECT_NE(message({2, 1, 4, 0, 3}).find("ends before"), std::string::npos);
  EXPECT_NE(message({2, 1, 4, 0, 3, 0, 0}).find("finished already"), std::string::npos);
  EXPECT_EQ(message({2, 1, 4, 0, 3, 0}), "accepted");
}

// Random days, N = 5..50: decoding by uniformly random choices among the
// allowed nodes. Every route it builds keeps every route rule (on vehicle r
// mod NV), every user is routed at most once, decoding ends, and the mask is
// exactly the evaluator's rule: an unvisited user is allowed if and only if
// the open route plus that user is feasible on the vehicle.
TEST(DecodeState, RandomDecodingNeverBreaksARouteRuleAndTheMaskIsExact) {
  long steps_checked = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 5 + static_cast<int>((seed * 7) % 46);
    ro.vehicles = std::max(2, ro.users / 4);
    ro.incompatible_pairs = ro.users / 5;
    ro.horizon = 60 + 3 * ro.users;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    Rng rng(seed);
    DecodeState s(inst);
    std::vector<int> open;
    const int step_cap = 2 * inst.num_users() + inst.num_vehicles() * (inst.num_users() + 2);
    int steps = 0;
    while (!s.finished()) {
      ASSERT_LT(steps++, step_cap) << inst.name() << ": decoding does not end";
      // The mask against the evaluator's route rule, user by user.
      for (int u = 1; u <= inst.num_users(); ++u) {
        const bool routed = std::find(s.sequence().begin(), s.sequence().end(), u) != s.sequence().end();
        std::vector<int> with = open;
        with.push_back(u);
        const bool feasible = !routed && route_feasible(inst, s.vehicle(), with);
        ASSERT_EQ(s.allowed()[u] != 0, feasible) << inst.name() << " user " << u << " step " << steps;
        ++steps_checked;
      }
      const std::vector<int> choices = allowed_nodes(s);
      ASSERT_FALSE(choices.empty()) << inst.name();
      const int pick = choices[rng.below(choices.size())];
      s.step(pick);
      if (pick == 0) {
        open.clear();
      } else {
        open.push_back(pick);
      }
    }
    const Solution plan = s.plan();
    std::vector<int> seen(inst.num_users() + 1, 0);
    for (size_t r = 0; r < plan.routes.size(); ++r) {
      const Route& route = plan.routes[r];
      for (int u : route.users) ASSERT_EQ(seen[u]++, 0) << inst.name();
      const int masked_with = route.vehicle != kNoVehicle ? route.vehicle : -1;
      if (masked_with >= 0) {
        EXPECT_TRUE(route_feasible(inst, masked_with, route.users)) << inst.name() << " route " << r;
      } else {  // beyond the fleet: feasible on some vehicle of the rotation
        bool any = false;
        for (int k = 0; k < inst.num_vehicles(); ++k) any |= route_feasible(inst, k, route.users);
        EXPECT_TRUE(any) << inst.name() << " route " << r;
      }
    }
    // Within the fleet and complete: the evaluator agrees the plan is feasible.
    bool within = true, complete = true;
    for (const Route& r : plan.routes) within &= r.vehicle != kNoVehicle;
    for (int u = 1; u <= inst.num_users(); ++u) complete &= seen[u] == 1;
    if (within && complete) {
      EXPECT_TRUE(evaluate(inst, plan).feasible) << inst.name();
    }
  }
  RecordProperty("mask_checks", static_cast<int>(steps_checked));
  EXPECT_GT(steps_checked, 10000);
}

// A feasible plan whose routes sit on vehicles 0..R-1 is a valid sequence:
// it decodes step by step into the same routes (what teacher forcing needs).
TEST(DecodeState, FeasiblePlansOnTheFirstVehiclesDecodeBack) {
  int decoded = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 8 + static_cast<int>(seed % 20);
    ro.vehicles = 3 + static_cast<int>(seed % 4);
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    const auto plan = search::construct_cheapest_insertion(inst);
    if (!plan) continue;
    std::vector<Route> routes;
    for (const Route& r : plan->routes)
      if (!r.users.empty()) routes.push_back(r);
    std::sort(routes.begin(), routes.end(), [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
    bool prefix = true;
    for (size_t r = 0; r < routes.size(); ++r) prefix &= routes[r].vehicle == static_cast<int>(r);
    if (!prefix) continue;
    std::vector<int> sequence;
    for (const Route& r : routes) {
      sequence.insert(sequence.end(), r.users.begin(), r.users.end());
      sequence.push_back(0);
    }
    EXPECT_EQ(decode_sequence(inst, sequence).routes, routes) << inst.name();
    ++decoded;
  }
  EXPECT_GE(decoded, 5);
}

}  // namespace
}  // namespace nctd
