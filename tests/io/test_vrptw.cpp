// nctd import --format solomon|vrplib (io/vrptw.h, docs/VRPTW.md): the
// sample files' counts and windows, one route's distance checked by hand in
// both distance conventions, the two layouts of one instance giving the same
// day, and broken files named by line.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/vrptw.h"

namespace nctd::io {
namespace {

const std::string kData = std::string(NCTD_TEST_DATA) + "/vrptw/";

VrptwRequest request(const std::string& file, VrptwFormat format, VrptwDistances distances = VrptwDistances::File) {
  VrptwRequest r;
  r.path = kData + file;
  r.format = format;
  r.distances = distances;
  return r;
}

TEST(Vrptw, SolomonFileGivesItsCustomersWindowsAndFleet) {
  const InstanceSpec s = import_vrptw(request("C101.txt", VrptwFormat::Solomon));
  EXPECT_EQ(s.name, "C101");
  ASSERT_EQ(s.users.size(), 100u);
  ASSERT_EQ(s.vehicles.size(), 10u);
  EXPECT_EQ(s.vehicles[0].normal_seats, 200);
  EXPECT_EQ(s.vehicles[0].wheelchair_seats, 0);
  const UserSpec& c1 = s.users[0];  // 1  45  68  10  912  967  90
  EXPECT_EQ(c1.id, "c1");
  ASSERT_TRUE(c1.window);
  EXPECT_EQ(c1.window->first, 912);
  EXPECT_EQ(c1.window->second, 967);
  EXPECT_EQ(c1.task, 90);
  EXPECT_EQ(c1.seats, 10);
  EXPECT_EQ(c1.arrive_by, 1236);  // the depot's due date
  // c5 opens at 15 but is 15.13 from the depot: service cannot start before the vehicle gets there.
  EXPECT_NEAR(s.users[4].window->first, std::sqrt(229.0), 1e-12);
  EXPECT_EQ(s.params.weights.aggregate, Aggregate::Total);
  EXPECT_EQ(s.params.weights.travel, 1);
  EXPECT_EQ(s.params.weights.stay, 0);
  EXPECT_FALSE(s.travel_minutes);  // exact distances: from the coordinates
}

// depot (40,50) -> c5 (42,65) -> c3 (42,66) -> depot: sqrt(229) + 1 + sqrt(260) = 32.2572...;
// truncated to one decimal 15.1 + 1.0 + 16.1 = 32.2.
TEST(Vrptw, ARouteDistanceByHandInBothConventions) {
  for (bool dimacs : {false, true}) {
    const Instance inst = build_instance(import_vrptw(
        request("C101.txt", VrptwFormat::Solomon, dimacs ? VrptwDistances::Dimacs : VrptwDistances::Exact)));
    Solution plan;
    plan.routes = {{0, {5, 3}}};
    const Evaluation ev = evaluate(inst, plan);
    EXPECT_NEAR(ev.routes[0].schedule.travel, dimacs ? 32.2 : std::sqrt(229.0) + 1 + std::sqrt(260.0), 1e-9);
    EXPECT_NEAR(ev.routes[0].schedule.pickups[1], std::sqrt(229.0) + 90 + 1, dimacs ? 0.05 : 1e-9);
    EXPECT_NEAR(ev.objective, ev.routes[0].ot, 1e-12);  // total distance: the one route's
  }
}

TEST(Vrptw, TheTwoLayoutsOfOneInstanceGiveTheSameDay) {
  for (const char* name : {"C101", "R101"}) {
    InstanceSpec txt = import_vrptw(request(std::string(name) + ".txt", VrptwFormat::Solomon, VrptwDistances::Dimacs));
    const InstanceSpec lib = import_vrptw(request(std::string(name) + ".vrptw", VrptwFormat::Vrplib));
    EXPECT_EQ(txt.users, lib.users) << name;
    EXPECT_EQ(txt.vehicles, lib.vehicles) << name;
    EXPECT_EQ(txt.travel_minutes, lib.travel_minutes) << name;
    EXPECT_EQ(txt.params, lib.params) << name;
  }
}

TEST(Vrptw, WrittenDayReadsBackTheSame) {
  const InstanceSpec s = import_vrptw(request("R101.vrptw", VrptwFormat::Vrplib));
  EXPECT_EQ(parse_instance(instance_to_json(s)), s);
}

TEST(Vrptw, VehiclesFirstCostsAVehicleMoreThanAnyDistance) {
  VrptwRequest r = request("C101.txt", VrptwFormat::Solomon);
  r.objective = VrptwObjective::VehiclesThenDistance;
  const InstanceSpec s = import_vrptw(r);
  const Instance inst = build_instance(s);
  double longest = 0;
  for (int u = 1; u <= inst.num_users(); ++u) longest += inst.travel(0, u) + inst.travel(u, 0);
  EXPECT_GT(s.params.weights.vehicle, longest);
  Solution one, two;
  one.routes = {{0, {5, 3}}};
  two.routes = {{0, {5}}, {1, {3}}};
  const double d1 = std::sqrt(229.0) + 1 + std::sqrt(260.0), d2 = 2 * std::sqrt(229.0) + 2 * std::sqrt(260.0);
  EXPECT_NEAR(evaluate(inst, one).objective, s.params.weights.vehicle + d1, 1e-6);
  EXPECT_NEAR(evaluate(inst, two).objective, 2 * s.params.weights.vehicle + d2, 1e-6);
}

std::string solomon_text(const std::string& customers) {
  return "TINY\n\nVEHICLE\nNUMBER     CAPACITY\n  2   10\n\nCUSTOMER\nCUST NO. XCOORD. YCOORD. DEMAND READY "
         "TIME DUE DATE SERVICE TIME\n\n  0 0 0 0 0 100 0\n" +
         customers;
}

void expect_error(const std::string& text, VrptwFormat format, const std::string& part) {
  VrptwRequest r;
  r.format = format;
  try {
    import_vrptw_text(text, "tiny.txt", r);
    ADD_FAILURE() << "accepted: " << part;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "tiny.txt");
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Vrptw, BrokenFilesAreNamedByLine) {
  expect_error(solomon_text("  1 3 4 2 0 50 5\n  2 3 4 2 0 50\n"), VrptwFormat::Solomon,
               "line 12: CUSTOMER: expected 7");
  expect_error(solomon_text("  1 3 4 0 0 50 5\n"), VrptwFormat::Solomon, "line 11: customer 1: demand");
  expect_error(solomon_text("  1 3 4 x 0 50 5\n"), VrptwFormat::Solomon, "line 11: DEMAND: expected a number");
  expect_error(solomon_text("  1 3 4 2 0 50 5\n  1 3 4 2 0 50 5\n"), VrptwFormat::Solomon, "listed twice");
  expect_error(solomon_text("  1 300 400 2 0 50 5\n"), VrptwFormat::Solomon, "cannot be reached before its due date");
  expect_error("TINY\nCUSTOMER\n 0 0 0 0 0 100 0\n", VrptwFormat::Solomon, "no VEHICLE section");
  expect_error("NAME : T\nTYPE : CVRPTW\nVEHICLES : 2\nCAPACITY : 10\nDISTANCE : 50\n", VrptwFormat::Vrplib,
               "line 5: unknown key DISTANCE");
  expect_error("NAME : T\nEDGE_WEIGHT_TYPE : GEO\n", VrptwFormat::Vrplib, "line 2: EDGE_WEIGHT_TYPE GEO");
  expect_error("NAME : T\nVEHICLES : 2\nCAPACITY : 10\nNODE_COORD_SECTION\n1 0 0\n2 3 4\nDEMAND_SECTION\n1 0\n2 1\n",
               VrptwFormat::Vrplib, "DEPOT_SECTION");
}

}  // namespace
}  // namespace nctd::io

