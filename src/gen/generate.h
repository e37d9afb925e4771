#pragma once
// Reproducible instance generators (SPEC §5). Every generated instance is
// feasible: construct_cheapest_insertion finds a plan that nctd::evaluate
// calls feasible, or the instance is regenerated (see generate()).
//
// Families (attribute choices in gen/attributes.h and docs/GENERATORS.md):
//   uniform       planar x/y km; facility and homes uniform in a side_km
//                 square; requested times uniform over [day_start,
//                 day_start + horizon] (whole minutes); arrive_by = TS + a
//                 uniform whole-minute slack in [40, 90].
//   clustered     as uniform, but the homes lie around max(2, min(8, N / 10))
//                 centres uniform in the square: normal with sd side_km / 12
//                 each way, clamped to the square (AMDKD's "cluster"
//                 distribution, Bi et al. 2022); the facility is uniform.
//   maebashi-sim  lat/lng; N homes sampled without replacement from the fixed
//   sakai-sim     pool of the region (gen/region.h); TS and arrive_by are the
//                 home's habitual pickup time and arrival slot. Beyond the
//                 pool's size, N fresh homes drawn like the pool's
//                 (gen::draw_home: towns with replacement, jittered).
//   valley-sim    as the region presets, on an invented valley town (56
//                 hamlets along a 22 km valley floor and a side valley, three
//                 programmes): the held-out region of issue 33, in no
//                 training set.
// Names: "<family>-<N>-<seed, 4 digits>", e.g. maebashi-sim-20-0001 (the
// requested seed, also when a derived seed produced the instance).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/instance.h"

namespace nctd::gen {

enum class Family { Uniform, MaebashiSim, SakaiSim, Clustered, ValleySim };

// "uniform", "maebashi-sim", "sakai-sim", "clustered", "valley-sim".
// kFamilyNames lists them for help texts and errors.
inline constexpr const char* kFamilyNames = "uniform, clustered, maebashi-sim, sakai-sim, valley-sim";
std::optional<Family> parse_family(std::string_view name);
std::string_view family_name(Family family);

struct GenerateOptions {
  Family family = Family::Uniform;
  int users = 20;
  uint64_t seed = 1;
  std::optional<int> vehicles;  // default: attribute_limits(users).vehicles
  double side_km = 12;          // uniform and clustered only
  double day_start = 480;       // uniform and clustered only: 08:00
  double horizon = 120;         // uniform and clustered only: requested times up to 10:00
  // Attempts (the seed, then derived seeds) before generate() gives up.
  int max_attempts = 100;
};

// Deterministic by options. Attempt a uses the seed itself (a = 0) or
// derived_seed(seed, a); the first instance whose cheapest-insertion plan is
// feasible is returned. Throws InputError for bad options (users < 1 or above
// limits::kMaxUsers, vehicles < 1, side_km
// <= 0 or above limits::kMaxPlanarKm, horizon <= 0) and when
// max_attempts instances in a row are infeasible (too few vehicles).
InstanceSpec generate(const GenerateOptions& options);

// count instances; instance i uses seed first_seed + i.
std::vector<InstanceSpec> generate_set(Family family, int users, int count, uint64_t first_seed);

// "<family>-<N>-<seed, 4+ digits>": the name generate() gives the instance,
// known before it is generated (the CLI checks its output files first).
std::string instance_name(Family family, int users, uint64_t seed);

// One attempt, without the feasibility check (for tests and measurements).
InstanceSpec generate_unchecked(const GenerateOptions& options, uint64_t attempt_seed);

// Whether construct_cheapest_insertion finds a feasible plan.
bool proven_feasible(const InstanceSpec& spec);

}  // namespace nctd::gen
