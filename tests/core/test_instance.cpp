// The rules of validate_spec and the Instance constructor (each names its JSON
// path), and the TravelMatrix value, on hand-made specs. Core computes no
// travel time: the providers and their tests live in io/.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "core/errors.h"
#include "core/instance.h"
#include "core/limits.h"
#include "support/expect_error.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using testing::worked_example_spec;

// A valid matrix with every travel time 0, of the size s needs.
TravelMatrix zero_matrix(const InstanceSpec& s) {
  const size_t nodes = s.users.size() + 1;
  return TravelMatrix(nodes, std::vector<double>(nodes * nodes, 0.0));
}

// The Instance of a spec with travel_minutes, built in core alone.
Instance with_file_matrix(const InstanceSpec& s) {
  return Instance(s, TravelMatrix::from_rows(*s.travel_minutes, s.users.size() + 1, "travel_minutes"));
}

constexpr auto expect_error = &testing::expect_input_error;

// Expects validate_spec(s), and so the Instance constructor, to throw an
// InputError at `path` whose message contains `rule`.
void expect_rejected(const InstanceSpec& s, const std::string& path, const std::string& rule) {
  expect_error([&] { validate_spec(s); }, path, rule);
  if (!s.users.empty()) expect_error([&] { Instance(s, zero_matrix(s)); }, path, rule);
}

InstanceSpec planar(std::vector<Point> homes) { return testing::planar_spec(std::move(homes)); }

TEST(Instance, WorkedExampleIsValid) {
  const Instance inst = testing::worked_example();
  EXPECT_EQ(inst.num_users(), 4);
  EXPECT_EQ(inst.num_nodes(), 5);
  EXPECT_EQ(inst.num_vehicles(), 3);
  EXPECT_EQ(inst.find_user("c"), 3);
  EXPECT_EQ(inst.find_vehicle("v2"), 1);
  EXPECT_FALSE(inst.find_user("v2").has_value());
  EXPECT_DOUBLE_EQ(inst.travel(2, 4), 6);
  EXPECT_DOUBLE_EQ(inst.earliest(1), 470);
  EXPECT_DOUBLE_EQ(inst.latest(1), 490);
  EXPECT_DOUBLE_EQ(inst.day_start(), 470);  // a's window opens first
  EXPECT_DOUBLE_EQ(inst.day_end(), 540);
}

TEST(Instance, DuplicateUserId) {
  InstanceSpec s = worked_example_spec();
  s.users[3].id = "b";
  expect_rejected(s, "users[3].id", "duplicate id \"b\" (first used by users[1])");
}

TEST(Instance, DuplicateVehicleId) {
  InstanceSpec s = worked_example_spec();
  s.vehicles[2].id = "v1";
  expect_rejected(s, "vehicles[2].id", "duplicate id \"v1\"");
}

TEST(Instance, ArriveByBeforePickup) {
  InstanceSpec s = worked_example_spec();
  s.users[3].arrive_by = 515;  // d is picked up at 08:40
  expect_rejected(s, "users[3].arrive_by", "08:35 is before pickup 08:40");
}

TEST(Instance, ArriveByBeforeWindowOpening) {
  InstanceSpec s = worked_example_spec();
  s.users[0].pickup.reset();
  s.users[0].window = {{545, 560}};
  expect_rejected(s, "users[0].arrive_by", "09:00 is before the window opens at 09:05");
}

TEST(Instance, NegativeTask) {
  InstanceSpec s = worked_example_spec();
  s.users[2].task = -1;
  expect_rejected(s, "users[2].task", "must be >= 0");
}

TEST(Instance, NaNAndInfinityAreRejected) {
  InstanceSpec s = worked_example_spec();
  s.users[1].task = std::nan("");
  expect_rejected(s, "users[1].task", "must be a finite number");
  s = worked_example_spec();
  s.users[0].pickup = std::numeric_limits<double>::infinity();
  expect_rejected(s, "users[0].pickup", "must be a finite number");
  s = worked_example_spec();
  (*s.travel_minutes)[2][3] = std::nan("");
  expect_rejected(s, "travel_minutes[2][3]", "must be a finite number");
  s = worked_example_spec();
  s.params.gamma = std::nan("");
  expect_rejected(s, "params.gamma", "must be a finite number");
}

