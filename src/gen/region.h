#pragma once
// Region presets (SPEC §5): a fixed, seeded pool of simulated homes around a
// facility, standing in for the paper's private Gunma (Maebashi) and Osaka
// (Sakai) records. Each home is a town centroid from the bundled CSV plus a
// small jitter; towns are weighted by a density of the preset so that homes
// are uneven (Maebashi: more users east and south of the facility; Sakai:
// concentric around the facility, with gaps at large parks).
//
// Pickup times follow the way a facility plans its runs: each home belongs to
// one of the facility's arrival slots (its habitual programme start; a peaked
// choice), and its habitual pickup time is the slot minus beta, minus the
// drive to the facility, minus a ride slack (time spent collecting others
// after this home), floored to 5 minutes. So times are peaked around each
// slot, spread by distance, and far homes are picked up earlier, as in real
// schedules. The slot is the home's arrive_by.
#include <cstdint>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/rng.h"

namespace nctd::gen {

struct ArrivalSlot {
  double time;    // minutes since midnight
  double weight;  // share of homes
};

// A disc (centre lat/lng, radius km) where nobody lives, e.g. a large park.
struct Gap {
  double lat, lng, radius_km;
};

struct TownCentroid;

struct RegionPreset {
  std::string name;  // instance name prefix, e.g. "maebashi-sim"
  std::string city;  // rows of the centroid CSV (unless synthetic_towns)
  // An invented region's settlements, instead of the CSV's rows of `city`
  // (valley-sim: a geometry no bundled city has, held out from training).
  std::vector<TownCentroid> (*synthetic_towns)() = nullptr;
  Point facility;  // lat, lng
  // Box of homes, km from the facility (east = +x, north = +y).
  double west_km, east_km, south_km, north_km;
  int pool_size;
  uint64_t pool_seed;
  double jitter_km;  // standard deviation of the jitter around a centroid
  // Relative density of homes at (x, y) km from the facility (before gaps).
  double (*density)(double x_km, double y_km);
  std::vector<Gap> gaps;
  std::vector<ArrivalSlot> slots;
  double ride_slack_min, ride_slack_max;  // minutes, see the header comment
};

struct Home {
  Point location;              // lat, lng
  double x_km = 0, y_km = 0;   // east / north of the facility (local frame)
  double habitual_pickup = 0;  // TS, minutes since midnight
  double arrival_slot = 0;     // TG, minutes since midnight
  std::string town;
};

struct RegionPool {
  const RegionPreset* preset = nullptr;
  std::vector<Home> homes;
  // The habitable towns and their drawing weights (density times the town
  // factor) the homes were drawn from: draw_home draws more of the same.
  std::vector<Point> towns;  // centroids, lat/lng
  std::vector<std::string> town_names;
  std::vector<double> weights;
};

const RegionPreset& maebashi_preset();
const RegionPreset& sakai_preset();
const RegionPreset& valley_preset();

// Builds the pool of a preset (deterministic: preset.pool_seed). Reads the
// centroid CSV; throws InputError when it cannot.
RegionPool build_pool(const RegionPreset& preset);

// One more home from the pool's distribution: a town drawn with replacement by
// its weight, its centroid jittered (normal, preset.jitter_km each way,
// redrawn while outside the box or in a gap), an arrival slot and a pickup
// time as in the header. The pool's own homes are draws of this kind, so days
// larger than the pool (generate() beyond pool_size) are distributed alike.
Home draw_home(const RegionPool& pool, Rng& rng);

// The pool of each preset, built once per process on first use.
const RegionPool& maebashi_pool();
const RegionPool& sakai_pool();
const RegionPool& valley_pool();

}  // namespace nctd::gen
