// Vehicle shifts through solve() (docs/PROBLEM.md): the methods that plan them (search, hgs, insertion, milp) keep
// every vehicle within its shift and reach the exhaustive optimum on small days, pick-up and drop-off; the others
// refuse such a day by name.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "core/tolerance.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

Solution plan(std::vector<Route> routes) {
  Solution s;
  s.routes = std::move(routes);
  return s;
}

// Random shifts over the random days' pickups (08:00-09:00, windows of +-10 min): most vehicles start between
// 07:50 and 08:40, half end 30-90 min after.
void add_random_shifts(InstanceSpec& s, Rng& rng) {
  for (VehicleSpec& v : s.vehicles) {
    if (rng.bernoulli(0.7)) v.available_from = 470 + rng.uniform_int(0, 50);
    if (rng.bernoulli(0.5)) v.available_until = (v.available_from ? *v.available_from : 470) + rng.uniform_int(30, 90);
  }
}

// Every route inside its vehicle's shift, read off the evaluation directly (pick-up days).
void expect_within_shifts(const Instance& day, const Evaluation& ev) {
  for (const RouteResult& rr : ev.routes) {
    if (rr.users.empty()) continue;
    const VehicleSpec& v = day.vehicle(rr.vehicle);
    if (v.available_from) EXPECT_GE(rr.schedule.depart, *v.available_from - kTimeEps) << v.id;
    if (v.available_until) EXPECT_LE(rr.schedule.return_time, *v.available_until + kTimeEps) << v.id;
  }
}

TEST(Shifts, MethodsThatCannotPlanThemRefuseTheDayByName) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[0].available_from = 470;
  const Instance day = io::build_instance(s);
  for (const engine::MethodInfo& m : engine::methods()) {
    engine::SolveRequest r;
    r.method = m.name;
    if (m.reads("time-limit")) r.options.set("time-limit", 1.0);
    if (m.reads("max-iterations")) r.options.set("max-iterations", int64_t{100});
    if (m.plans_shifts) {
      const engine::SolveReport rep = engine::solve(day, r);
      ASSERT_TRUE(rep.solution) << m.name;
      EXPECT_TRUE(rep.evaluation->feasible) << m.name;
      continue;
    }
    try {
      engine::solve(day, r);
      ADD_FAILURE() << m.name << " planned a day with shifts";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "method") << m.name;
      EXPECT_NE(std::string(e.what()).find("cannot keep vehicles within their shifts"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("search"), std::string::npos) << e.what();
    }
  }
  for (const char* name : {"search", "hgs", "insertion", "milp"}) EXPECT_TRUE(engine::find_method(name).plans_shifts);
}

// v1 is the only vehicle with a wheelchair seat, and b (wheelchair, window 08:00-08:20, 8 min from the facility)
// needs it to leave by 08:12: from 08:20 no plan keeps every rule; from 08:00 one does.
TEST(Shifts, ADayWhoseWheelchairVehicleStartsTooLateHasNoPlan) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[0].available_from = 500;
  const Instance day = io::build_instance(s);
  EXPECT_FALSE(testing::solve_exhaustive(day).best);
  engine::SolveRequest r;
  r.method = "search";
  r.options.set("max-iterations", int64_t{200});
  EXPECT_FALSE(engine::solve(day, r).solution);
  // From 08:00 it can: b alone or after a, at the same cost as the free day's optimum or above it.
  s.vehicles[0].available_from = 480;
  const testing::ExhaustiveResult later = testing::solve_exhaustive(io::build_instance(s));
  ASSERT_TRUE(later.best);
  s.vehicles[0].available_from.reset();
  EXPECT_GE(later.objective, testing::solve_exhaustive(io::build_instance(s)).objective - 1e-9);
}