// Finite is not enough (issue 8): every time and coordinate has a documented
// bound (core/limits.h); the bound itself is accepted, the next double is not.
TEST(Instance, TimesAreBoundedByTheDocumentedLimit) {
  const double max = limits::kMaxMinutes, above = std::nextafter(max, 2 * max);
  InstanceSpec s = worked_example_spec();
  for (UserSpec& u : s.users) u.arrive_by = max;
  s.users[3].task = max;
  s.params.gamma = max;
  (*s.travel_minutes)[1][2] = max;
  EXPECT_NO_THROW(with_file_matrix(s));
  s.users[3].task = above;
  expect_rejected(s, "users[3].task", "must be at most 1000000 minutes (nctd's limit)");
  s = worked_example_spec();
  s.users[0].pickup = 1e50;
  s.users[0].arrive_by = 1e51;
  expect_rejected(s, "users[0].pickup", "must be at most 1000000 minutes (nctd's limit), got 1e+50");
  s = worked_example_spec();
  s.users[2].arrive_by = above;
  expect_rejected(s, "users[2].arrive_by", "must be at most 1000000 minutes");
  s = worked_example_spec();
  s.users[1].pickup.reset();
  s.users[1].window = {{480, above}};
  expect_rejected(s, "users[1].window", "latest must be at most 1000000 minutes");
  s.users[1].window = {{1e300, 5}};  // out of bounds and out of order: the bound is reported, no absurd clock
  expect_rejected(s, "users[1].window", "earliest must be at most 1000000 minutes (nctd's limit), got 1e+300");
  s = worked_example_spec();
  s.params.alpha = above;
  expect_rejected(s, "params.alpha", "must be at most 1000000 minutes");
  s = worked_example_spec();
  (*s.travel_minutes)[4][0] = above;
  expect_rejected(s, "travel_minutes[4][0]", "must be at most 1000000 minutes");
}

TEST(Instance, SpeedWeightsAndCoordinatesAreBounded) {
  InstanceSpec s = planar({{limits::kMaxPlanarKm, -limits::kMaxPlanarKm}});
  s.params.speed_kmh = limits::kMaxSpeedKmh;
  s.params.weights.max = limits::kMaxWeight;
  EXPECT_NO_THROW(validate_spec(s));
  s.params.speed_kmh = limits::kMinSpeedKmh;
  EXPECT_NO_THROW(validate_spec(s));
  for (double bad : {1e-320, 0.0, 0.5e-3, 1.0001e4, 1e300}) {
    s.params.speed_kmh = bad;
    expect_rejected(s, "params.speed_kmh", "must be a speed in [0.001, 10000] km/h");
  }
  s = planar({{1, 1}});
  s.params.weights.travel = 2e6;
  expect_rejected(s, "params.w_travel", "must be a finite number in [0, 1000000], got 2e+06");
  s = planar({{1, 1}, {1e308, 0}});
  expect_rejected(s, "users[1].x", "must be a finite number in [-100000, 100000] km, got 1e+308");
  s = planar({{1, 1}});
  s.facility = Point{0, -100000.5};
  expect_rejected(s, "facility.y", "must be a finite number in [-100000, 100000] km");
}

TEST(Instance, UsersAreBoundedByTheDocumentedLimit) {
  InstanceSpec s = planar(std::vector<Point>(limits::kMaxUsers, Point{1, 1}));
  for (size_t i = 0; i < s.users.size(); ++i) s.users[i].id = "u" + std::to_string(i);
  EXPECT_NO_THROW(validate_spec(s));
  s.users.push_back(s.users.back());
  s.users.back().id = "one-too-many";
  expect_error([&] { validate_spec(s); }, "users", "lists 5001 users; at most 5000 per day");
}

TEST(Instance, MatrixOfWrongSize) {
  InstanceSpec s = worked_example_spec();
  s.travel_minutes->pop_back();
  expect_rejected(s, "travel_minutes", "has 4 rows, expected 5");
  s = worked_example_spec();
  (*s.travel_minutes)[1].push_back(3);
  expect_rejected(s, "travel_minutes[1]", "has 6 columns, expected 5");
}

TEST(Instance, MatrixDiagonalIsIgnoredAndAsymmetryKept) {
  InstanceSpec s = worked_example_spec();
  (*s.travel_minutes)[2][2] = 9;
  (*s.travel_minutes)[1][2] = 11;  // a->b 11, b->a still 4
  const Instance inst = with_file_matrix(s);
  EXPECT_EQ(inst.travel(2, 2), 0);
  EXPECT_EQ(inst.travel(1, 2), 11);
  EXPECT_EQ(inst.travel(2, 1), 4);
}

