// The generator figures of docs/GENERATORS.md ("Measured pool extents" and
// "Measured"): each region pool's extent (Karney distances from the facility
// along the two axes), homes east / south of the facility and the pickup
// range; per family and N = 20/30/50, how many of the first draws of seeds
// 1..100 are feasible and how many the first insertion strategy solves; the
// time of generate_set(family, 50, 100, 1).
// Usage: ./build/bench/bench_generators
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/evaluator.h"
#include "gen/generate.h"
#include "gen/region.h"
#include "io/build_instance.h"
#include "io/travel_providers.h"
#include "search/insertion.h"

namespace {

using namespace nctd;
using namespace nctd::gen;

void print_pool(const RegionPool& pool) {
  const Point f = pool.preset->facility;
  double west = 0, east = 0, south = 0, north = 0;
  int east_of = 0, south_of = 0;
  double first_pickup = 1e9, last_pickup = -1e9;
  for (const Home& h : pool.homes) {
    const double dx = io::point_distance_km(CoordKind::LatLng, {f.a, f.b}, {f.a, h.location.b});
    const double dy = io::point_distance_km(CoordKind::LatLng, {f.a, f.b}, {h.location.a, f.b});
    const bool is_east = h.location.b > f.b, is_south = h.location.a < f.a;
    (is_east ? east : west) = std::max(is_east ? east : west, dx);
    (is_south ? south : north) = std::max(is_south ? south : north, dy);
    east_of += is_east;
    south_of += is_south;
    first_pickup = std::min(first_pickup, h.habitual_pickup);
    last_pickup = std::max(last_pickup, h.habitual_pickup);
  }
  std::printf(
      "%s: %zu homes, %.1f km E-W x %.1f km N-S, %d east and %d south of the facility, pickups %02d:%02d-%02d:%02d\n",
      pool.preset->name.c_str(), pool.homes.size(), west + east, south + north, east_of, south_of,
      static_cast<int>(first_pickup) / 60, static_cast<int>(first_pickup) % 60, static_cast<int>(last_pickup) / 60,
      static_cast<int>(last_pickup) % 60);
}

}  // namespace

int main() {
  // First, so that the one-off pool builds count, as they do for a user.
  for (Family family : {Family::Uniform, Family::MaebashiSim, Family::SakaiSim}) {
    const auto start = std::chrono::steady_clock::now();
    const auto set = generate_set(family, 50, 100, 1);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("generate_set(%s, 50, 100, 1): %zu instances in %.2f s\n", std::string(family_name(family)).c_str(),
                set.size(), seconds);
  }
  print_pool(maebashi_pool());
  print_pool(sakai_pool());
  for (Family family : {Family::Uniform, Family::MaebashiSim, Family::SakaiSim})
    for (int users : {20, 30, 50}) {
      int feasible = 0, first_strategy = 0;
      for (uint64_t seed = 1; seed <= 100; ++seed) {
        GenerateOptions o;
        o.family = family;
        o.users = users;
        o.seed = seed;
        const Instance inst = io::build_instance(generate_unchecked(o, seed));
        const auto plan = search::construct_cheapest_insertion(inst);
        if (!plan || !evaluate(inst, *plan).feasible) continue;
        ++feasible;
        first_strategy += plan->stats.at("strategy") == 1;
      }
      std::printf("%s N=%d: first draw feasible %d%%, by the first strategy (TS order) %d\n",
                  std::string(family_name(family)).c_str(), users, feasible, first_strategy);
    }
  return 0;
}
