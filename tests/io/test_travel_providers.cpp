// Travel-time providers (SPEC §1): the default provider reproduces bit for bit
// the matrices the Instance computed itself before providers existed
// (recorded at c4130ef), planar and geodesic times against hand-computed and
// published values, the detour factor, the precedence and build_instance's
// choice between the default and a road table.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/errors.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/travel_providers.h"
#include "support/expect_error.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

using nlohmann::json;

std::string source_file(const std::string& name) { return std::string(NCTD_SOURCE_DIR) + "/" + name; }
std::string data(const std::string& name) { return std::string(NCTD_TEST_DATA) + "/" + name; }

InstanceSpec read_spec(const std::string& path) { return parse_instance(parse_json_text(testing::read_file(path))); }

constexpr auto expect_error = &testing::expect_input_error;

InstanceSpec planar(std::vector<Point> homes) { return testing::planar_spec(std::move(homes)); }

// GeographicLib's own test GeodSolve0 (tests/geodtest.c): JFK to Paris CDG on
// WGS84 is 5853226 m, to 0.5 m.
const Point kJfk{40.6, -73.8}, kCdg{49.01666667, 2.55};
constexpr double kJfkCdgKm = 5853.226;

InstanceSpec jfk_to_cdg() {
  InstanceSpec s = planar({kCdg});
  s.coords = CoordKind::LatLng;
  s.facility = kJfk;
  return s;
}

TEST(TravelProviders, DefaultProviderReproducesTheRecordedMatricesBitForBit) {
  const json recorded = parse_json_text(testing::read_file(data("travel_matrices_c4130ef.json")));
  const json& matrices = recorded.at("matrices");
  ASSERT_EQ(matrices.size(), 8u);  // tests/data, tests/data/golden and examples: every instance fixture
  for (const auto& [file, rows] : matrices.items()) {
    SCOPED_TRACE(file);
    const InstanceSpec spec = read_spec(source_file(file));
    validate_spec(spec);
    const TravelMatrix got = default_travel_matrix(spec);
    ASSERT_EQ(got.nodes(), rows.size());
    size_t differing = 0;
    for (size_t r = 0; r < rows.size(); ++r)
      for (size_t c = 0; c < rows.size(); ++c) {
        const double want = rows[r][c].get<double>();
        if (std::bit_cast<uint64_t>(got(r, c)) != std::bit_cast<uint64_t>(want) && differing++ == 0)
          ADD_FAILURE() << "first difference at [" << r << "][" << c << "]: " << got(r, c) << " vs " << want;
      }
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(load_instance(source_file(file)).travel_matrix(), got);  // what every command uses
  }
}

TEST(TravelProviders, PlanarIsEuclideanOverSpeed) {
  InstanceSpec s = planar({{3, 4}, {6, 8}});
  EXPECT_EQ(point_distance_km(CoordKind::Planar, {0, 0}, {3, 4}), 5);
  const TravelMatrix m = planar_travel_matrix(s);
  EXPECT_EQ(m, TravelMatrix(3, {0, 7.5, 15, 7.5, 0, 7.5, 15, 7.5, 0}));  // 5 and 10 km at 40 km/h
  s.params.speed_kmh = 20;
  EXPECT_EQ(planar_travel_matrix(s)(0, 1), 15);
}

TEST(TravelProviders, GeodesicMatchesKarneysPublishedDistance) {
  EXPECT_NEAR(point_distance_km(CoordKind::LatLng, kJfk, kCdg), kJfkCdgKm, 0.0005);
  const TravelMatrix m = geodesic_travel_matrix(jfk_to_cdg());
  EXPECT_NEAR(m(0, 1), kJfkCdgKm / 40 * 60, 0.00075);  // 8779.839 minutes at 40 km/h
  EXPECT_EQ(m(0, 1), m(1, 0));
  EXPECT_EQ(m(0, 0), 0);
}

TEST(TravelProviders, GeodesicSanityAtMaebashiScale) {
  // 0.01 deg of latitude at 36N: the WGS84 meridian arc is ~110.96 km/deg.
  const Point p{36.0, 139.0}, q{36.01, 139.0};
  EXPECT_NEAR(point_distance_km(CoordKind::LatLng, p, q), 1.1096, 0.001);
  EXPECT_NEAR(point_travel_minutes(CoordKind::LatLng, p, q, 40), 1.664, 0.002);
  // Along a parallel the degree shrinks with cos(latitude): ~90.2 km/deg at 36N.
  EXPECT_NEAR(point_distance_km(CoordKind::LatLng, p, {36.0, 139.01}), 0.902, 0.002);
  EXPECT_DOUBLE_EQ(point_distance_km(CoordKind::LatLng, p, q), point_distance_km(CoordKind::LatLng, q, p));
  EXPECT_DOUBLE_EQ(point_distance_km(CoordKind::LatLng, p, p), 0);
}

