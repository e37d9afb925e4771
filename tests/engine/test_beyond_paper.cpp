// SPEC §8 beyond the paper: drop-off days (docs/DROPOFF.md), ride limits
// (max_ride) and users with a fixed vehicle. Hand-computed cases first, then
// properties on random days against the exhaustive solver, for the
// evaluator, the segment fold, the search and the MILP.
#include <gtest/gtest.h>

#include <cmath>

#include "core/diagnose.h"
#include "core/dropoff.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "core/route_segment.h"
#include "core/tolerance.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/solution_json.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

Solution plan(std::vector<Route> routes) {
  Solution s;
  s.routes = std::move(routes);
  return s;
}

bool has(const Evaluation& ev, ViolationKind k) {
  for (const Violation& v : ev.violations)
    if (v.kind == k) return true;
  return false;
}

using testing::dropoff_example_spec;
constexpr int A = 1, B = 2, C = 3;

TEST(Dropoff, WorkedExampleByHand) {
  const Instance day = io::build_instance(dropoff_example_spec());
  const Evaluation ev = evaluate(day, plan({{0, {A, B}}, {1, {C}}}));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  const RouteSchedule& v1 = ev.routes[0].schedule;
  // The first drop-off as late as the rest allows: min(14:20, 14:50 - 2 - 4) = 14:20; then b at
  // max(14:30, 14:20 + 2 + 4) = 14:30, 4 min of waiting; leave 14:20 - 5 = 14:15 (>= 13:55).
  EXPECT_NEAR(v1.pickups[0], 860, kTimeEps);
  EXPECT_NEAR(v1.pickups[1], 870, kTimeEps);
  EXPECT_NEAR(v1.depart, 855, kTimeEps);
  EXPECT_NEAR(v1.return_time, 870 + 3 + 8, kTimeEps);
  EXPECT_NEAR(v1.travel, 5 + 4 + 8, kTimeEps);
  EXPECT_NEAR(v1.waiting, 4, kTimeEps);
  EXPECT_NEAR(v1.stay, 4 + 2 + 3, kTimeEps);
  EXPECT_NEAR(v1.rides[0], 5, kTimeEps);
  EXPECT_NEAR(v1.rides[1], 15, kTimeEps);
  EXPECT_NEAR(ev.routes[0].ot, 0.9 * 17 + 0.1 * 9, 1e-9);  // 16.2
  const RouteSchedule& v2 = ev.routes[1].schedule;
  EXPECT_NEAR(v2.pickups[0], 855, kTimeEps);  // 14:15, the window's close
  EXPECT_NEAR(v2.depart, 849, kTimeEps);
  EXPECT_NEAR(ev.routes[1].ot, 0.9 * 12 + 0.1 * 2, 1e-9);  // 11.0
  EXPECT_NEAR(ev.mean_ot, (16.2 + 11.0) / 2, 1e-9);
  EXPECT_NEAR(ev.max_ot, 16.2, 1e-9);
  EXPECT_NEAR(ev.ot, 29.8, 1e-9);
}

TEST(Dropoff, BrokenRulesAreToldInDropoffWords) {
  InstanceSpec s = dropoff_example_spec();
  s.users[2].depart_after = 852;  // c may leave at 14:12, but must leave by 14:09 to be home by 14:15
  const Instance day = io::build_instance(s);
  Evaluation ev = evaluate(day, plan({{0, {A, B}}, {1, {C}}}));
  ASSERT_FALSE(ev.feasible);
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Arrival);
  EXPECT_NEAR(ev.violations[0].amount, 3, kTimeEps);
  EXPECT_NE(ev.violations[0].detail.find("depart_after 14:12"), std::string::npos) << ev.violations[0].detail;
  // b before a: b as late as a allows is 14:20 - 3 - 4 = 14:13, before b's window opens at 14:30.
  ev = evaluate(day, plan({{0, {B, A}}, {1, {C}}}));
  ASSERT_TRUE(has(ev, ViolationKind::Window));
  EXPECT_NE(ev.violations[0].detail.find("before its window opens at 14:30"), std::string::npos)
      << ev.violations[0].detail;
  EXPECT_EQ(ev.violations[0].user, B);
}

