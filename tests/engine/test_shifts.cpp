// Vehicle shifts through solve() (docs/PROBLEM.md): the methods that plan them (search, hgs, insertion, milp) keep
// every vehicle within its shift and reach the exhaustive optimum on small days, pick-up and drop-off; the others
// refuse such a day by name.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/diagnose.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "core/tolerance.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "io/exchange.h"
#include "io/roster.h"
#include "support/exhaustive.h"
#include "support/temp_dir.h"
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
    if (v.available_from) {
      EXPECT_GE(rr.schedule.depart, *v.available_from - kTimeEps) << v.id;
    }
    if (v.available_until) {
      EXPECT_LE(rr.schedule.return_time, *v.available_until + kTimeEps) << v.id;
    }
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

// docs/DROPOFF.md's example (tests/support): v1 (a then b) leaves 14:15 and is back 14:41.
using testing::dropoff_example_spec;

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
      if (rr.vehicle == 0 && !rr.users.empty()) {
        EXPECT_GE(rr.schedule.depart, 860 - kTimeEps) << method;
      }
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

// Review of 81e2b67: a route that breaks both ends of its shift by as much is told both ends, in drop-off words.
TEST(Shifts, ADropoffRouteBreakingBothEndsByAsMuchIsToldBoth) {
  InstanceSpec s = dropoff_example_spec();
  s.vehicles[0].available_from = 860;   // leaves 14:15: 5 min early
  s.vehicles[0].available_until = 876;  // back 14:41: 5 min late
  const Evaluation ev = evaluate(io::build_instance(s), plan({{0, {1, 2}}, {1, {3}}}));
  ASSERT_EQ(ev.violations.size(), 2u);
  std::string both = ev.violations[0].detail + " | " + ev.violations[1].detail;
  EXPECT_NE(both.find("v1 would leave at 14:15:00, 5 min before its shift starts at 14:20:00"), std::string::npos)
      << both;
  EXPECT_NE(both.find("v1 returns at 14:41:00, 5 min after its shift ends at 14:36:00"), std::string::npos) << both;
}

// Review of 81e2b67: near midnight the mirror's clock runs below 0; a shift that cannot bind changes nothing.
TEST(Shifts, ADropoffShiftThatCannotBindChangesNothingNearMidnight) {
  InstanceSpec s;
  s.name = "midnight";
  s.direction = Direction::Dropoff;
  UserSpec u;
  u.id = "a";
  u.pickup = 10;  // home at 00:10, window 00:00-00:20
  u.task = 2;
  u.depart_after = 0;
  s.users = {u};
  s.vehicles = {{"v1", 0, 2}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 8}, {8, 0}};
  engine::SolveRequest r;
  r.method = "search";
  r.options.set("max-iterations", int64_t{50});
  const engine::SolveReport free_day = engine::solve(io::build_instance(s), r);
  ASSERT_TRUE(free_day.solution);
  s.vehicles[0].available_until = 120;  // 02:00, long after any return
  const Instance day = io::build_instance(s);
  const engine::SolveReport shifted = engine::solve(day, r);
  ASSERT_TRUE(shifted.solution);
  EXPECT_NEAR(shifted.evaluation->routes[0].schedule.pickups[0], free_day.evaluation->routes[0].schedule.pickups[0],
              kTimeEps);
  const Evaluation again = evaluate(day, *free_day.solution);
  EXPECT_TRUE(again.feasible) << (again.violations.empty() ? "" : again.violations[0].detail);
}

// Review of 81e2b67: nctd check names a user whom no vehicle's shift can serve.
TEST(Shifts, TheDiagnosisNamesAUserNoShiftCanServe) {
  InstanceSpec s = testing::worked_example_spec();
  for (VehicleSpec& v : s.vehicles) v.available_until = 360;  // 06:00, before any pickup
  const std::vector<Diagnosis> found = diagnose(io::build_instance(s));
  int shift_findings = 0;
  for (const Diagnosis& d : found)
    if (d.kind == "shift") {
      ++shift_findings;
      EXPECT_NE(d.message.find("v1 -06:00:00"), std::string::npos) << d.message;
    }
  EXPECT_EQ(shift_findings, 4);           // every user
  s.vehicles[1].available_until.reset();  // v2 takes everyone but b (wheelchair): b alone is named
  const std::vector<Diagnosis> some = diagnose(io::build_instance(s));
  ASSERT_EQ(some.size(), 1u);
  EXPECT_EQ(some[0].kind, "shift");
  EXPECT_EQ(some[0].user, 2);
}

// Review of 81e2b67: VROOM holds a vehicle's shift as its time window; VRPLIB cannot, and says so.
TEST(Shifts, ExportsKeepOrRefuseThem) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[1].available_from = 470;
  s.vehicles[1].available_until = 520;
  const Instance day = io::build_instance(s);
  const nlohmann::json vroom = nlohmann::json::parse(io::vroom_input_json(day));
  EXPECT_EQ(vroom["vehicles"][1]["time_window"], (nlohmann::json{470 * 60, 520 * 60}));
  EXPECT_EQ(vroom["vehicles"][0]["time_window"][0], 0);
  try {
    io::vrplib_text(day);
    ADD_FAILURE() << "VRPLIB wrote a day with shifts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle shifts"), std::string::npos) << e.what();
  }
}

// Review of 81e2b67: the fleet file of nctd import takes the shift's two columns.
TEST(Shifts, TheFleetFileTakesThem) {
  const testing::TempDir dir("nctd-shift-import");
  io::RosterRequest r;
  r.roster = dir.write("roster.csv", "id,x,y,pickup,arrive_by,task\nu1,1,1,08:00,09:00,2\nu2,2,1,08:10,09:00,2\n");
  r.fleet =
      dir.write("fleet.csv",
                "id,wheelchair_seats,normal_seats,available_from,available_until\ncar1,0,3,07:30,\ncar2,1,2,,10:15\n");
  r.facility = "0,0";
  const InstanceSpec day = io::import_roster(r);
  EXPECT_EQ(day.vehicles[0].available_from, 450);
  EXPECT_FALSE(day.vehicles[0].available_until);
  EXPECT_FALSE(day.vehicles[1].available_from);
  EXPECT_EQ(day.vehicles[1].available_until, 615);
  r.fleet = dir.write("bad.csv", "id,wheelchair_seats,normal_seats,available_from\ncar1,0,3,soon\n");
  try {
    io::import_roster(r);
    ADD_FAILURE() << "a shift that is no time was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("available_from"), std::string::npos) << e.what();
  }
}

// Review of 81e2b67: a partial plan says when a shift is what leaves a user out, and its extra vehicle has none.
TEST(Shifts, APartialPlanNamesTheShiftAndOffersAVehicleAvailableAllDay) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles[0].available_until = 360;  // v1, the only wheelchair seat, is gone by 06:00: b cannot be served
  engine::SolveRequest r;
  r.method = "search";
  r.options.set("allow-unassigned", true);
  r.options.set("max-iterations", int64_t{200});
  const engine::SolveReport rep = engine::solve(io::build_instance(s), r);
  ASSERT_EQ(rep.unassigned.size(), 1u);
  EXPECT_EQ(rep.unassigned[0].user, 2);
  EXPECT_NE(rep.unassigned[0].reason.find("within its shift"), std::string::npos) << rep.unassigned[0].reason;
  bool all_day = false;
  for (const search::RelaxationHint& h : rep.unassigned[0].hints)
    all_day = all_day || h.detail.find("available all day") != std::string::npos;
  EXPECT_TRUE(all_day);
}

}  // namespace
}  // namespace nctd