TEST(ShiftsProperty, SearchHgsAndMilpReachTheExhaustiveOptimumWithinTheShifts) {
  int days = 0, binding = 0;
  for (uint64_t seed = 1; seed <= 60 && days < 12; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 4 + static_cast<int>(seed % 3);
    ro.vehicles = 3;
    ro.horizon = 60;
    InstanceSpec s = testing::random_instance_spec(seed, ro);
    Rng rng(seed * 104729);
    add_random_shifts(s, rng);
    const Instance day = io::build_instance(s);
    const testing::ExhaustiveResult best = testing::solve_exhaustive(day);
    if (!best.best) continue;
    ++days;
    InstanceSpec free_spec = s;
    for (VehicleSpec& v : free_spec.vehicles) v.available_from = v.available_until = std::nullopt;
    const testing::ExhaustiveResult free = testing::solve_exhaustive(io::build_instance(free_spec));
    binding += !free.best || free.objective < best.objective - 1e-6;
    for (const char* method : {"search", "hgs", "milp"}) {
      engine::SolveRequest r;
      r.method = method;
      if (std::string(method) != "milp") r.options.set("max-iterations", int64_t{300});
      const engine::SolveReport rep = engine::solve(day, r);
      ASSERT_TRUE(rep.solution) << method << " seed " << seed;
      ASSERT_TRUE(rep.evaluation->feasible)
          << method << " seed " << seed << ": " << rep.evaluation->violations.front().detail;
      expect_within_shifts(day, *rep.evaluation);
      EXPECT_NEAR(rep.evaluation->objective, best.objective, 1e-6) << method << " seed " << seed;
    }
  }
  EXPECT_GE(days, 10);
  EXPECT_GE(binding, 3);  // days where the shifts change the optimum: the rule is exercised
}

// docs/DROPOFF.md's example: v1 (a then b) leaves 14:15 and is back 14:41.
InstanceSpec dropoff_example_spec() {
  InstanceSpec s;
  s.name = "dropoff-example";
  s.direction = Direction::Dropoff;
  auto user = [](std::string id, double dropoff, double task, bool wheel, double depart_after) {
    UserSpec u;
    u.id = std::move(id);
    u.pickup = dropoff;
    u.task = task;
    u.wheelchair = wheel;
    u.depart_after = depart_after;
    return u;
  };
  s.users = {user("a", 850, 2, false, 830), user("b", 880, 3, true, 835), user("c", 845, 2, false, 820)};
  s.vehicles = {{"v1", 1, 2}, {"v2", 0, 3}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 8, 6}, {5, 0, 4, 9}, {8, 4, 0, 7}, {6, 9, 7, 0}};
  return s;
}

TEST(Shifts, OnADropoffDayAreToldInDropoffWordsAndPlannedAround) {
  InstanceSpec s = dropoff_example_spec();
  s.vehicles[0].available_from = 860;  // 14:20: a (home by 14:20, 5 min out) cannot be on v1
  Instance day = io::build_instance(s);
  Evaluation ev = evaluate(day, plan({{0, {1, 2}}, {1, {3}}}));
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_EQ(ev.violations[0].kind, ViolationKind::Shift);
  EXPECT_NEAR(ev.violations[0].amount, 5, kTimeEps);
  EXPECT_NE(ev.violations[0].detail.find("v1 would leave at 14:15:00, 5 min before its shift starts at 14:20:00"),
            std::string::npos)
      << ev.violations[0].detail;
  // b alone on v1, leaving at 14:20 or later, a and c on v2: every method that plans shifts finds such a plan.
  for (const char* method : {"search", "hgs", "milp", "insertion"}) {
    engine::SolveRequest r;
    r.method = method;
    if (std::string(method) != "milp" && std::string(method) != "insertion")
      r.options.set("max-iterations", int64_t{200});
    const engine::SolveReport rep = engine::solve(day, r);
    ASSERT_TRUE(rep.solution) << method;
    ASSERT_TRUE(rep.evaluation->feasible) << method;
    for (const RouteResult& rr : rep.evaluation->routes)
      if (rr.vehicle == 0 && !rr.users.empty()) EXPECT_GE(rr.schedule.depart, 860 - kTimeEps) << method;
  }
  s.vehicles[0].available_from.reset();
  s.vehicles[0].available_until = 880;  // 14:40: v1 is back at 14:41
  day = io::build_instance(s);
  ev = evaluate(day, plan({{0, {1, 2}}, {1, {3}}}));
  ASSERT_EQ(ev.violations.size(), 1u);
  EXPECT_NE(ev.violations[0].detail.find("v1 returns at 14:41:00, 1 min after its shift ends at 14:40:00"),
            std::string::npos)
      << ev.violations[0].detail;
}

}  // namespace
}  // namespace nctd