TEST(Dropoff, CheckTellsAUserWhoCannotBeHomeInTimeInDropoffWords) {
  InstanceSpec s = dropoff_example_spec();
  s.users[2].depart_after = 852;  // 14:12 + 6 min of driving is past c's window close at 14:15
  const std::vector<Diagnosis> found = diagnose(io::build_instance(s));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, "too_far");
  EXPECT_EQ(found[0].user, C);
  EXPECT_NE(found[0].message.find("depart_after 14:12"), std::string::npos) << found[0].message;
  EXPECT_NE(found[0].message.find("window closes at 14:15"), std::string::npos) << found[0].message;
  EXPECT_TRUE(diagnose(io::build_instance(dropoff_example_spec())).empty());
}

TEST(Dropoff, GivenTimesAreHeldAndMappedBothWays) {
  const Instance day = io::build_instance(dropoff_example_spec());
  // Promised: a home at 14:18 (earlier than the computed 14:20), b at 14:30.
  Evaluation ev = evaluate(day, plan({{0, {A, B}, {858, 870}}, {1, {C}}}));
  ASSERT_TRUE(ev.feasible) << ev.violations.front().detail;
  EXPECT_NEAR(ev.routes[0].schedule.pickups[0], 858, kTimeEps);
  EXPECT_NEAR(ev.routes[0].schedule.waiting, 6, kTimeEps);
  EXPECT_NEAR(ev.routes[0].schedule.depart, 853, kTimeEps);
  // A promise past the window's close is a given-time violation.
  ev = evaluate(day, plan({{0, {A, B}, {862, 870}}, {1, {C}}}));
  EXPECT_TRUE(has(ev, ViolationKind::GivenTime));
  const Route r{0, {A, B}, {858, 870}};
  EXPECT_EQ(from_pickup_form(day, to_pickup_form(day, r)), r);
}

TEST(Dropoff, TheFileRoundTripsAndRefusesPickupKeys) {
  const InstanceSpec s = dropoff_example_spec();
  const nlohmann::json j = io::instance_to_json(s);
  EXPECT_EQ(j["direction"], "dropoff");
  EXPECT_TRUE(j["users"][0].contains("dropoff"));
  EXPECT_TRUE(j["users"][0].contains("depart_after"));
  EXPECT_FALSE(j["users"][0].contains("arrive_by"));
  EXPECT_EQ(io::parse_instance(j), s);
  nlohmann::json bad = j;
  bad["users"][1]["arrive_by"] = "15:00";
  try {
    io::parse_instance(bad);
    FAIL() << "arrive_by accepted on a drop-off day";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("users[1]: unknown key \"arrive_by\""), std::string::npos) << e.what();
  }
  InstanceSpec late = s;
  late.users[0].depart_after = 900;  // after a's window closes at 14:20
  EXPECT_THROW(validate_spec(late), InputError);
  const Instance day = io::build_instance(s);
  const Solution sol = plan({{0, {A, B}}, {1, {C}}});
  const nlohmann::json written = io::solution_to_json(day, sol, evaluate(day, sol));
  EXPECT_TRUE(written["routes"][0].contains("dropoffs"));
  EXPECT_FALSE(written["routes"][0].contains("pickups"));
  EXPECT_EQ(io::parse_solution(written, day).routes[0].pickups.size(), 2u);
}

TEST(Dropoff, ALateReadyTimeOrARequestOutsideTheWindowStillBuilds) {
  // alpha 30: a's window is [13:40, 14:40]; ready at 14:20, which is past TS + task + beta, home by 14:25.
  InstanceSpec s = dropoff_example_spec();
  s.params.alpha = 30;
  s.users[0].depart_after = 860;
  const Instance late = io::build_instance(s);
  EXPECT_TRUE(route_feasible(late, 0, std::vector<int>{A}));
  // A requested drop-off far past an explicit window: the mirror keeps every time >= 0.
  s = dropoff_example_spec();
  s.users[1].window = std::make_pair(870.0, 890.0);
  s.users[1].pickup = 1400;
  EXPECT_NO_THROW(io::build_instance(s));
}

TEST(Dropoff, CodeThatReadsPickupRulesRefusesADropoffDay) {
  const Instance day = io::build_instance(dropoff_example_spec());
  const std::vector<int> users{A, B};
  EXPECT_THROW(segment_of(day, users), InternalError);
  EXPECT_NO_THROW(segment_of(day.pickup_form(), users));
}

