// Second trips through solve() (docs/PROBLEM.md "Multi-trip"): search plans them and is the default on such a
// day (with the note why); every other method, and the features not planned with trips yet, refuse by name.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/registry.h"
#include "engine/replan.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "support/expect_error.h"
#include "support/test_support.h"

namespace nctd {
namespace {

// The worked example with v1 alone: a, b, c and d do not fit one trip of 1 wheelchair + 2 normal seats.
InstanceSpec one_vehicle_day(int max_trips) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles.resize(1);
  s.params.max_trips = max_trips;
  return s;
}

engine::SolveRequest request(const std::string& method) {
  engine::SolveRequest r;
  r.method = method;
  const engine::MethodInfo& m = engine::find_method(method.empty() ? "search" : method);
  if (m.reads("time-limit")) r.options.set("time-limit", 2.0);
  if (m.reads("max-iterations")) r.options.set("max-iterations", int64_t{200});
  return r;
}

TEST(TripDays, SearchServesEveryoneWithASecondTripAndIsTheDefault) {
  const Instance one = io::build_instance(one_vehicle_day(1));
  const engine::SolveReport none = engine::solve(one, request("search"));
  EXPECT_FALSE(none.solution);  // four users, three seats, one trip: no plan
  const Instance day = io::build_instance(one_vehicle_day(2));
  const engine::SolveReport rep = engine::solve(day, request(""));
  EXPECT_EQ(rep.method, "search");
  ASSERT_FALSE(rep.notes.empty());
  EXPECT_NE(rep.notes.front().find("makes one trip per vehicle (params.max_trips > 1)"), std::string::npos)
      << rep.notes.front();
  ASSERT_TRUE(rep.solution);
  ASSERT_TRUE(rep.evaluation->feasible);
  int second = 0;
  for (const RouteResult& r : rep.evaluation->routes) second += r.trip == 2 ? static_cast<int>(r.users.size()) : 0;
  EXPECT_GE(second, 1);
  // The hand-computed plan of docs/PROBLEM.md (a b c, then d; OT 77.2) is one candidate; the search's is no worse.
  EXPECT_LE(rep.evaluation->objective, 77.2 + 1e-9);
}

TEST(TripDays, EveryOtherMethodRefusesByName) {
  const Instance day = io::build_instance(one_vehicle_day(2));
  int refused = 0;
  for (const engine::MethodInfo& m : engine::methods()) {
    if (m.plans_trips) continue;
    ++refused;
    try {
      engine::solve(day, request(m.name));
      ADD_FAILURE() << m.name << " planned a day with second trips";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "params.max_trips") << m.name;
      EXPECT_NE(std::string(e.what()).find("plans one trip per vehicle, and this day allows 2; use search"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_GE(refused, 5);
  std::vector<std::string> planners;
  for (const engine::MethodInfo& m : engine::methods())
    if (m.plans_trips) planners.push_back(m.name);
  EXPECT_EQ(planners, std::vector<std::string>{"search"});
}

TEST(TripDays, FeaturesNotPlannedWithTripsYetAreRefusedByName) {
  InstanceSpec fixed = one_vehicle_day(2);
  fixed.users[0].vehicle = "v1";
  testing::expect_input_error([&] { engine::solve(io::build_instance(fixed), request("search")); }, "params.max_trips",
                              "users fixed to a vehicle");
  const Instance day = io::build_instance(one_vehicle_day(2));
  engine::SolveRequest locked = request("search");
  locked.lock = Solution{};
  testing::expect_input_error([&] { engine::solve(day, locked); }, "--lock", "not planned with second trips yet");
  engine::SolveRequest priced = request("search");
  Weights w;
  w.deviation = 0.1;
  priced.weights = w;
  testing::expect_input_error([&] { engine::solve(day, priced); }, "params.max_trips",
                              "a deviation weight (w_dev, --weights deviation=) is not priced with second trips");
  Weights per_vehicle;
  per_vehicle.vehicle = 100;
  testing::expect_input_error([&] { evaluate(day, Solution{}, Objective(per_vehicle)); }, "params.max_trips",
                              "a cost per used vehicle (vehicle_cost) is not priced with second trips");
  engine::ReplanRequest replan;
  replan.now = 480;
  testing::expect_input_error([&] { engine::replan(day, Solution{}, replan); }, "params.max_trips",
                              "replan keeps one trip per vehicle");
}

}  // namespace
}  // namespace nctd
