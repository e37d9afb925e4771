#include "gen/region.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/params.h"
#include "core/rng.h"
#include "gen/town_centroids.h"
#include "io/travel_providers.h"

namespace nctd::gen {

namespace {

// Equirectangular frame around the facility, scaled by the true (Karney)
// length of a degree there; exact enough over 20 km for placing homes.
struct LocalFrame {
  Point origin;
  double km_per_deg_lat, km_per_deg_lng;
  explicit LocalFrame(Point o)
      : origin(o),
        km_per_deg_lat(io::point_distance_km(CoordKind::LatLng, {o.a - 0.5, o.b}, {o.a + 0.5, o.b})),
        km_per_deg_lng(io::point_distance_km(CoordKind::LatLng, {o.a, o.b - 0.5}, {o.a, o.b + 0.5})) {}
  double x(Point p) const { return (p.b - origin.b) * km_per_deg_lng; }
  double y(Point p) const { return (p.a - origin.a) * km_per_deg_lat; }
  Point at(double x_km, double y_km) const {
    return {origin.a + y_km / km_per_deg_lat, origin.b + x_km / km_per_deg_lng};
  }
};

bool in_box(const RegionPreset& p, double x, double y) {
  return x >= -p.west_km && x <= p.east_km && y >= -p.south_km && y <= p.north_km;
}

bool in_gap(const RegionPreset& p, const LocalFrame& frame, double x, double y) {
  return std::ranges::any_of(p.gaps, [&](const Gap& g) {
    const Point c{g.lat, g.lng};
    return std::hypot(x - frame.x(c), y - frame.y(c)) < g.radius_km;
  });
}

bool habitable(const RegionPreset& p, const LocalFrame& frame, double x, double y) {
  return in_box(p, x, y) && !in_gap(p, frame, x, y);
}

// Maebashi: density falls with distance from the facility but rises towards
// the east and the south (the paper: more users east and south).
double maebashi_density(double x, double y) {
  return std::exp(-std::hypot(x, y) / 12.0) * (1 + 0.25 * std::max(0.0, x)) * (1 + 0.4 * std::max(0.0, -y));
}

// Sakai: concentric around the facility.
double sakai_density(double x, double y) { return std::exp(-std::hypot(x, y) / 9.0); }

// valley-sim: settlements strung along a valley floor.
constexpr double kValleyAxisDeg = 35;  // the main valley runs towards the north-east
Point valley_facility() { return {36.5520, 139.1880}; }

// The valley's hamlets: 42 on the main floor (axis -6..16 km from the
// facility, within 1.4 km of the river) and 14 up a side valley branching
// north-north-west at 5 km, drawn once from a fixed seed. Invented, not
// surveyed: a long, thin geometry that no bundled city has, so that a model
// trained on the others meets it for the first time.
std::vector<TownCentroid> valley_hamlets() {
  const LocalFrame frame(valley_facility());
  Rng rng(42001);
  const double a = kValleyAxisDeg * M_PI / 180;
  const double ux = std::cos(a), uy = std::sin(a);  // along the valley
  std::vector<TownCentroid> towns;
  auto add = [&](double x, double y) {
    const Point p = frame.at(x, y);
    char name[24];
    std::snprintf(name, sizeof name, "hamlet-%02zu", towns.size() + 1);
    towns.push_back({"valley-sim", "", name, p.a, p.b});
  };
  for (int i = 0; i < 42; ++i) {
    const double t = rng.uniform_real(-6, 16), off = rng.uniform_real(-1.4, 1.4);
    add(t * ux - off * uy, t * uy + off * ux);
  }
  const double bx = 5 * ux, by = 5 * uy, sx = -0.30, sy = 0.954;  // the side valley's direction
  for (int i = 0; i < 14; ++i) {
    const double t = rng.uniform_real(0.5, 6), off = rng.uniform_real(-0.6, 0.6);
    add(bx + t * sx - off * sy, by + t * sy + off * sx);
  }
  return towns;
}

// More homes near the facility and the valley mouth, fewer up the valley.
double valley_density(double x, double y) {
  const double a = kValleyAxisDeg * M_PI / 180;
  const double along = x * std::cos(a) + y * std::sin(a);
  return std::exp(-std::fabs(along) / 8.0);
}

Home make_home(const RegionPreset& p, const LocalFrame& frame, Point centroid, const std::string& town, Rng& rng) {
  double x = frame.x(centroid), y = frame.y(centroid);
  for (int tries = 0; tries < 20; ++tries) {  // jitter, but stay habitable
    const double jx = x + rng.normal(0, p.jitter_km), jy = y + rng.normal(0, p.jitter_km);
    if (habitable(p, frame, jx, jy)) {
      x = jx;
      y = jy;
      break;
    }
  }
  Home h;
  h.location = frame.at(x, y);
  h.x_km = x;
  h.y_km = y;
  h.town = town;
  // Arrival slot, then the pickup time that lets a run reach it (header).
  std::vector<double> weights;
  for (const ArrivalSlot& s : p.slots) weights.push_back(s.weight);
  const size_t slot = rng.weighted_index(weights);
  h.arrival_slot = p.slots[slot].time;
  const Params defaults;
  const double drive = io::point_travel_minutes(CoordKind::LatLng, h.location, p.facility, defaults.speed_kmh);
  const double slack = rng.uniform_real(p.ride_slack_min, p.ride_slack_max);
  h.habitual_pickup = 5 * std::floor((h.arrival_slot - defaults.beta - drive - slack) / 5);
  return h;
}

}  // namespace

const RegionPreset& maebashi_preset() {
  // Facility near Maebashi city hall; box 12.3 km E-W x 12.1 km N-S reaching
  // further east and south (the paper's extents and skew).
  static const RegionPreset preset{
      .name = "maebashi-sim",
      .city = "Maebashi",
      .facility = {36.3895, 139.0634},
      .west_km = 4.6,
      .east_km = 7.7,
      .south_km = 7.2,
      .north_km = 4.9,
      .pool_size = 153,
      .pool_seed = 153001,
      .jitter_km = 0.15,
      .density = maebashi_density,
      .gaps = {},
      // Two programmes (09:00, 09:30); pickups 08:05-09:20.
      .slots = {{540, 0.6}, {570, 0.4}},
      .ride_slack_min = 0,
      .ride_slack_max = 35,
  };
  return preset;
}

const RegionPreset& sakai_preset() {
  // Facility near the geometric centre of Sakai (Naka/Nishi ward border); box
  // 18.5 km E-W x 19.9 km N-S centred on it. Gaps: approximate discs at the
  // Mozu kofun group / Daisen park, Oizumi ryokuchi, the coastal industrial
  // belt and the Harvest-no-oka area (simulation, not survey data).
  static const RegionPreset preset{
      .name = "sakai-sim",
      .city = "Sakai",
      .facility = {34.5230, 135.4970},
      .west_km = 9.25,
      .east_km = 9.25,
      .south_km = 9.95,
      .north_km = 9.95,
      .pool_size = 730,
      .pool_seed = 730001,
      .jitter_km = 0.2,
      .density = sakai_density,
      .gaps = {{34.5640, 135.4870, 1.0}, {34.5660, 135.5370, 0.8}, {34.5550, 135.4300, 1.8}, {34.4380, 135.5330, 0.9}},
      // Two programmes an hour apart (09:00, 10:00) and a longer ride slack:
      // a wider day (pickups 07:50-09:50) with two broad peaks.
      .slots = {{540, 0.5}, {600, 0.5}},
      .ride_slack_min = 0,
      .ride_slack_max = 50,
  };
  return preset;
}

const RegionPreset& valley_preset() {
  // An invented valley town (issue 33's held-out region): the facility at the
  // valley's lower third, homes along a 22 km floor and a side valley; three
  // programmes half an hour apart (08:45, 09:15, 09:45), unlike both cities.
  static const RegionPreset preset{
      .name = "valley-sim",
      .city = "",
      .synthetic_towns = valley_hamlets,
      .facility = valley_facility(),
      .west_km = 6.5,
      .east_km = 14.5,
      .south_km = 5,
      .north_km = 10.5,
      .pool_size = 300,
      .pool_seed = 300001,
      .jitter_km = 0.25,
      .density = valley_density,
      .gaps = {},
      .slots = {{525, 0.3}, {555, 0.4}, {585, 0.3}},
      .ride_slack_min = 0,
      .ride_slack_max = 40,
  };
  return preset;
}

RegionPool build_pool(const RegionPreset& preset) {
  const LocalFrame frame(preset.facility);
  Rng rng(preset.pool_seed);
  std::vector<TownCentroid> towns;
  std::vector<double> weights;
  for (TownCentroid& t : preset.synthetic_towns ? preset.synthetic_towns() : load_town_centroids(preset.city)) {
    const Point c{t.lat, t.lng};
    const double x = frame.x(c), y = frame.y(c);
    if (!habitable(preset, frame, x, y)) continue;
    // Lognormal town factor: neighbouring towns differ, as real ones do.
    weights.push_back(preset.density(x, y) * std::exp(rng.normal(0, 0.5)));
    towns.push_back(std::move(t));
  }
  RegionPool pool{&preset, {}, {}, {}, std::move(weights)};
  for (const TownCentroid& t : towns) {
    pool.towns.push_back(Point{t.lat, t.lng});
    pool.town_names.push_back(t.town);
  }
  pool.homes.reserve(static_cast<size_t>(preset.pool_size));
  for (int i = 0; i < preset.pool_size; ++i) pool.homes.push_back(draw_home(pool, rng));
  return pool;
}

Home draw_home(const RegionPool& pool, Rng& rng) {
  const LocalFrame frame(pool.preset->facility);
  const size_t t = rng.weighted_index(pool.weights);
  return make_home(*pool.preset, frame, pool.towns[t], pool.town_names[t], rng);
}

const RegionPool& maebashi_pool() {
  static const RegionPool pool = build_pool(maebashi_preset());
  return pool;
}

const RegionPool& sakai_pool() {
  static const RegionPool pool = build_pool(sakai_preset());
  return pool;
}

const RegionPool& valley_pool() {
  static const RegionPool pool = build_pool(valley_preset());
  return pool;
}

}  // namespace nctd::gen