// A random drop-off day: the random pick-up day's times read as drop-off
// times, each user ready at the facility 5-60 min before its window opens.
InstanceSpec random_dropoff_spec(uint64_t seed, int users, int vehicles) {
  testing::RandomInstanceOptions opt;
  opt.users = users;
  opt.vehicles = vehicles;
  InstanceSpec s = testing::random_instance_spec(seed, opt);
  s.direction = Direction::Dropoff;
  Rng rng(seed * 7919);
  for (UserSpec& u : s.users) {
    u.depart_after = *u.pickup - s.params.alpha - rng.uniform_int(5, 60);
    u.arrive_by = 0;
  }
  return s;
}

// Every rule of the drop-off semantics checked on the natural schedule, not through the mirror.
void expect_natural_rules(const Instance& day, const Evaluation& ev) {
  for (const RouteResult& rr : ev.routes) {
    if (rr.users.empty()) continue;
    const RouteSchedule& s = rr.schedule;
    double latest_ready = 0, travel = day.travel(0, rr.users[0]), stay = 0;
    for (size_t p = 0; p < rr.users.size(); ++p) {
      const int u = rr.users[p];
      latest_ready = std::max(latest_ready, day.depart_after(u));
      EXPECT_GE(s.pickups[p], day.earliest(u) - kTimeEps);
      EXPECT_LE(s.pickups[p], day.latest(u) + kTimeEps);
      stay += day.task(u);
      if (p == 0) continue;
      const int prev = rr.users[p - 1];
      const double reach = s.pickups[p - 1] + day.task(prev) + day.travel(prev, u);
      EXPECT_GE(s.pickups[p], reach - kTimeEps);
      stay += s.pickups[p] - reach;  // waiting at the door of u
      travel += day.travel(prev, u);
      // The visiting restriction, mirrored: requested ends of the stops against the later stop's task.
      const double gap = std::fabs((day.requested(u) + day.task(u)) - (day.requested(prev) + day.task(prev)));
      EXPECT_LE(gap, day.task(u) + day.travel(prev, u) + day.params().gamma + kTimeEps);
    }
    travel += day.travel(rr.users.back(), 0);
    EXPECT_GE(s.depart, latest_ready - kTimeEps);
    EXPECT_NEAR(s.depart + day.travel(0, rr.users[0]), s.pickups[0], kTimeEps);  // no waiting before the first
    EXPECT_NEAR(s.return_time, s.pickups.back() + day.task(rr.users.back()) + day.travel(rr.users.back(), 0), 1e-6);
    EXPECT_NEAR(s.travel, travel, 1e-6);
    EXPECT_NEAR(s.stay, stay, 1e-6);
  }
}

// The search (300 iterations) and the MILP on `day`: feasible plans at the exhaustive optimum; each
// evaluation also handed to `check` (e.g. the drop-off rules checked directly).
template <class Check>
void expect_search_and_milp_reach(const Instance& day, const testing::ExhaustiveResult& best, uint64_t seed,
                                  Check check) {
  for (const char* method : {"search", "milp"}) {
    engine::SolveRequest r;
    r.method = method;
    if (std::string(method) == "search") r.options.set("max-iterations", int64_t{300});
    const engine::SolveReport rep = engine::solve(day, r);
    ASSERT_TRUE(rep.solution) << method << " seed " << seed;
    ASSERT_TRUE(rep.evaluation->feasible) << method << " seed " << seed;
    check(*rep.evaluation);
    EXPECT_NEAR(rep.evaluation->objective, best.objective, 1e-6) << method << " seed " << seed;
  }
}
void expect_search_and_milp_reach(const Instance& day, const testing::ExhaustiveResult& best, uint64_t seed) {
  expect_search_and_milp_reach(day, best, seed, [](const Evaluation&) {});
}

TEST(DropoffProperty, SearchAndMilpFindTheExhaustiveOptimumAndKeepEveryRule) {
  int feasible_days = 0;
  for (uint64_t seed = 1; seed <= 40 && feasible_days < 12; ++seed) {
    const Instance day = io::build_instance(random_dropoff_spec(seed, 4 + seed % 2, 2));
    const testing::ExhaustiveResult best = testing::solve_exhaustive(day);
    if (!best.best) continue;
    ++feasible_days;
    expect_natural_rules(day, evaluate(day, *best.best));
    expect_search_and_milp_reach(day, best, seed, [&](const Evaluation& ev) { expect_natural_rules(day, ev); });
  }
  EXPECT_GE(feasible_days, 8);
}

// --- ride limits ---

