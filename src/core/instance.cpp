#include "core/instance.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/clock.h"
#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "core/param_fields.h"
#include "core/route_rules.h"
#include "core/tolerance.h"
#include "core/utf8.h"

namespace nctd {

namespace {

std::string at(const char* list, size_t i, const char* field = nullptr) {
  std::string s = std::string(list) + "[" + std::to_string(i) + "]";
  if (field) s += std::string(".") + field;
  return s;
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A time or duration in minutes: finite, >= 0 and within limits::kMaxMinutes.
void require_minutes(double v, const std::string& path) { require_within(v, Bound::Minutes, path); }

void require_planar_km(double v, const std::string& path) {
  if (!std::isfinite(v) || std::fabs(v) > limits::kMaxPlanarKm)
    throw InputError(path, "must be a finite number in " +
                               limits::range_text(-limits::kMaxPlanarKm, limits::kMaxPlanarKm, "km") + ", got " +
                               num(v));
}

void validate_point(CoordKind kind, const Point& p, const std::string& path) {
  if (kind == CoordKind::LatLng) {
    if (!std::isfinite(p.a) || p.a < -90 || p.a > 90)
      throw InputError(path + ".lat", "must be a latitude in [-90, 90], got " + num(p.a));
    if (!std::isfinite(p.b) || p.b < -180 || p.b > 180)
      throw InputError(path + ".lng", "must be a longitude in [-180, 180], got " + num(p.b));
  } else {
    require_planar_km(p.a, path + ".x");
    require_planar_km(p.b, path + ".y");
  }
}

}  // namespace

void validate_spec(const InstanceSpec& s) {
  const size_t n = s.users.size();
  if (n == 0) throw InputError("users", "must list at least one user");
  if (n > static_cast<size_t>(limits::kMaxUsers))
    throw InputError("users", "lists " + std::to_string(n) + " users; at most " + std::to_string(limits::kMaxUsers) +
                                  " per day (nctd's limit: the day's travel matrix has (N+1)^2 entries)");
  if (s.vehicles.empty()) throw InputError("vehicles", "must list at least one vehicle");
  validate_params(s.params);
  if (s.params.max_trips > 1 && s.direction == Direction::Dropoff)
    throw InputError("params.max_trips",
                     "second trips are planned on pick-up days only (docs/PROBLEM.md, "
                     "\"Multi-trip\"); a drop-off day makes one trip per vehicle");
  // Text from other sources than JSON (CSV, VRPTW files, options) must be UTF-8 too: every output is JSON,
  // whose writer throws on other bytes. (The importers check first, naming file and line; this is the net.)
  const auto require_utf8 = [](const std::string& text, const std::string& path) {
    if (const std::string problem = utf8_problem(text); !problem.empty())
      throw InputError(path, "\"" + printable_utf8(text) + "\" is " + problem.substr(0, problem.find(" at ")) +
                                 " (nctd reads and writes UTF-8 text only)");
  };
  require_utf8(s.name, "name");
  for (size_t i = 0; i < n; ++i) {
    const UserSpec& u = s.users[i];
    const std::string at = "users[" + std::to_string(i) + "]";
    require_utf8(u.id, at + ".id");
    require_utf8(u.name, at + ".name");
    require_utf8(u.notes, at + ".notes");
    require_utf8(u.vehicle, at + ".vehicle");
    for (const auto& [key, value] : u.extra) {
      require_utf8(key, at + ".extra");
      require_utf8(value, at + ".extra." + key);
    }
  }
  for (size_t k = 0; k < s.vehicles.size(); ++k) {
    const VehicleSpec& v = s.vehicles[k];
    const std::string at = "vehicles[" + std::to_string(k) + "]";
    require_utf8(v.id, at + ".id");
    require_utf8(v.driver, at + ".driver");
    for (const auto& [key, value] : v.extra) {
      require_utf8(key, at + ".extra");
      require_utf8(value, at + ".extra." + key);
    }
  }
  require_utf8(s.date, "date");
  for (size_t k = 0; k < s.incompatible.size(); ++k) {
    require_utf8(s.incompatible[k].first, "incompatible[" + std::to_string(k) + "][0]");
    require_utf8(s.incompatible[k].second, "incompatible[" + std::to_string(k) + "][1]");
  }

  // Locations are needed unless an explicit matrix gives every travel time.
  const bool need_locations = !s.travel_minutes.has_value();
  if (need_locations && s.coords == CoordKind::None)
    throw InputError("facility", "locations are required (lat/lng or x/y) when travel_minutes is absent");
  if (s.coords != CoordKind::None) {
    if (!s.facility) throw InputError("facility", "missing location");
    validate_point(s.coords, *s.facility, "facility");
  }

  const bool dropoff = s.direction == Direction::Dropoff;
  std::unordered_map<std::string, size_t> vehicle_ids;  // the fleet's ids, for users' fixed vehicles
  for (size_t k = 0; k < s.vehicles.size(); ++k) vehicle_ids.emplace(s.vehicles[k].id, k);
  std::unordered_map<std::string, size_t> user_index;
  for (size_t u = 0; u < n; ++u) {
    const UserSpec& us = s.users[u];
    if (us.id.empty()) throw InputError(at("users", u, "id"), "must be a non-empty string");
    auto [it, fresh] = user_index.emplace(us.id, u);
    if (!fresh)
      throw InputError(at("users", u, "id"),
                       "duplicate id \"" + us.id + "\" (first used by users[" + std::to_string(it->second) + "])");
    if (s.coords != CoordKind::None) {
      if (!us.location) throw InputError(at("users", u), "missing location (every user needs one, like the facility)");
      validate_point(s.coords, *us.location, at("users", u));
    } else if (us.location) {
      throw InputError(at("users", u), "has a location but the facility has none");
    }
    if (us.window) {
      auto [e, l] = *us.window;
      if (!std::isfinite(e) || !std::isfinite(l))
        throw InputError(at("users", u, "window"), "bounds must be finite numbers");
      if (e < 0) throw InputError(at("users", u, "window"), "earliest must be >= 0, got " + num(e));
      // Bounds before order: the order message prints clocks, and an HH:MM of 1e300 minutes is nonsense.
      for (auto [bound, word] : {std::pair{e, "earliest"}, std::pair{l, "latest"}})
        if (bound > limits::kMaxMinutes)
          throw InputError(at("users", u, "window"), std::string(word) + " " + limits::above_max_minutes(num(bound)));
      if (l < e)
        throw InputError(at("users", u, "window"),
                         "latest " + format_clock(l) + " is before earliest " + format_clock(e));
    } else if (!us.pickup) {
      throw InputError(at("users", u, dropoff ? "dropoff" : "pickup"), "required (or give a window)");
    }
    if (us.pickup) require_minutes(*us.pickup, at("users", u, dropoff ? "dropoff" : "pickup"));
    require_minutes(us.task, at("users", u, "task"));
    if (us.seats < 1 || us.seats > kMaxSeats)
      throw InputError(at("users", u, "seats"),
                       "must be an integer in [1, " + std::to_string(kMaxSeats) + "], got " + std::to_string(us.seats));
    if (us.max_ride) require_minutes(*us.max_ride, at("users", u, "max_ride"));
    if (!us.vehicle.empty() && !vehicle_ids.count(us.vehicle))
      throw InputError(at("users", u, "vehicle"), "unknown vehicle id \"" + us.vehicle + "\"");
    if (dropoff) {
      // Home no later than the window closes, and never before leaving the facility.
      require_minutes(us.depart_after, at("users", u, "depart_after"));
      const double close = us.window ? us.window->second : *us.pickup + s.params.alpha;
      if (us.depart_after > close)
        throw InputError(
            at("users", u, "depart_after"),
            format_clock(us.depart_after) + " is after the drop-off window closes at " + format_clock(close));
      continue;
    }
    require_minutes(us.arrive_by, at("users", u, "arrive_by"));
    // Served at the earliest when the window opens; with an explicit window the
    // requested pickup may lie outside it, so the window decides.
    const double start = us.window ? us.window->first : *us.pickup;
    if (us.arrive_by < start)
      throw InputError(at("users", u, "arrive_by"), format_clock(us.arrive_by) + " is before " +
                                                        (us.window ? "the window opens at " : "pickup ") +
                                                        format_clock(start));
  }

  std::unordered_map<std::string, size_t> vehicle_index;
  for (size_t k = 0; k < s.vehicles.size(); ++k) {
    const VehicleSpec& v = s.vehicles[k];
    if (v.id.empty()) throw InputError(at("vehicles", k, "id"), "must be a non-empty string");
    auto [it, fresh] = vehicle_index.emplace(v.id, k);
    if (!fresh)
      throw InputError(at("vehicles", k, "id"),
                       "duplicate id \"" + v.id + "\" (first used by vehicles[" + std::to_string(it->second) + "])");
    for (auto [seats, field] :
         {std::pair{v.wheelchair_seats, "wheelchair_seats"}, std::pair{v.normal_seats, "normal_seats"}})
      if (seats < 0 || seats > kMaxSeats)
        throw InputError(at("vehicles", k, field),
                         "must be an integer in [0, " + std::to_string(kMaxSeats) + "], got " + std::to_string(seats));
    if (v.available_from) require_minutes(*v.available_from, at("vehicles", k, "available_from"));
    if (v.available_until) require_minutes(*v.available_until, at("vehicles", k, "available_until"));
    if (v.available_from && v.available_until && *v.available_until < *v.available_from)
      throw InputError(
          at("vehicles", k, "available_until"),
          format_clock(*v.available_until) + " is before available_from " + format_clock(*v.available_from));
  }

  for (size_t p = 0; p < s.incompatible.size(); ++p) {
    const auto& [a, b] = s.incompatible[p];
    if (!user_index.count(a))
      throw InputError("incompatible[" + std::to_string(p) + "][0]", "unknown user id \"" + a + "\"");
    if (!user_index.count(b))
      throw InputError("incompatible[" + std::to_string(p) + "][1]", "unknown user id \"" + b + "\"");
    if (a == b)
      throw InputError("incompatible[" + std::to_string(p) + "]",
                       "a user cannot be incompatible with itself (\"" + a + "\")");
  }

  if (s.travel_minutes) TravelMatrix::from_rows(*s.travel_minutes, n + 1, "travel_minutes");
}

namespace {

// The drop-off day mirrored in time (docs/DROPOFF.md): a stop time d becomes
// origin - d - task (the end of the stop, reflected), route order reverses
// (so travel transposes), depart_after becomes the arrival deadline
// origin - depart_after (+ beta, which the pick-up rule subtracts), and a
// ride limit grows by the task, since the mirror measures rides to the end of the stop.
std::pair<InstanceSpec, TravelMatrix> mirrored(const InstanceSpec& s, const TravelMatrix& travel, double origin) {
  InstanceSpec m = s;
  m.direction = Direction::Pickup;
  const double beta = s.params.beta;
  for (UserSpec& u : m.users) {
    // The window always explicit: the mirror's rules then never compare the reflected request with a deadline.
    const double e = u.window ? u.window->first : *u.pickup - s.params.alpha;
    const double l = u.window ? u.window->second : *u.pickup + s.params.alpha;
    u.window = std::make_pair(origin - l - u.task, origin - e - u.task);
    if (u.pickup) u.pickup = origin - *u.pickup - u.task;
    u.arrive_by = origin - u.depart_after + beta;
    u.depart_after = 0;
    if (u.max_ride) u.max_ride = *u.max_ride + u.task;
  }
  // Shifts are mirrored by the day's Instance itself (mirrored_shifts): on the mirror's clock they may fall
  // before 0, which no day file may write.
  for (VehicleSpec& v : m.vehicles) v.available_from = v.available_until = std::nullopt;
  if (s.params.max_ride) {  // the global limit, per user: each grows by its own task
    m.params.max_ride.reset();
    for (UserSpec& u : m.users)
      if (!u.max_ride) u.max_ride = *s.params.max_ride + u.task;
  }
  const size_t nodes = travel.nodes();
  std::vector<double> transposed(nodes * nodes);
  for (size_t a = 0; a < nodes; ++a)
    for (size_t b = 0; b < nodes; ++b) transposed[b * nodes + a] = travel(a, b);
  if (m.travel_minutes) {
    auto& rows = *m.travel_minutes;
    for (size_t a = 0; a < nodes; ++a)
      for (size_t b = 0; b < nodes; ++b) rows[b][a] = (*s.travel_minutes)[a][b];
  }
  return {std::move(m), TravelMatrix(nodes, std::move(transposed))};
}

}  // namespace

void Instance::require_pickup_form(const char* who) const {
  if (is_dropoff())
    throw InternalError(std::string(who) +
                        " was given a drop-off day; it reads the pick-up rules, so it must be "
                        "given the day's pickup_form() (core/dropoff.h)");
}

Instance::Instance(InstanceSpec spec, TravelMatrix travel_times)
    : spec_(std::move(spec)), travel_(std::move(travel_times)) {
  validate_spec(spec_);
  const auto& s = spec_;
  n_ = static_cast<int>(s.users.size());
  const size_t nodes = static_cast<size_t>(n_) + 1;
  if (travel_.nodes() != nodes)
    throw InputError("travel matrix", "has " + std::to_string(travel_.nodes()) + " nodes, expected " +
                                          std::to_string(nodes) + " (the facility, then " + std::to_string(n_) +
                                          " users)");
  const Params& prm = s.params;

  earliest_.assign(nodes, 0);
  latest_.assign(nodes, 0);
  requested_.assign(nodes, 0);
  task_.assign(nodes, 0);
  max_ride_.assign(nodes, std::numeric_limits<double>::infinity());
  fixed_vehicle_.assign(nodes, -1);
  for (size_t u = 0; u < s.users.size(); ++u) {
    const UserSpec& us = s.users[u];
    const int i = static_cast<int>(u) + 1;
    user_index_.emplace(us.id, i);
    earliest_[i] = us.window ? us.window->first : *us.pickup - prm.alpha;
    latest_[i] = us.window ? us.window->second : *us.pickup + prm.alpha;
    requested_[i] = us.pickup ? *us.pickup : 0.5 * (us.window->first + us.window->second);
    task_[i] = us.task;
    max_ride_[i] = us.max_ride ? *us.max_ride : prm.max_ride.value_or(std::numeric_limits<double>::infinity());
    has_ride_limits_ = has_ride_limits_ || std::isfinite(max_ride_[i]);
  }
  for (size_t k = 0; k < s.vehicles.size(); ++k) vehicle_index_.emplace(s.vehicles[k].id, static_cast<int>(k));
  shift_.assign(s.vehicles.size(), VehicleShift{});
  for (size_t k = 0; k < s.vehicles.size(); ++k) {
    const VehicleSpec& v = s.vehicles[k];
    if (v.available_from) shift_[k].start = *v.available_from;
    if (v.available_until) shift_[k].end = *v.available_until;
    has_shifts_ = has_shifts_ || shift_[k] != VehicleShift{};
  }
  for (int i = 1; i <= n_; ++i)
    if (!user(i).vehicle.empty()) {
      fixed_vehicle_[i] = *find_vehicle(user(i).vehicle);
      has_fixed_vehicles_ = true;
    }

  incompatible_.assign(nodes * nodes, 0);
  incompatible_list_.assign(nodes, {});
  for (const auto& [a, b] : s.incompatible) {
    const size_t ia = static_cast<size_t>(*find_user(a)), ib = static_cast<size_t>(*find_user(b));
    if (!incompatible_[ia * nodes + ib]) {  // a repeated pair is harmless
      incompatible_[ia * nodes + ib] = incompatible_[ib * nodes + ia] = 1;
      incompatible_list_[ia].push_back(static_cast<int>(ib));
      incompatible_list_[ib].push_back(static_cast<int>(ia));
    }
  }

  arc_allowed_.assign(nodes * nodes, 1);
  for (int i = 1; i <= n_; ++i) {
    arc_allowed_[i * nodes + i] = 0;
    for (int j = 1; j <= n_; ++j)
      if (i != j && std::fabs(requested_[j] - requested_[i]) > task_[i] + travel(i, j) + prm.gamma + kTimeEps)
        arc_allowed_[i * nodes + j] = 0;
  }

  day_start_ = std::numeric_limits<double>::infinity();
  day_end_ = -std::numeric_limits<double>::infinity();
  for (int i = 1; i <= n_; ++i) {
    day_start_ = std::min(day_start_, earliest_[i]);
    // A drop-off day's end: its last stop's end, or a later requested one (so that every reflected time is >= 0).
    day_end_ = std::max(day_end_, is_dropoff() ? std::max(latest_[i], requested_[i]) + task_[i] : arrive_by(i));
  }
  if (is_dropoff()) {
    // The reflection point keeps the mirror on the same clock: the last stop's end maps to the earliest opening.
    mirror_origin_ = day_end_ + day_start_;
    auto [spec_m, travel_m] = mirrored(spec_, travel_, mirror_origin_);
    auto form = std::make_shared<Instance>(std::move(spec_m), std::move(travel_m));
    // A facility time t is origin - t: leaving the facility mirrors returning to it (docs/DROPOFF.md).
    for (size_t k = 0; k < shift_.size(); ++k)
      form->shift_[k] = {mirror_origin_ - shift_[k].end, mirror_origin_ - shift_[k].start};
    form->has_shifts_ = has_shifts_;
    pickup_form_ = std::move(form);
  }
}

std::optional<int> Instance::find_user(const std::string& id) const {
  auto it = user_index_.find(id);
  if (it == user_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> Instance::find_vehicle(const std::string& id) const {
  auto it = vehicle_index_.find(id);
  if (it == vehicle_index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace nctd
