#include "gen/generate.h"

#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "core/rng.h"
#include "gen/attributes.h"
#include "gen/region.h"
#include "io/build_instance.h"
#include "search/insertion.h"

namespace nctd::gen {

namespace {

std::string user_id(int i, int n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "u%0*d", n < 100 ? 2 : n < 1000 ? 3 : 6, i);
  return buf;
}

const RegionPool& pool_of(Family family) {
  switch (family) {
    case Family::MaebashiSim:
      return maebashi_pool();
    case Family::ValleySim:
      return valley_pool();
    default:
      return sakai_pool();
  }
}

bool planar(Family f) { return f == Family::Uniform || f == Family::Clustered; }

// Locations and times of the uniform and clustered families.
void place_planar(Rng& rng, const GenerateOptions& opt, InstanceSpec& spec) {
  spec.coords = CoordKind::Planar;
  spec.facility = Point{rng.uniform_real(0, opt.side_km), rng.uniform_real(0, opt.side_km)};
  std::vector<Point> centres;
  if (opt.family == Family::Clustered) {
    const int count = std::max(2, std::min(8, opt.users / 10));
    for (int c = 0; c < count; ++c)
      centres.push_back(Point{rng.uniform_real(0, opt.side_km), rng.uniform_real(0, opt.side_km)});
  }
  const double sd = opt.side_km / 12;
  auto clamp = [&](double v) { return std::min(std::max(v, 0.0), opt.side_km); };
  for (UserSpec& u : spec.users) {
    if (centres.empty()) {
      u.location = Point{rng.uniform_real(0, opt.side_km), rng.uniform_real(0, opt.side_km)};
    } else {
      const Point& c = centres[static_cast<size_t>(rng.uniform_int(0, static_cast<int>(centres.size()) - 1))];
      const double dx = rng.normal(0, sd), dy = rng.normal(0, sd);
      u.location = Point{clamp(c.a + dx), clamp(c.b + dy)};
    }
    u.pickup = std::round(rng.uniform_real(opt.day_start, opt.day_start + opt.horizon));
    u.arrive_by = *u.pickup + rng.uniform_int(40, 90);
  }
}

// Locations and times of a region preset: N distinct homes of the pool, or,
// for a day larger than the pool, N fresh homes drawn with replacement from the
// pool's towns (draw_home: the distribution the pool itself was drawn from).
void place_region(Rng& rng, const RegionPool& pool, InstanceSpec& spec) {
  spec.coords = CoordKind::LatLng;
  spec.facility = pool.preset->facility;
  auto place = [&](UserSpec& u, const Home& h) {
    u.location = h.location;
    u.pickup = h.habitual_pickup;
    u.arrive_by = h.arrival_slot;
  };
  if (spec.users.size() > pool.homes.size()) {
    for (UserSpec& u : spec.users) place(u, draw_home(pool, rng));
    return;
  }
  std::vector<int> homes(pool.homes.size());
  std::iota(homes.begin(), homes.end(), 0);
  for (size_t i = 0; i < spec.users.size(); ++i) {  // partial Fisher-Yates
    std::swap(homes[i],
              homes[static_cast<size_t>(rng.uniform_int(static_cast<int>(i), static_cast<int>(homes.size()) - 1))]);
    place(spec.users[i], pool.homes[homes[i]]);
  }
}

void check_options(const GenerateOptions& opt) {
  if (opt.users < 1) throw InputError("users", "must be at least 1");
  if (opt.users > limits::kMaxUsers)
    throw InputError("users", "must be at most " + std::to_string(limits::kMaxUsers) + " (nctd's limit), got " +
                                  std::to_string(opt.users));
  if (opt.vehicles && *opt.vehicles < 1) throw InputError("vehicles", "must be at least 1");
  if (opt.max_attempts < 1) throw InputError("max_attempts", "must be at least 1");
  if (planar(opt.family)) {
    if (!(opt.side_km > 0 && opt.side_km <= limits::kMaxPlanarKm))
      throw InputError("side_km", "must be positive and at most " + detail::fmtnum(limits::kMaxPlanarKm) + " km");
    if (!(opt.horizon > 0)) throw InputError("horizon", "must be positive");
  }
}

}  // namespace