TEST(TravelProviders, ProvidersRefuseTheWrongKindOfLocation) {
  expect_error([] { geodesic_travel_matrix(planar({{3, 4}})); }, "facility", "needs lat/lng locations");
  expect_error([] { planar_travel_matrix(jfk_to_cdg()); }, "facility", "needs x/y locations");
  expect_error([] { explicit_travel_matrix(planar({{3, 4}})); }, "travel_minutes", "required");
}

TEST(TravelProviders, DetourFactorScalesCrowFliesTimes) {
  const InstanceSpec flat = planar({{3, 4}, {6, 8}}), round = jfk_to_cdg();
  for (const InstanceSpec* s : {&flat, &round}) {
    const TravelMatrix straight = default_travel_matrix(*s), detoured = default_travel_matrix(*s, 1.3);
    for (size_t r = 0; r < straight.nodes(); ++r)
      for (size_t c = 0; c < straight.nodes(); ++c) EXPECT_EQ(detoured(r, c), straight(r, c) * 1.3);
    EXPECT_GT(detoured(0, 1), straight(0, 1));
    EXPECT_EQ(default_travel_matrix(*s, 1), straight);  // 1 changes nothing
  }
  EXPECT_EQ(planar_travel_matrix(flat, 2)(0, 2), 30);
}

TEST(TravelProviders, DetourFactorMustBeFiniteAndAtLeastOne) {
  const InstanceSpec s = planar({{3, 4}});
  expect_error([&] { default_travel_matrix(s, 0.9); }, "detour", "finite factor >= 1");
  expect_error([&] { default_travel_matrix(s, std::nan("")); }, "detour", "finite factor >= 1");
  expect_error([&] { planar_travel_matrix(s, std::numeric_limits<double>::infinity()); }, "detour", ">= 1");
  // It corrects straight lines; a matrix already holds road times.
  expect_error([] { default_travel_matrix(testing::worked_example_spec(), 1.2); }, "detour",
               "not to this day's travel_minutes");
}

TEST(TravelProviders, PrecedenceIsMatrixThenGeodesicThenPlanar) {
  InstanceSpec s = planar({{3, 4}});
  EXPECT_EQ(default_travel_matrix(s), planar_travel_matrix(s));
  s.travel_minutes = std::vector<std::vector<double>>{{4, 1}, {2, 0}};  // wins over the locations
  EXPECT_EQ(default_travel_matrix(s), TravelMatrix(2, {0, 1, 2, 0}));
  EXPECT_EQ(default_travel_matrix(jfk_to_cdg()), geodesic_travel_matrix(jfk_to_cdg()));
  s = planar({{3, 4}});
  s.coords = CoordKind::None;
  expect_error([&] { default_travel_matrix(s); }, "facility", "locations are required");
}

TEST(BuildInstance, UsesTheDefaultProviderOrTheTable) {
  const InstanceSpec s = testing::worked_example_spec();
  EXPECT_EQ(build_instance(s).travel_matrix(), explicit_travel_matrix(s));
  const TravelMatrix road(5, {0, 6, 9, 7, 11, 7, 0, 5, 10, 13, 10, 6, 0, 8, 7, 8, 11, 9, 0, 6, 12, 14, 8, 7, 0});
  TravelOptions with_table;
  with_table.table = road;
  const Instance inst = build_instance(s, with_table);  // the table replaces even the file's matrix
  EXPECT_EQ(inst.travel_matrix(), road);
  EXPECT_EQ(inst.spec(), s);
  EXPECT_EQ(build_instance(planar({{3, 4}}), {std::nullopt, 2}).travel(0, 1), 15);
}

TEST(BuildInstance, RejectsATableOfTheWrongSizeAndADetourWithATable) {
  TravelOptions small;
  small.table = TravelMatrix(2, {0, 1, 1, 0});
  expect_error([&] { build_instance(testing::worked_example_spec(), small); }, "travel table",
               "has 2 nodes, expected 5 (the facility, then 4 users in listed order)");
  TravelOptions both;
  both.table = TravelMatrix(2, {0, 1, 1, 0});
  both.detour = 1.2;
  expect_error([&] { build_instance(planar({{3, 4}}), both); }, "detour", "does not apply to a road-network table");
}

TEST(BuildInstance, ReportsTheSpecsOwnErrorsBeforeAnyProviderRuns) {
  InstanceSpec s = planar({{3, 4}});
  s.users[0].location = Point{3, std::nan("")};
  expect_error([&] { build_instance(s); }, "users[0].y", "must be a finite number in [-100000, 100000] km, got nan");
  s = testing::worked_example_spec();
  (*s.travel_minutes)[2][3] = -1;
  expect_error([&] { build_instance(s); }, "travel_minutes[2][3]", "must be >= 0, got -1");
}