TEST(Instance, IncompatiblePairs) {
  InstanceSpec s = worked_example_spec();
  s.incompatible = {{"c", "c"}};
  expect_rejected(s, "incompatible[0]", "cannot be incompatible with itself");
  s.incompatible = {{"a", "b"}, {"a", "zz"}};
  expect_rejected(s, "incompatible[1][1]", "unknown user id \"zz\"");
  s.incompatible = {{"a", "b"}, {"b", "a"}};  // the same pair twice is harmless
  const Instance inst = with_file_matrix(s);
  EXPECT_TRUE(inst.incompatible(1, 2));
  EXPECT_TRUE(inst.incompatible(2, 1));
  EXPECT_FALSE(inst.incompatible(1, 3));
  EXPECT_EQ(inst.incompatible_with(1), std::vector<int>{2});
}

TEST(Instance, PickupOrWindowRequired) {
  InstanceSpec s = worked_example_spec();
  s.users[1].pickup.reset();
  expect_rejected(s, "users[1].pickup", "required (or give a window)");
}

TEST(Instance, WindowRules) {
  InstanceSpec s = worked_example_spec();
  s.users[0].window = {{490, 480}};
  expect_rejected(s, "users[0].window", "latest 08:00 is before earliest 08:10");
  s.users[0].window = {{-5, 480}};
  expect_rejected(s, "users[0].window", "earliest must be >= 0");
  s.users[0].window = {{470, 500}};
  s.users[0].pickup.reset();
  const Instance inst = with_file_matrix(s);
  EXPECT_DOUBLE_EQ(inst.earliest(1), 470);
  EXPECT_DOUBLE_EQ(inst.latest(1), 500);
  EXPECT_DOUBLE_EQ(inst.requested(1), 485);  // the midpoint stands in for TS
}

TEST(Instance, SeatsAndFleet) {
  InstanceSpec s = worked_example_spec();
  s.users[0].seats = 0;
  expect_rejected(s, "users[0].seats", "must be an integer in [1, 10000]");
  s = worked_example_spec();
  s.vehicles[1].wheelchair_seats = -1;
  expect_rejected(s, "vehicles[1].wheelchair_seats", "must be an integer in [0, 10000]");
  // Seat counts whose sums overflowed int (two users of 2^31-1 seats "fit" a
  // 3-seat car) are refused at the documented limit.
  s = worked_example_spec();
  s.users[0].seats = 2147483647;
  expect_rejected(s, "users[0].seats", "must be an integer in [1, 10000]");
  s = worked_example_spec();
  s.vehicles[0].normal_seats = 2147483647;
  expect_rejected(s, "vehicles[0].normal_seats", "must be an integer in [0, 10000]");
  s = worked_example_spec();
  s.vehicles.clear();
  expect_rejected(s, "vehicles", "at least one vehicle");
  s = worked_example_spec();
  s.users.clear();
  s.travel_minutes.reset();
  expect_rejected(s, "users", "at least one user");
}

TEST(Instance, LocationRules) {
  InstanceSpec s = planar({{3, 4}, {1, 1}});
  s.users[1].location.reset();
  expect_rejected(s, "users[1]", "missing location");
  s = planar({{3, 4}});
  s.facility.reset();
  expect_rejected(s, "facility", "missing location");
  s = planar({{3, 4}});
  s.coords = CoordKind::None;
  s.facility.reset();
  expect_rejected(s, "facility", "locations are required");
  s = planar({{3, 4}});
  s.coords = CoordKind::LatLng;
  s.users[0].location = Point{91, 139};
  expect_rejected(s, "users[0].lat", "must be a latitude in [-90, 90]");
}

TEST(Instance, VisitingRestrictionIsPrecomputed) {
  // SPEC §3: c -> d allowed since |520 - 485| = 35 <= 2 + 5 + 30.
  InstanceSpec s = worked_example_spec();
  EXPECT_TRUE(with_file_matrix(s).arc_allowed(3, 4));
  s.users[3].pickup = 523;  // 38 > 37: forbidden c -> d; d -> c: 38 <= 1 + 5 + 30? no
  const Instance inst = with_file_matrix(s);
  EXPECT_FALSE(inst.arc_allowed(3, 4));
  EXPECT_FALSE(inst.arc_allowed(4, 3));
  EXPECT_TRUE(inst.arc_allowed(0, 4));  // facility arcs are always allowed
  EXPECT_TRUE(inst.arc_allowed(4, 0));
  EXPECT_FALSE(inst.arc_allowed(2, 2));
}