std::string instance_name(Family family, int users, uint64_t seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-%d-%04llu", users, static_cast<unsigned long long>(seed));
  return std::string(family_name(family)) + buf;
}

std::optional<Family> parse_family(std::string_view name) {
  if (name == "uniform") return Family::Uniform;
  if (name == "maebashi-sim") return Family::MaebashiSim;
  if (name == "sakai-sim") return Family::SakaiSim;
  if (name == "clustered") return Family::Clustered;
  if (name == "valley-sim") return Family::ValleySim;
  return std::nullopt;
}

std::string_view family_name(Family family) {
  switch (family) {
    case Family::Uniform:
      return "uniform";
    case Family::MaebashiSim:
      return "maebashi-sim";
    case Family::SakaiSim:
      return "sakai-sim";
    case Family::Clustered:
      return "clustered";
    case Family::ValleySim:
      return "valley-sim";
  }
  return "unknown";
}

InstanceSpec generate_unchecked(const GenerateOptions& opt, uint64_t attempt_seed) {
  check_options(opt);
  Rng rng(attempt_seed);
  const AttributeLimits limits = attribute_limits(opt.users);
  InstanceSpec spec;
  spec.name = instance_name(opt.family, opt.users, opt.seed);
  spec.users.resize(static_cast<size_t>(opt.users));
  for (int i = 0; i < opt.users; ++i) spec.users[i].id = user_id(i + 1, opt.users);
  if (planar(opt.family))
    place_planar(rng, opt, spec);
  else
    place_region(rng, pool_of(opt.family), spec);
  assign_wheelchairs_and_tasks(rng, spec.users, limits.max_wheelchair);
  spec.incompatible = draw_incompatible_pairs(rng, spec.users, limits.max_pairs);
  spec.vehicles = draw_fleet(rng, opt.vehicles.value_or(limits.vehicles), spec.users);
  return spec;
}

// A necessary condition, checked first because it is cheap: the fleet's
// seats of each kind cover what the users need. Without it a fleet far too
// small cost a whole cheapest insertion per attempt (N = 5000 with one
// vehicle: 100 attempts in about 4 minutes).
bool seats_suffice(const InstanceSpec& spec) {
  int64_t need_wheelchair = 0, need_normal = 0, have_wheelchair = 0, have_normal = 0;
  for (const UserSpec& u : spec.users) (u.wheelchair ? need_wheelchair : need_normal) += u.seats;
  for (const VehicleSpec& v : spec.vehicles) {
    have_wheelchair += v.wheelchair_seats;
    have_normal += v.normal_seats;
  }
  return need_wheelchair <= have_wheelchair && need_normal <= have_normal;
}

bool proven_feasible(const InstanceSpec& spec) {
  if (!seats_suffice(spec)) return false;
  const Instance inst = io::build_instance(spec);
  const auto plan = search::construct_cheapest_insertion(inst);
  return plan && evaluate(inst, *plan).feasible;
}

InstanceSpec generate(const GenerateOptions& opt) {
  for (int attempt = 0; attempt < opt.max_attempts; ++attempt) {
    const uint64_t seed = attempt == 0 ? opt.seed : derived_seed(opt.seed, static_cast<uint64_t>(attempt));
    InstanceSpec spec = generate_unchecked(opt, seed);
    if (proven_feasible(spec)) return spec;
  }
  throw InputError(
      "generate",
      instance_name(opt.family, opt.users, opt.seed) + ": no feasible instance in " + std::to_string(opt.max_attempts) +
          " attempts (too few seats in the fleet, or the cheapest insertion found no plan); try more vehicles");
}

std::vector<InstanceSpec> generate_set(Family family, int users, int count, uint64_t first_seed) {
  std::vector<InstanceSpec> set;
  GenerateOptions opt;
  opt.family = family;
  opt.users = users;
  for (int i = 0; i < count; ++i) {
    opt.seed = first_seed + static_cast<uint64_t>(i);
    set.push_back(generate(opt));
  }
  return set;
}

}  // namespace nctd::gen
