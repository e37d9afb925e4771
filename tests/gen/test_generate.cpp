// Generators (SPEC §5): determinism, the paper's attribute ranges, region
// pools, and feasibility of every generated instance.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "core/errors.h"
#include "core/evaluator.h"
#include "gen/attributes.h"
#include "gen/generate.h"
#include "gen/region.h"
#include "gen/town_centroids.h"
#include "io/build_instance.h"
#include "io/travel_providers.h"
#include "search/insertion.h"

namespace nctd::gen {
namespace {

constexpr Family kFamilies[] = {Family::Uniform, Family::MaebashiSim, Family::SakaiSim, Family::Clustered,
                                Family::ValleySim};

GenerateOptions options(Family f, int users, uint64_t seed) {
  GenerateOptions o;
  o.family = f;
  o.users = users;
  o.seed = seed;
  return o;
}

TEST(ParseFamily, KnownNamesRoundTripAndUnknownIsRejected) {
  for (Family f : kFamilies) EXPECT_EQ(parse_family(family_name(f)), f);
  EXPECT_EQ(parse_family("gunma"), std::nullopt);
  EXPECT_EQ(parse_family("Uniform"), std::nullopt);
}

TEST(AttributeLimits, PaperTableAndTheGeneralRule) {
  EXPECT_EQ(attribute_limits(20).vehicles, 5);
  EXPECT_EQ(attribute_limits(30).vehicles, 7);
  EXPECT_EQ(attribute_limits(50).vehicles, 12);
  EXPECT_EQ(attribute_limits(50).max_wheelchair, 10);
  EXPECT_EQ(attribute_limits(30).max_pairs, 6);
  EXPECT_EQ(attribute_limits(10).max_wheelchair, 2);
  EXPECT_EQ(attribute_limits(10).vehicles, 3);  // ceil(10/4)
  EXPECT_EQ(attribute_limits(3).max_pairs, 1);
  EXPECT_EQ(attribute_limits(1).max_pairs, 0);  // no pair among one user
  EXPECT_EQ(attribute_limits(1).vehicles, 1);
}

TEST(Generate, SameSeedSameInstanceDifferentSeedDifferentInstance) {
  for (Family f : kFamilies) {
    const InstanceSpec a = generate(options(f, 20, 7)), b = generate(options(f, 20, 7));
    const InstanceSpec c = generate(options(f, 20, 8));
    EXPECT_EQ(a, b) << family_name(f);
    EXPECT_NE(a.users, c.users) << family_name(f);
  }
}

TEST(Generate, NamesFollowFamilySizeAndSeed) {
  EXPECT_EQ(generate(options(Family::MaebashiSim, 20, 1)).name, "maebashi-sim-20-0001");
  EXPECT_EQ(generate(options(Family::SakaiSim, 30, 42)).name, "sakai-sim-30-0042");
  EXPECT_EQ(generate(options(Family::Uniform, 50, 12345)).name, "uniform-50-12345");
  for (Family f : {Family::MaebashiSim, Family::SakaiSim})
    EXPECT_TRUE(generate(options(f, 20, 3)).name.find("-sim-") != std::string::npos);
}

// Every attribute within the table's ranges, and every instance feasible by
// the evaluator's verdict on the cheapest-insertion plan.
TEST(Generate, AttributeRangesAndFeasibilityForThePaperSizes) {
  for (Family f : kFamilies)
    for (int n : {20, 30, 50}) {
      const AttributeLimits lim = attribute_limits(n);
      for (const InstanceSpec& spec : generate_set(f, n, 5, 100)) {
        SCOPED_TRACE(spec.name);
        ASSERT_EQ(static_cast<int>(spec.users.size()), n);
        EXPECT_EQ(static_cast<int>(spec.vehicles.size()), lim.vehicles);
        const bool planar = f == Family::Uniform || f == Family::Clustered;
        EXPECT_EQ(spec.coords, planar ? CoordKind::Planar : CoordKind::LatLng);
        const int wheel =
            static_cast<int>(std::ranges::count_if(spec.users, [](const UserSpec& u) { return u.wheelchair; }));
        EXPECT_GE(wheel, 1);
        EXPECT_LE(wheel, lim.max_wheelchair);
        EXPECT_GE(static_cast<int>(spec.incompatible.size()), 1);
        EXPECT_LE(static_cast<int>(spec.incompatible.size()), lim.max_pairs);
        std::set<std::pair<std::string, std::string>> pairs(spec.incompatible.begin(), spec.incompatible.end());
        EXPECT_EQ(pairs.size(), spec.incompatible.size());
        int wheel_seats = 0;
        for (const VehicleSpec& v : spec.vehicles) {
          EXPECT_TRUE((v.wheelchair_seats == 0 && v.normal_seats == 5) ||
                      (v.wheelchair_seats == 1 && v.normal_seats == 4) ||
                      (v.wheelchair_seats == 2 && v.normal_seats == 4));
          wheel_seats += v.wheelchair_seats;
        }
        EXPECT_GE(wheel_seats, wheel);
        for (const UserSpec& u : spec.users) {
          ASSERT_TRUE(u.pickup.has_value());
          EXPECT_GE(u.task, u.wheelchair ? 4 : 1);
          EXPECT_LE(u.task, u.wheelchair ? 8 : 5);
          EXPECT_GE(u.arrive_by - *u.pickup, planar ? 40 : 5);
          if (planar) {
            EXPECT_LE(u.arrive_by - *u.pickup, 90);
          }
        }
        const Instance inst = io::build_instance(spec);
        const auto plan = search::construct_cheapest_insertion(inst);
        ASSERT_TRUE(plan.has_value());
        EXPECT_TRUE(evaluate(inst, *plan).feasible);
      }
    }
}

TEST(Generate, UniformHomesAndTimesStayInTheSquareAndHorizon) {
  GenerateOptions o = options(Family::Uniform, 50, 5);
  o.side_km = 7;
  const InstanceSpec spec = generate(o);
  for (const UserSpec& u : spec.users) {
    EXPECT_GE(u.location->a, 0);
    EXPECT_LE(u.location->a, 7);
    EXPECT_GE(u.location->b, 0);
    EXPECT_LE(u.location->b, 7);
    EXPECT_GE(*u.pickup, o.day_start);
    EXPECT_LE(*u.pickup, o.day_start + o.horizon);
  }
}

// Clustered homes stay in the square and lie closer together than uniform
// ones: the mean distance to the nearest other home is well below uniform's.
TEST(Generate, ClusteredHomesStayInTheSquareAndCluster) {
  auto mean_nearest = [](const InstanceSpec& spec) {
    double sum = 0;
    for (const UserSpec& u : spec.users) {
      double best = 1e18;
      for (const UserSpec& v : spec.users)
        if (&u != &v) best = std::min(best, std::hypot(u.location->a - v.location->a, u.location->b - v.location->b));
      sum += best;
    }
    return sum / static_cast<double>(spec.users.size());
  };
  double clustered = 0, uniform = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    GenerateOptions o = options(Family::Clustered, 50, seed);
    o.side_km = 9;
    const InstanceSpec spec = generate(o);
    EXPECT_EQ(spec.name, "clustered-50-" + std::string(seed < 10 ? "000" : "00") + std::to_string(seed));
    for (const UserSpec& u : spec.users) {
      EXPECT_GE(u.location->a, 0);
      EXPECT_LE(u.location->a, 9);
      EXPECT_GE(u.location->b, 0);
      EXPECT_LE(u.location->b, 9);
    }
    clustered += mean_nearest(spec);
    o.family = Family::Uniform;
    uniform += mean_nearest(generate(o));
  }
  EXPECT_LT(clustered, 0.75 * uniform) << clustered / 10 << " vs " << uniform / 10;
}

TEST(Generate, OtherSizesUseTheGeneralRuleAndAVehicleOverride) {
  GenerateOptions o = options(Family::MaebashiSim, 12, 2);
  const InstanceSpec spec = generate(o);
  EXPECT_EQ(spec.vehicles.size(), 3u);
  o.vehicles = 6;
  EXPECT_EQ(generate(o).vehicles.size(), 6u);
}

TEST(Generate, RejectsBadOptionsAndGivesUpClearlyWhenNothingIsFeasible) {
  EXPECT_THROW(generate(options(Family::Uniform, 0, 1)), InputError);
  GenerateOptions o = options(Family::Uniform, 40, 1);
  o.vehicles = 1;  // 40 users cannot share one 5-seat vehicle
  o.max_attempts = 3;
  try {
    generate(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no feasible instance in 3 attempts"), std::string::npos) << e.what();
  }
}

// Found by the issue 8 review: 5000 users and one vehicle took 100 full
// cheapest insertions (about 4 minutes) to give up. The fleet's seats are
// now compared with the users' first, which fails each attempt at once.
TEST(Generate, AFleetWithTooFewSeatsFailsWithoutInsertion) {
  GenerateOptions o = options(Family::Uniform, 3000, 1);
  o.vehicles = 1;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(generate(o), InputError);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("seconds", std::to_string(seconds));
  EXPECT_LT(seconds, 30.0);  // 100 attempts of O(N) each; an insertion alone takes about 1 s at this N
}

// Beyond its pool (153 homes) a region draws every home afresh, with
// replacement from the pool's towns: the homes are new, distinct points in the
// preset's box, timed as the pool's, and distributed like the pool's.
TEST(RegionPool, DaysLargerThanThePoolDrawFreshHomesFromTheSameTowns) {
  const RegionPool& pool = maebashi_pool();
  std::set<std::pair<double, double>> pool_homes;
  double pool_mean_km = 0;
  for (const Home& h : pool.homes) {
    pool_homes.insert({h.location.a, h.location.b});
    pool_mean_km += std::hypot(h.x_km, h.y_km) / static_cast<double>(pool.homes.size());
  }
  const InstanceSpec spec = generate_unchecked(options(Family::MaebashiSim, 600, 1), 1);
  ASSERT_EQ(spec.users.size(), 600u);
  std::set<std::pair<double, double>> homes;
  double mean_km = 0;
  const Point f = *spec.facility;
  for (const UserSpec& u : spec.users) {
    homes.insert({u.location->a, u.location->b});
    EXPECT_FALSE(pool_homes.count({u.location->a, u.location->b})) << u.id;
    // The preset's box (maebashi: 4.6 km west, 7.7 east, 7.2 south, 4.9 north), with a little slack for the frame.
    const double x = (u.location->b - f.b) * 111.32 * std::cos(f.a * M_PI / 180), y = (u.location->a - f.a) * 110.99;
    EXPECT_GE(x, -4.7);
    EXPECT_LE(x, 7.8);
    EXPECT_GE(y, -7.3);
    EXPECT_LE(y, 5.0);
    mean_km += std::hypot(x, y) / 600.0;
    EXPECT_TRUE(u.arrive_by == 540 || u.arrive_by == 570) << u.arrive_by;
    EXPECT_EQ(std::fmod(*u.pickup, 5.0), 0.0) << *u.pickup;
    EXPECT_LT(*u.pickup, u.arrive_by);
  }
  EXPECT_EQ(homes.size(), 600u);  // jittered: no two users share a point
  EXPECT_NEAR(mean_km, pool_mean_km, 0.15 * pool_mean_km);
  // Deterministic by seed, and a different seed gives other homes.
  EXPECT_EQ(generate_unchecked(options(Family::MaebashiSim, 600, 1), 1).users, spec.users);
  EXPECT_NE(generate_unchecked(options(Family::MaebashiSim, 600, 2), 2).users, spec.users);
}

// Instances of a region share homes: the pool is fixed.
TEST(RegionPool, InstancesDrawTheirHomesFromTheFixedPool) {
  const RegionPool& pool = maebashi_pool();
  std::set<std::pair<double, double>> homes;
  for (const Home& h : pool.homes) homes.insert({h.location.a, h.location.b});
  for (uint64_t seed : {1, 2, 3})
    for (const UserSpec& u : generate(options(Family::MaebashiSim, 30, seed)).users)
      EXPECT_TRUE(homes.count({u.location->a, u.location->b})) << u.id;
  EXPECT_EQ(build_pool(maebashi_preset()).homes.size(), pool.homes.size());
  EXPECT_EQ(build_pool(maebashi_preset()).homes[17].location, pool.homes[17].location);
}

struct Extent {
  double west = 0, east = 0, south = 0, north = 0;  // km from the facility, by Karney distances
  int east_of = 0, south_of = 0;
};

Extent measure(const RegionPool& pool) {
  Extent e;
  const Point f = pool.preset->facility;
  for (const Home& h : pool.homes) {
    const double dx = io::point_distance_km(CoordKind::LatLng, {f.a, f.b}, {f.a, h.location.b});
    const double dy = io::point_distance_km(CoordKind::LatLng, {f.a, f.b}, {h.location.a, f.b});
    const bool is_east = h.location.b > f.b, is_south = h.location.a < f.a;
    (is_east ? e.east : e.west) = std::max(is_east ? e.east : e.west, dx);
    (is_south ? e.south : e.north) = std::max(is_south ? e.south : e.north, dy);
    e.east_of += is_east;
    e.south_of += is_south;
  }
  return e;
}

TEST(RegionPool, MaebashiHas153HomesInAbout12By12KmSkewedEastAndSouth) {
  const RegionPool& pool = maebashi_pool();
  ASSERT_EQ(pool.homes.size(), 153u);
  const Extent e = measure(pool);
  const RegionPreset& p = *pool.preset;
  const double slack = 0.05;  // km; the box is enforced in a local frame
  EXPECT_LE(e.west, p.west_km + slack);
  EXPECT_LE(e.east, p.east_km + slack);
  EXPECT_LE(e.south, p.south_km + slack);
  EXPECT_LE(e.north, p.north_km + slack);
  EXPECT_NEAR(e.west + e.east, 12.3, 2.0);
  EXPECT_NEAR(e.south + e.north, 12.1, 2.0);
  EXPECT_GT(e.east_of, 153 * 6 / 10);  // more users east ...
  EXPECT_GT(e.south_of, 153 / 2);      // ... and south of the facility
}

TEST(RegionPool, SakaiHas730HomesWithinAbout18By20Km) {
  const RegionPool& pool = sakai_pool();
  ASSERT_EQ(pool.homes.size(), 730u);
  const Extent e = measure(pool);
  const RegionPreset& p = *pool.preset;
  EXPECT_LE(e.west + e.east, p.west_km + p.east_km + 0.1);
  EXPECT_LE(e.south + e.north, p.south_km + p.north_km + 0.1);
  // Sakai's own towns span about 15.8 x 17.5 km, so the pool is narrower than the box.
  EXPECT_GT(e.west + e.east, 11.0);
  EXPECT_GT(e.south + e.north, 15.0);
  // Concentric: more homes near the facility than far out, per unit area.
  int inner = 0, outer = 0;
  for (const Home& h : pool.homes) {
    const double d = std::hypot(h.x_km, h.y_km);
    inner += d < 4;
    outer += d >= 4 && d < 8;
  }
  EXPECT_GT(inner / (16.0), outer / (64.0 - 16.0));  // densities per pi km^2
  // Nobody lives in a gap.
  for (const Home& h : pool.homes)
    for (const Gap& g : p.gaps)
      EXPECT_GE(io::point_distance_km(CoordKind::LatLng, h.location, {g.lat, g.lng}), g.radius_km * 0.95);
}

TEST(RegionPool, ValleyHomesLieAlongAThinValleyWithThreeProgrammes) {
  const RegionPool& pool = valley_pool();
  ASSERT_EQ(pool.homes.size(), 300u);
  EXPECT_EQ(pool.towns.size(), 56u);  // the invented hamlets, no CSV rows
  const double a = 35 * M_PI / 180;
  double along_lo = 1e9, along_hi = -1e9;
  int off_floor = 0;
  std::set<double> slots;
  for (const Home& h : pool.homes) {
    const double along = h.x_km * std::cos(a) + h.y_km * std::sin(a);
    const double across = -h.x_km * std::sin(a) + h.y_km * std::cos(a);
    along_lo = std::min(along_lo, along);
    along_hi = std::max(along_hi, along);
    // Off the main floor only up the side valley, which branches at 5 km along.
    off_floor += std::fabs(across) > 2.5 && along < 3;
    slots.insert(h.arrival_slot);
    EXPECT_EQ(std::fmod(h.habitual_pickup, 5.0), 0.0);
    EXPECT_LT(h.habitual_pickup, h.arrival_slot);
  }
  EXPECT_GT(along_hi - along_lo, 15.0);  // long ...
  EXPECT_EQ(off_floor, 0);               // ... and thin
  EXPECT_EQ(slots, (std::set<double>{525, 555, 585}));
  EXPECT_EQ(generate(options(Family::ValleySim, 20, 7)).name, "valley-sim-20-0007");
  EXPECT_EQ(parse_family("valley-sim"), Family::ValleySim);
}

TEST(RegionPool, SakaiPickupsSpreadWiderThanMaebashi) {
  auto span = [](const RegionPool& pool) {
    auto [lo, hi] = std::ranges::minmax_element(pool.homes, {}, &Home::habitual_pickup);
    return hi->habitual_pickup - lo->habitual_pickup;
  };
  EXPECT_GT(span(sakai_pool()), span(maebashi_pool()));
  for (const Home& h : sakai_pool().homes) EXPECT_EQ(std::fmod(h.habitual_pickup, 5.0), 0.0);
}

TEST(TownCentroids, EnvironmentVariableOverridesTheDataDir) {
  const std::string compiled = data_dir();
  ::setenv("NCTD_DATA_DIR", "/nonexistent-nctd-data", 1);
  EXPECT_EQ(data_dir(), "/nonexistent-nctd-data");
  EXPECT_THROW(load_town_centroids("Maebashi"), InputError);
  ::unsetenv("NCTD_DATA_DIR");
  EXPECT_EQ(data_dir(), compiled);
  EXPECT_EQ(load_town_centroids("Maebashi").size(), 278u);
  EXPECT_EQ(load_town_centroids("Sakai").size(), 947u);
}

TEST(Generate, HundredInstancesOfFiftyUsersTakeAFewSeconds) {
  const auto start = std::chrono::steady_clock::now();
  const auto set = generate_set(Family::SakaiSim, 50, 100, 1);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(set.size(), 100u);
  EXPECT_LT(seconds, 30.0);  // ~0.4 s in Release, ~4 s under ASan: catches gross regressions only
  std::set<std::string> names;
  for (const auto& s : set) names.insert(s.name);
  EXPECT_EQ(names.size(), 100u);
}

}  // namespace
}  // namespace nctd::gen