TEST(MaxRide, HandComputedOnTheWorkedExample) {
  // SPEC §3 example, v2: c 08:15, d 08:30, back 08:41: c rides 26 min, d 11.
  InstanceSpec s = testing::worked_example_spec();
  s.params.max_ride = 26;
  const Solution sol = plan({{0, {1, 2}}, {1, {3, 4}}});
  Evaluation ev = evaluate(io::build_instance(s), sol);
  ASSERT_TRUE(ev.feasible);
  EXPECT_NEAR(ev.routes[1].schedule.rides[0], 26, kTimeEps);
  EXPECT_NEAR(ev.routes[1].schedule.rides[1], 11, kTimeEps);
  s.users[2].max_ride = 25;  // c's own limit, one minute short
  ev = evaluate(io::build_instance(s), sol);
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::MaxRide);
  EXPECT_EQ(ev.violations[0].user, 3);
  EXPECT_NEAR(ev.violations[0].amount, 1, kTimeEps);
  const Instance inst = io::build_instance(s);
  EXPECT_FALSE(route_feasible(inst, 1, std::vector<int>{3, 4}));
  EXPECT_TRUE(route_feasible(inst, 1, std::vector<int>{4}));
}

TEST(MaxRide, CheckNamesAUserWhoseRideAloneIsTooLong) {
  InstanceSpec s = testing::worked_example_spec();
  s.users[3].max_ride = 10;  // d: task 1 + 10 min back is 11 min at the least
  std::vector<Diagnosis> found = diagnose(io::build_instance(s));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, "ride_limit");
  EXPECT_EQ(found[0].user, 4);
  EXPECT_NE(found[0].message.find("takes 11 min, over its max_ride of 10 min"), std::string::npos) << found[0].message;
  InstanceSpec d = dropoff_example_spec();
  d.users[2].max_ride = 5;  // c is 6 min from the facility
  found = diagnose(io::build_instance(d));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, "ride_limit");
  EXPECT_NE(found[0].message.find("at least 6 min, over its max_ride of 5 min"), std::string::npos) << found[0].message;
}

TEST(MaxRideProperty, TheSegmentFoldAgreesWithTheSchedule) {
  Rng rng(11);
  int limited = 0, tested = 0;
  for (uint64_t seed = 1; seed <= 3000; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 2 + seed % 6;
    opt.vehicles = 1;
    opt.incompatible_pairs = 0;
    opt.max_normal_seats = 10;
    opt.max_wheelchair_seats = 10;
    InstanceSpec s = testing::random_instance_spec(seed, opt);
    for (UserSpec& u : s.users)
      if (rng.uniform01() < 0.6) u.max_ride = rng.uniform_int(5, 60);
    const Instance inst = io::build_instance(s);
    std::vector<int> users(static_cast<size_t>(inst.num_users()));
    for (int i = 0; i < inst.num_users(); ++i) users[static_cast<size_t>(i)] = i + 1;
    rng.shuffle(users);
    Solution one = plan({{0, users}});
    const Evaluation ev = evaluate(inst, one);
    bool timing_ok = true;
    for (const Violation& v : ev.violations)
      timing_ok = timing_ok && (v.kind == ViolationKind::CapacityNormal || v.kind == ViolationKind::CapacityWheelchair);
    const bool ride_only = ev.violations.size() == 1 && ev.violations[0].kind == ViolationKind::MaxRide;
    const RouteFigures f = route_timing(inst, segment_of(inst, users));
    EXPECT_EQ(f.timing_feasible, timing_ok) << "seed " << seed;
    limited += ride_only;
    ++tested;
  }
  EXPECT_GE(limited, 20);  // the limits bind on their own often enough to test the fold
}

TEST(MaxRideProperty, SearchAndMilpFindTheExhaustiveOptimumUnderLimits) {
  int binding = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 5;
    opt.vehicles = 3;
    InstanceSpec s = testing::random_instance_spec(seed, opt);
    const testing::ExhaustiveResult free = testing::solve_exhaustive(io::build_instance(s));
    if (!free.best) continue;
    s.params.max_ride = 18;
    const Instance inst = io::build_instance(s);
    const testing::ExhaustiveResult best = testing::solve_exhaustive(inst);
    if (!best.best) continue;
    binding += best.objective > free.objective + 1e-6;
    expect_search_and_milp_reach(inst, best, seed);
  }
  EXPECT_GE(binding, 3);  // days where the limit changes the optimum
}