// Coordinates and speed each within their limits can still give a time above
// limits::kMaxMinutes; the derived time is checked and names both locations.
TEST(BuildInstance, ADerivedTravelTimeAboveTheLimitNamesBothNodes) {
  InstanceSpec s = planar({{3, 4}});
  s.params.speed_kmh = 0.001;  // 5 km: 300000 minutes, within the limit
  EXPECT_NO_THROW(build_instance(s));
  TravelOptions detour;
  detour.detour = 4;
  expect_error([&] { build_instance(s, detour); }, "facility -> users[0] (\"u1\")",
               "travel time of 1.2e+06 minutes (5 km at params.speed_kmh 0.001, detour 4) exceeds nctd's limit of "
               "1000000 minutes");
  s = planar({{3, 4}, {100000, 100000}});  // 141421 km: 8.5 million minutes at 1 km/h
  s.params.speed_kmh = 1;
  expect_error([&] { build_instance(s); }, "facility -> users[1] (\"u2\")", "exceeds nctd's limit");
  InstanceSpec geo = planar({kCdg});
  geo.coords = CoordKind::LatLng;
  geo.facility = kJfk;
  geo.params.speed_kmh = 0.001;  // 5853 km at a crawl
  expect_error([&] { build_instance(geo); }, "facility -> users[0] (\"u1\")", "exceeds nctd's limit");
}

// Large days compute their matrix on several threads (over 200,000 pairs): each cell is still the one
// computation of its pair, and a failure is the one a single thread meets first (the lowest row, then column).
TEST(TravelProviders, ALargeMatrixOnThreadsIsEveryPairsOwnTimeAndFailsAtTheFirstPair) {
  InstanceSpec s;
  s.coords = CoordKind::LatLng;
  s.facility = Point{36.39, 139.06};
  Rng rng(7);
  for (int i = 0; i < 700; ++i) {  // 245,350 pairs
    UserSpec u;
    u.id = "u" + std::to_string(i);
    u.location = Point{36.39 + rng.uniform_real(-0.1, 0.1), 139.06 + rng.uniform_real(-0.1, 0.1)};
    s.users.push_back(u);
  }
  const TravelMatrix m = geodesic_travel_matrix(s, 1.0, /*threads=*/3);  // threads also on a one-core host
  EXPECT_EQ(m, geodesic_travel_matrix(s, 1.0, 1));
  auto at = [&](size_t node) { return node == 0 ? *s.facility : *s.users[node - 1].location; };
  for (size_t r = 0; r < m.nodes(); r += 37)
    for (size_t c = 0; c < m.nodes(); c += 1) {
      const size_t lo = std::min(r, c), hi = std::max(r, c);
      const double want = r == c ? 0 : point_travel_minutes(CoordKind::LatLng, at(lo), at(hi), s.params.speed_kmh);
      ASSERT_EQ(m(r, c), want) << r << " -> " << c;
    }
  // Two far-away users: the first failing pair in row order is named, as on one thread.
  s.users[500].location = Point{-36.39, -40.94};
  s.users[100].location = Point{-36.39, -40.94};
  s.params.speed_kmh = 0.5;
  for (unsigned threads : {1u, 3u}) {
    expect_error([&] { geodesic_travel_matrix(s, 1.0, threads); }, "facility -> users[100] (\"u100\")",
                 "exceeds nctd's limit");
  }
}

TEST(LoadInstance, TableAndDetourOptions) {
  const std::string day = data("worked_example.json");
  LoadOptions csv;
  csv.travel_table = data("worked_example_travel.csv");
  const Instance inst = load_instance(day, csv);
  EXPECT_EQ(inst.travel(0, 1), 6);
  EXPECT_EQ(inst.travel(1, 0), 7);
  LoadOptions osrm;
  osrm.travel_table = source_file("examples/worked-example.osrm-table.json");
  EXPECT_EQ(load_instance(day, osrm).travel_matrix(), load_instance(day).travel_matrix());  // seconds / 60

  LoadOptions wrong_size;
  wrong_size.travel_table = osrm.travel_table;
  expect_error([&] { load_instance(data("planar_small.json"), wrong_size); }, osrm.travel_table,
               "OSRM travel table is 5 x 5; this day needs 4 x 4 (the facility, then its 3 users");
  LoadOptions detour;
  detour.detour = 1.25;
  expect_error([&] { load_instance(day, detour); }, "detour", "not to this day's travel_minutes (in " + day + ")");
  EXPECT_EQ(load_instance(data("planar_small.json"), detour).travel_matrix(),
            default_travel_matrix(read_spec(data("planar_small.json")), 1.25));
  detour.travel_table = csv.travel_table;
  expect_error([&] { load_instance(day, detour); }, "detour", "does not apply to a road-network table");
}

}  // namespace
}  // namespace nctd::io
