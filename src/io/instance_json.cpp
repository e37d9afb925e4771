#include "io/instance_json.h"

#include <map>

#include "core/errors.h"
#include "core/param_fields.h"
#include "io/attendance.h"
#include "io/build_instance.h"
#include "io/files.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/travel_table.h"
#include "io/weights_json.h"

namespace nctd::io {

using nlohmann::json;

namespace {

const char* coord_words(CoordKind kind) { return kind == CoordKind::LatLng ? "lat/lng" : "x/y"; }

// The location keys of a facility or user object, if any.
std::optional<std::pair<CoordKind, Point>> read_location(const ObjectReader& obj) {
  const bool geo = obj.has("lat") || obj.has("lng");
  const bool planar = obj.has("x") || obj.has("y");
  if (geo && planar) throw InputError(obj.path(), "mixes lat/lng with x/y (use one kind of coordinates)");
  if (!geo && !planar) return std::nullopt;
  const CoordKind kind = geo ? CoordKind::LatLng : CoordKind::Planar;
  const char* a = geo ? "lat" : "x";
  const char* b = geo ? "lng" : "y";
  auto coordinate = [&](const char* key, const char* other) {
    if (!obj.has(key)) throw InputError(obj.path_of(key), std::string("required together with ") + other);
    return read_number(obj.require(key), obj.path_of(key));
  };
  const double va = coordinate(a, b);
  const double vb = coordinate(b, a);
  return std::make_pair(kind, Point{va, vb});
}

// "extra": an object of text by name (docs/PROBLEM.md §7), for people; nctd reads nothing in it.
std::map<std::string, std::string> read_extra(const json& j, const std::string& path) {
  if (!j.is_object())
    throw InputError(path, "expected an object of texts ({\"address\": \"...\"}), got " + describe(j));
  std::map<std::string, std::string> extra;
  for (const auto& [key, value] : j.items()) {
    if (key.empty()) throw InputError(path, "a key is empty: every extra text needs a name");
    extra.emplace(key, read_string(value, path_key(path, key)));
  }
  return extra;
}

json extra_json(const std::map<std::string, std::string>& extra) {
  json j = json::object();
  for (const auto& [key, value] : extra) j[key] = value;
  return j;
}

// All locations must be of the kind the first one has (SPEC §7).
class CoordKindCheck {
 public:
  void see(CoordKind kind, const std::string& path) {
    if (kind_ == CoordKind::None) {
      kind_ = kind;
      first_ = path;
    } else if (kind != kind_) {
      throw InputError(path, std::string("has ") + coord_words(kind) + " but " + first_ + " has " + coord_words(kind_) +
                                 " (all locations must be one kind)");
    }
  }
  CoordKind kind() const { return kind_; }