// --- fixed vehicles ---

TEST(FixedVehicle, TheEvaluatorNamesAUserInTheWrongVehicle) {
  InstanceSpec s = testing::worked_example_spec();
  s.users[0].vehicle = "v3";  // a must ride in v3
  const Instance inst = io::build_instance(s);
  Evaluation ev = evaluate(inst, plan({{0, {1, 2}}, {1, {3, 4}}}));
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::FixedVehicle);
  EXPECT_NE(ev.violations[0].detail.find("must ride in v3"), std::string::npos);
  EXPECT_TRUE(evaluate(inst, plan({{2, {1}}, {0, {2}}, {1, {3, 4}}})).feasible);
  s.users[0].vehicle = "v9";
  EXPECT_THROW(io::build_instance(s), InputError);
}

TEST(FixedVehicleProperty, SearchAndMilpKeepThemAndFindTheOptimum) {
  int pinned_days = 0;
  Rng rng(5);
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 5;
    opt.vehicles = 3;
    InstanceSpec s = testing::random_instance_spec(seed, opt);
    for (UserSpec& u : s.users)
      if (rng.uniform01() < 0.3) u.vehicle = s.vehicles[rng.uniform_int(0, 2)].id;
    const Instance inst = io::build_instance(s);
    const testing::ExhaustiveResult best = testing::solve_exhaustive(inst);
    if (!best.best) continue;
    pinned_days += inst.has_fixed_vehicles();
    expect_search_and_milp_reach(inst, best, seed);
    engine::SolveRequest exact;
    exact.method = "exact";
    if (inst.has_fixed_vehicles()) {
      EXPECT_THROW(engine::solve(inst, exact), InputError);
    }
  }
  EXPECT_GE(pinned_days, 5);
}

TEST(FixedVehicle, LockingARouteToItsVehicleKeepsItsUsersThere) {
  const Instance inst = testing::worked_example();
  Solution lock = plan({{0, {3}}});  // c rides in v1, which serves a and b in the optimum
  lock.routes[0].locked_to_vehicle = true;
  engine::SolveRequest r;
  r.options.set("max-iterations", int64_t{300});
  r.lock = lock;
  const engine::SolveReport rep = engine::solve(inst, r);
  ASSERT_TRUE(rep.solution);
  ASSERT_TRUE(rep.evaluation->feasible);
  bool c_in_v1 = false;
  for (const Route& route : rep.solution->routes)
    for (int u : route.users) c_in_v1 = c_in_v1 || (u == 3 && route.vehicle == 0);
  EXPECT_TRUE(c_in_v1);
  EXPECT_GT(rep.evaluation->ot, 31.933333 + 1e-6);  // the optimum moves c, so the lock costs something
}

// SPEC §8 deviation weight (docs/DEVIATION.md): the search and the MILP reach
// the exhaustive optimum of the priced objective on random tiny days, pick-up
// and drop-off, with and without ride limits; every other method runs and is
// scored by the evaluator, except the exact method, which refuses.
TEST(Deviation, SearchAndMilpReachTheExhaustiveOptimum) {
  int feasible = 0, moved = 0;
  for (uint64_t seed = 1; feasible < 12 && seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed % 2);
    ro.vehicles = 2;
    InstanceSpec spec = testing::random_instance_spec(seed, ro);
    spec.params.weights.deviation = seed % 2 ? 0.3 : 0.05;
    if (seed % 3 == 0) spec.params.max_ride = 50;
    const Instance day = io::build_instance(spec);
    const auto best = testing::solve_exhaustive(day);
    if (!best.best) continue;
    ++feasible;
    expect_search_and_milp_reach(day, best, seed);
    // The priced schedule is not the min-waiting one somewhere: the weight is doing something.
    const Evaluation ev = evaluate(day, *best.best);
    for (size_t r = 0; r < ev.routes.size(); ++r)
      moved += ev.routes[r].schedule.pickups != min_wait_schedule(day, ev.routes[r].users).pickups;
  }
  EXPECT_GE(feasible, 10);
  EXPECT_GE(moved, 5);
}