namespace nctd::io {
namespace {

// Gehring and Homberger's files keep Solomon's layout, with their own spacing and a header row split
// differently ("SERVICE   TIME"), a line holding one space, and trailing blanks.
TEST(Vrptw, AGehringHombergerFileReadsAsSolomons) {
  const std::string text =
      "C1_2_1\n\nVEHICLE\nNUMBER     CAPACITY\n  50          200\n\nCUSTOMER\n"
      "CUST NO.  XCOORD.   YCOORD.    DEMAND   READY TIME  DUE DATE   SERVICE   TIME\n \n"
      "    0      70         70          0          0       1351          0   \n"
      "    1      33         78         20        750        809         90   \r\n"
      "    2      59         52         20        261        320         90   \n";
  VrptwRequest r;
  const InstanceSpec s = import_vrptw_text(text, "C1_2_1.TXT", r);
  EXPECT_EQ(s.name, "C1_2_1");
  ASSERT_EQ(s.users.size(), 2u);
  EXPECT_EQ(s.vehicles.size(), 50u);
  EXPECT_EQ(s.users[1].id, "c2");
  EXPECT_EQ(s.users[1].window->first, 261);
  EXPECT_EQ(s.users[1].window->second, 320);
  EXPECT_EQ(s.users[1].arrive_by, 1351);
}

}  // namespace
}  // namespace nctd::io