 private:
  CoordKind kind_ = CoordKind::None;
  std::string first_;
};

UserSpec read_user(const json& j, const std::string& path, CoordKindCheck& coords, Direction direction) {
  // A drop-off day's users have a requested drop-off and depart_after instead of pickup and arrive_by.
  const bool dropoff = direction == Direction::Dropoff;
  const char* time_key = dropoff ? "dropoff" : "pickup";
  const char* bound_key = dropoff ? "depart_after" : "arrive_by";
  ObjectReader obj(j, path,
                   {"id", "name", "lat", "lng", "x", "y", time_key, bound_key, "task", "wheelchair", "window", "seats",
                    "notes", "max_ride", "vehicle", "extra"});
  UserSpec u;
  u.id = read_string(obj.require("id"), obj.path_of("id"));
  if (auto* v = obj.find("name")) u.name = read_string(*v, obj.path_of("name"));
  if (auto loc = read_location(obj)) {
    coords.see(loc->first, path);
    u.location = loc->second;
  }
  if (auto* v = obj.find(time_key)) u.pickup = read_time(*v, obj.path_of(time_key));
  (dropoff ? u.depart_after : u.arrive_by) = read_time(obj.require(bound_key), obj.path_of(bound_key));
  u.task = read_number(obj.require("task"), obj.path_of("task"));
  if (auto* v = obj.find("wheelchair")) u.wheelchair = read_bool(*v, obj.path_of("wheelchair"));
  if (auto* v = obj.find("window")) {
    const std::string wpath = obj.path_of("window");
    if (!v->is_array() || v->size() != 2) throw InputError(wpath, "expected [earliest, latest], got " + describe(*v));
    u.window = std::make_pair(read_time((*v)[0], path_index(wpath, 0)), read_time((*v)[1], path_index(wpath, 1)));
  }
  if (auto* v = obj.find("seats")) u.seats = read_int(*v, obj.path_of("seats"));
  if (auto* v = obj.find("notes")) u.notes = read_string(*v, obj.path_of("notes"));
  if (auto* v = obj.find("max_ride")) u.max_ride = read_number(*v, obj.path_of("max_ride"));
  if (auto* v = obj.find("vehicle")) u.vehicle = read_string(*v, obj.path_of("vehicle"));
  if (auto* v = obj.find("extra")) u.extra = read_extra(*v, obj.path_of("extra"));
  return u;
}

VehicleSpec read_vehicle(const json& j, const std::string& path) {
  ObjectReader obj(j, path,
                   {"id", "wheelchair_seats", "normal_seats", "available_from", "available_until", "driver", "extra"});
  VehicleSpec v;
  v.id = read_string(obj.require("id"), obj.path_of("id"));
  v.wheelchair_seats = read_int(obj.require("wheelchair_seats"), obj.path_of("wheelchair_seats"));
  v.normal_seats = read_int(obj.require("normal_seats"), obj.path_of("normal_seats"));
  if (auto* t = obj.find("available_from")) v.available_from = read_time(*t, obj.path_of("available_from"));
  if (auto* t = obj.find("available_until")) v.available_until = read_time(*t, obj.path_of("available_until"));
  if (auto* t = obj.find("driver")) v.driver = read_string(*t, obj.path_of("driver"));
  if (auto* t = obj.find("extra")) v.extra = read_extra(*t, obj.path_of("extra"));
  return v;
}

Params read_params(const json& j) {
  std::vector<std::string_view> keys;
  for (const ParamField& f : kParamFields) keys.push_back(f.key);
  for (std::string_view k : weight_keys(WeightKeys::Params)) keys.push_back(k);
  keys.push_back("max_ride");
  keys.push_back("max_trips");
  keys.push_back("turnaround");
  ObjectReader obj(j, "params", keys);
  Params p;  // keys left out keep the defaults (core/params.h)
  for (const ParamField& f : kParamFields)
    if (auto* v = obj.find(f.key)) p.*f.member = read_number(*v, obj.path_of(f.key));
  p.weights = read_weights(obj, WeightKeys::Params, p.weights);
  if (auto* v = obj.find("max_ride")) p.max_ride = read_number(*v, obj.path_of("max_ride"));
  if (auto* v = obj.find("max_trips")) p.max_trips = read_int(*v, obj.path_of("max_trips"));
  if (auto* v = obj.find("turnaround")) p.turnaround = read_number(*v, obj.path_of("turnaround"));
  return p;
}

std::pair<std::string, std::string> read_pair(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2)
    throw InputError(path, "expected a pair of user ids [\"a\", \"b\"], got " + describe(j));
  return {read_string(j[0], path_index(path, 0)), read_string(j[1], path_index(path, 1))};
}

std::vector<std::vector<double>> read_matrix(const json& j) {
  const std::string path = "travel_minutes";
  std::vector<std::vector<double>> m;
  const json& rows = expect_array(j, path);
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string rpath = path_index(path, r);
    const json& row = expect_array(rows[r], rpath);
    std::vector<double> values;
    for (size_t c = 0; c < row.size(); ++c) values.push_back(read_number(row[c], path_index(rpath, c)));
    m.push_back(std::move(values));
  }
  return m;
}

json location_json(CoordKind kind, const Point& p) {
  if (kind == CoordKind::LatLng) return {{"lat", number_value(p.a)}, {"lng", number_value(p.b)}};
  return {{"x", number_value(p.a)}, {"y", number_value(p.b)}};
}

}  // namespace

InstanceSpec parse_instance(const json& j) {
  check_format(j, kInstanceFormat);
  ObjectReader top(j, "",
                   {"format", "name", "date", "direction", "facility", "users", "vehicles", "incompatible", "params",
                    "travel_minutes"});
  InstanceSpec s;
  s.name = read_string(top.require("name"), "name");
  if (auto* d = top.find("date")) {
    s.date = read_string(*d, "date");
    const auto day = parse_date(s.date);
    if (!day || format_date(*day) != s.date)
      throw InputError("date", "expected a date as YYYY-MM-DD, got \"" + s.date + "\"");
  }
  if (auto* d = top.find("direction")) {
    const std::string text = read_string(*d, "direction");
    if (text == "dropoff")
      s.direction = Direction::Dropoff;
    else if (text != "pickup")
      throw InputError("direction", "expected \"pickup\" or \"dropoff\", got \"" + text + "\"");
  }
  CoordKindCheck coords;
  if (auto* f = top.find("facility")) {
    ObjectReader fac(*f, "facility", {"lat", "lng", "x", "y"});
    auto loc = read_location(fac);
    if (!loc) throw InputError("facility", "needs lat/lng or x/y");
    coords.see(loc->first, "facility");
    s.facility = loc->second;
  }  // a missing facility is the Instance constructor's to judge (fine with travel_minutes)
  const json& users = expect_array(top.require("users"), "users");
  for (size_t i = 0; i < users.size(); ++i)
    s.users.push_back(read_user(users[i], path_index("users", i), coords, s.direction));
  const json& vehicles = expect_array(top.require("vehicles"), "vehicles");
  for (size_t k = 0; k < vehicles.size(); ++k)
    s.vehicles.push_back(read_vehicle(vehicles[k], path_index("vehicles", k)));
  if (auto* inc = top.find("incompatible")) {
    const json& pairs = expect_array(*inc, "incompatible");
    for (size_t p = 0; p < pairs.size(); ++p)
      s.incompatible.push_back(read_pair(pairs[p], path_index("incompatible", p)));
  }
  if (auto* p = top.find("params")) s.params = read_params(*p);
  if (auto* m = top.find("travel_minutes")) s.travel_minutes = read_matrix(*m);
  s.coords = coords.kind();
  return s;
}