TEST(Deviation, DropoffDaysPriceTheDeviationOfTheHomeArrival) {
  InstanceSpec spec = dropoff_example_spec();
  spec.params.weights.deviation = 0.2;
  const Instance day = io::build_instance(spec);
  const auto best = testing::solve_exhaustive(day);
  ASSERT_TRUE(best.best);
  expect_search_and_milp_reach(day, best, 0, [&](const Evaluation& ev) {
    double deviation = 0;
    for (const RouteResult& rr : ev.routes)
      for (size_t p = 0; p < rr.users.size(); ++p)
        deviation += std::fabs(rr.schedule.pickups[p] - *day.user(rr.users[p]).pickup);  // drop-off times
    EXPECT_NEAR(ev.deviation, deviation, 1e-9);
  });
}

TEST(Deviation, EveryMethodRunsOrRefusesNamingTheWeight) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.params.weights.deviation = 0.1;
  const Instance day = io::build_instance(spec);
  for (const engine::MethodInfo& m : engine::methods()) {
    engine::SolveRequest r;
    r.method = m.name;
    if (m.reads("max-iterations")) r.options.set("max-iterations", int64_t{50});
    if (m.reads("time-limit")) r.options.set("time-limit", 5.0);
    if (!m.general_objective || !m.prices_deviation) {
      try {
        engine::solve(day, r);
        ADD_FAILURE() << m.name << " accepted a deviation weight it cannot price";
      } catch (const InputError& e) {
        EXPECT_EQ(e.path(), "params.w_dev") << m.name;
      }
      continue;
    }
    const engine::SolveReport rep = engine::solve(day, r);
    ASSERT_TRUE(rep.evaluation) << m.name;
    EXPECT_EQ(rep.weights.deviation, 0.1) << m.name;
    EXPECT_EQ(rep.evaluation->objective, evaluate(day, *rep.solution).objective) << m.name;
  }
}

// docs/VRPTW.md: the total objective and a cost per used vehicle, as the VRPTW benchmarks price plans. The
// search and the MILP reach the exhaustive optimum; the exact method refuses, naming the parameter.
TEST(TotalObjective, SearchAndMilpReachTheExhaustiveOptimum) {
  int feasible = 0, fewer = 0;
  for (uint64_t seed = 1; feasible < 12 && seed <= 60; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed % 2);
    ro.vehicles = 3;
    InstanceSpec spec = testing::random_instance_spec(seed, ro);
    spec.params.weights.aggregate = Aggregate::Total;
    spec.params.weights.travel = 1;
    spec.params.weights.stay = seed % 2 ? 0 : 0.1;
    if (seed % 3 == 0) spec.params.weights.vehicle = 1000;  // vehicles first
    const Instance day = io::build_instance(spec);
    const auto best = testing::solve_exhaustive(day);
    if (!best.best) continue;
    ++feasible;
    expect_search_and_milp_reach(day, best, seed);
    // The total: the sum of the route costs, each used vehicle's with its cost.
    const Evaluation ev = evaluate(day, *best.best);
    double sum = 0;
    for (const RouteResult& rr : ev.routes)
      if (!rr.users.empty())
        sum += rr.schedule.travel + spec.params.weights.stay * rr.schedule.stay + spec.params.weights.vehicle;
    EXPECT_NEAR(ev.objective, sum, 1e-9) << "seed " << seed;
    if (spec.params.weights.vehicle > 0) {
      InstanceSpec plain = spec;
      plain.params.weights.vehicle = 0;
      const auto distance_only = testing::solve_exhaustive(io::build_instance(plain));
      fewer += ev.vehicles_used < evaluate(io::build_instance(plain), *distance_only.best).vehicles_used;
      EXPECT_LE(ev.vehicles_used, evaluate(io::build_instance(plain), *distance_only.best).vehicles_used);
    }
  }
  EXPECT_GE(feasible, 10);
  RecordProperty("vehicles_first_used_fewer", fewer);
}

TEST(TotalObjective, TheExactMethodRefusesNamingTheParameter) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.params.weights.aggregate = Aggregate::Total;
  engine::SolveRequest r;
  r.method = "exact";
  try {
    engine::solve(io::build_instance(spec), r);
    ADD_FAILURE() << "exact accepted the total objective";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "params.objective");
    EXPECT_NE(std::string(e.what()).find("search"), std::string::npos) << e.what();
  }
  r.weights = parse_weights("vehicle=50", Objective::weights_of(testing::worked_example_spec().params));
  try {
    engine::solve(testing::worked_example(), r);
    ADD_FAILURE() << "exact accepted a vehicle cost";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "weights.vehicle");
  }
}

}  // namespace
}  // namespace nctd