TEST(Instance, RejectsAMatrixOfTheWrongSize) {
  const InstanceSpec s = worked_example_spec();
  expect_error([&] { Instance(s, TravelMatrix(4, std::vector<double>(16, 0.0))); }, "travel matrix",
               "has 4 nodes, expected 5 (the facility, then 4 users)");
}

// The structural guarantee behind "a copy never recomputes": the Instance
// takes its travel times only from the matrix it is given, never from the
// spec's locations or travel_minutes, and a copy carries the same numbers.
TEST(Instance, TravelTimesComeOnlyFromTheGivenMatrix) {
  InstanceSpec s = planar({{3, 4}, {6, 8}});  // Euclidean would give 7.5, 7.5, 15
  s.travel_minutes = std::vector<std::vector<double>>{{0, 1, 1}, {1, 0, 1}, {1, 1, 0}};
  const TravelMatrix given(3, {0, 2, 9, 3, 0, 4, 5, 6, 0});
  const Instance inst(s, given);
  EXPECT_EQ(inst.travel(0, 1), 2);
  EXPECT_EQ(inst.travel(1, 0), 3);
  EXPECT_EQ(inst.travel(0, 2), 9);
  EXPECT_EQ(inst.travel(2, 1), 6);
  EXPECT_EQ(inst.travel_matrix(), given);
  const Instance copy = inst;
  EXPECT_EQ(copy.travel_matrix(), given);
  EXPECT_EQ(copy.spec(), s);  // the spec keeps the file's own travel_minutes untouched
}

TEST(TravelMatrix, AcceptsAFinishedAsymmetricMatrix) {
  const TravelMatrix m(2, {0, 1.5, 2.5, 0});
  EXPECT_EQ(m.nodes(), 2u);
  EXPECT_EQ(m(0, 1), 1.5);
  EXPECT_EQ(m(1, 0), 2.5);
  EXPECT_EQ(m.row_major(), (std::vector<double>{0, 1.5, 2.5, 0}));
}

TEST(TravelMatrix, RejectsBadCellsNamingThem) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  expect_error([&] { TravelMatrix(2, {0, nan, 1, 0}); }, "travel matrix[0][1]", "must be a finite number, got nan");
  expect_error([&] { TravelMatrix(2, {0, 1, inf, 0}); }, "travel matrix[1][0]", "must be a finite number, got inf");
  expect_error([&] { TravelMatrix(2, {0, 1, -2, 0}); }, "travel matrix[1][0]", "must be >= 0, got -2");
  expect_error(
      [&] {
        TravelMatrix(2, {0, 1e300, 2, 0});
      },
      "travel matrix[0][1]", "must be at most 1000000 minutes (nctd's limit), got 1e+300");
  expect_error([&] { TravelMatrix(2, {0, 1, 2, 3}); }, "travel matrix[1][1]", "the diagonal must be 0, got 3");
  expect_error([&] { TravelMatrix(2, {0, 1, 2}); }, "travel matrix", "has 3 entries, expected 2 x 2");
  expect_error([&] { TravelMatrix(0, {}); }, "travel matrix", "at least the facility");
}

TEST(TravelMatrix, FromRowsChecksShapeAndTakesTheDiagonalAsZero) {
  const TravelMatrix m = TravelMatrix::from_rows({{7, 1}, {2, 0}}, 2, "durations");
  EXPECT_EQ(m, TravelMatrix(2, {0, 1, 2, 0}));
  expect_error(
      [] {
        TravelMatrix::from_rows({{0, 1}, {2}}, 2, "durations");
      },
      "durations[1]", "has 1 columns, expected 2");
  expect_error([] { TravelMatrix::from_rows({{0, 1}}, 2, "durations"); }, "durations", "has 1 rows, expected 2");
  expect_error(
      [] {
        TravelMatrix::from_rows({{0, -1}, {1, 0}}, 2, "durations");
      },
      "durations[0][1]", "must be >= 0, got -1");
  expect_error(
      [] {
        TravelMatrix::from_rows({{std::nan(""), 1}, {1, 0}}, 2, "t");
      },
      "t[0][0]",
      "must be a finite number");  // the diagonal is checked before it is dropped
}

}  // namespace
}  // namespace nctd