std::vector<UserSpec> parse_users(const json& j, Direction direction, CoordKind coords) {
  const json* list = &j;
  json one;
  if (j.is_object() && j.contains("users")) {
    ObjectReader top(j, "", {"users"});
    list = &top.require("users");
  } else if (j.is_object()) {
    one = json::array({j});
    list = &one;
  }
  const json& users = expect_array(*list, "users");
  CoordKindCheck kinds;
  if (coords != CoordKind::None) kinds.see(coords, "the day");
  std::vector<UserSpec> out;
  for (size_t i = 0; i < users.size(); ++i)
    out.push_back(read_user(users[i], path_index("users", i), kinds, direction));
  return out;
}

Instance load_instance(const std::string& path, const LoadOptions& options) {
  if (!options.travel_table.empty() && options.detour != 1)  // said before any file is read, naming neither
    throw InputError("detour", "does not apply to a road-network table (its times already follow the roads)");
  const std::string text = read_text_file(path);
  InstanceSpec spec;
  try {
    spec = parse_instance(parse_json_text(text));
    validate_spec(spec);  // the day's own errors first, before a table is read
  } catch (const InputError& e) {
    throw in_file(e, path);
  }
  TravelOptions travel;
  travel.detour = options.detour;
  if (!options.travel_table.empty()) travel.table = load_travel_table(options.travel_table, table_node_ids(spec));
  try {
    return build_instance(std::move(spec), std::move(travel));
  } catch (const InputError& e) {
    throw in_file(e, path);
  }
}

json instance_to_json(const InstanceSpec& s) {
  json j = {{"format", kInstanceFormat}, {"name", s.name}};
  if (!s.date.empty()) j["date"] = s.date;
  const bool dropoff = s.direction == Direction::Dropoff;
  if (dropoff) j["direction"] = "dropoff";
  if (s.facility && s.coords != CoordKind::None) j["facility"] = location_json(s.coords, *s.facility);
  json users = json::array();
  for (const UserSpec& u : s.users) {
    json ju = {{"id", u.id}};
    if (!u.name.empty()) ju["name"] = u.name;
    if (u.location && s.coords != CoordKind::None) ju.update(location_json(s.coords, *u.location));
    if (u.pickup) ju[dropoff ? "dropoff" : "pickup"] = time_value(*u.pickup);
    if (u.window) ju["window"] = {time_value(u.window->first), time_value(u.window->second)};
    if (dropoff)
      ju["depart_after"] = time_value(u.depart_after);
    else
      ju["arrive_by"] = time_value(u.arrive_by);
    ju["task"] = number_value(u.task);
    ju["wheelchair"] = u.wheelchair;
    if (u.seats != 1) ju["seats"] = u.seats;
    if (!u.notes.empty()) ju["notes"] = u.notes;
    if (u.max_ride) ju["max_ride"] = number_value(*u.max_ride);
    if (!u.vehicle.empty()) ju["vehicle"] = u.vehicle;
    if (!u.extra.empty()) ju["extra"] = extra_json(u.extra);
    users.push_back(std::move(ju));
  }
  j["users"] = std::move(users);
  json vehicles = json::array();
  for (const VehicleSpec& v : s.vehicles) {
    json jv = {{"id", v.id}, {"wheelchair_seats", v.wheelchair_seats}, {"normal_seats", v.normal_seats}};
    if (v.available_from) jv["available_from"] = time_value(*v.available_from);
    if (v.available_until) jv["available_until"] = time_value(*v.available_until);
    if (!v.driver.empty()) jv["driver"] = v.driver;
    if (!v.extra.empty()) jv["extra"] = extra_json(v.extra);
    vehicles.push_back(std::move(jv));
  }
  j["vehicles"] = std::move(vehicles);
  json inc = json::array();
  for (const auto& [a, b] : s.incompatible) inc.push_back({a, b});
  j["incompatible"] = std::move(inc);
  json params = json::object();
  for (const ParamField& f : kParamFields) params[std::string(f.key)] = number_value(s.params.*f.member);
  write_weights(s.params.weights, WeightKeys::Params, params);
  if (s.params.max_ride) params["max_ride"] = number_value(*s.params.max_ride);
  // The paper's one trip writes neither, so its files read as before.
  if (s.params.max_trips != Params{}.max_trips) params["max_trips"] = s.params.max_trips;
  if (s.params.turnaround != Params{}.turnaround) params["turnaround"] = number_value(s.params.turnaround);
  j["params"] = std::move(params);
  if (s.travel_minutes) {
    json m = json::array();
    for (const auto& row : *s.travel_minutes) {
      json r = json::array();
      for (double v : row) r.push_back(number_value(v));
      m.push_back(std::move(r));
    }
    j["travel_minutes"] = std::move(m);
  }
  return j;
}

}  // namespace nctd::io
