#include "io/solution_json.h"

#include <cmath>

#include "core/clock.h"
#include "core/errors.h"
#include "io/files.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/weights_json.h"

namespace nctd::io {

using nlohmann::json;

namespace {

Route read_route(const json& j, const std::string& path, const Instance& inst) {
  // A day's stop times are its pickups, or on a drop-off day its drop-offs; the other key is unknown there.
  const char* times_key = inst.is_dropoff() ? "dropoffs" : "pickups";
  ObjectReader obj(j, path,
                   {"vehicle", "users", times_key, "rides", "depart", "return", "travel", "stay", "ot", "locked",
                    "deviation", "clock", "trip"});  // clock: the same times as HH:MM, written for people, not read
  Route r;
  const json& vehicle = obj.require("vehicle");
  if (!vehicle.is_null()) {
    const std::string id = read_string(vehicle, obj.path_of("vehicle"));
    auto k = inst.find_vehicle(id);
    if (!k) throw InputError(obj.path_of("vehicle"), "unknown vehicle id \"" + id + "\"");
    r.vehicle = *k;
  }
  const std::string upath = obj.path_of("users");
  const json& users = expect_array(obj.require("users"), upath);
  for (size_t p = 0; p < users.size(); ++p) {
    const std::string id = read_string(users[p], path_index(upath, p));
    auto node = inst.find_user(id);
    if (!node) throw InputError(path_index(upath, p), "unknown user id \"" + id + "\"");
    r.users.push_back(*node);
  }
  if (const json* locked = obj.find("locked")) {
    if (locked->is_string() && locked->get<std::string>() == "vehicle")
      r.locked_to_vehicle = true;
    else if (locked->is_boolean())
      r.locked = locked->get<bool>();
    else
      throw InputError(obj.path_of("locked"),
                       "expected true (keep the route), false, or \"vehicle\" (keep its users in its vehicle), got " +
                           describe(*locked));
  }
  // Times promised to the users: held fixed by the evaluator (a route without them gets the min-waiting
  // schedule). null entries are not allowed: a route gives all its times or none.
  if (const json* pickups = obj.find(times_key)) {
    const std::string ppath = obj.path_of(times_key);
    const json& times = expect_array(*pickups, ppath);
    if (!times.empty() && times.size() != r.users.size())
      throw InputError(ppath, "gives " + std::to_string(times.size()) + " times for " + std::to_string(r.users.size()) +
                                  " users (give one per user, or none)");
    for (size_t p = 0; p < times.size(); ++p) r.pickups.push_back(read_time(times[p], path_index(ppath, p)));
  }
  return r;
}

uint64_t read_seed(const json& j) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<int64_t>() >= 0))
    throw InputError("seed", "expected a non-negative integer or null, got " + describe(j));
  return j.get<uint64_t>();
}

json id_or_null(bool present, const std::string& id) { return present ? json(id) : json(nullptr); }

json route_json(const Instance& inst, const RouteResult& r) {
  json users = json::array(), pickups = json::array(), rides = json::array();
  for (int u : r.users) users.push_back(inst.user_id(u));
  for (double t : r.schedule.pickups) pickups.push_back(number_value(t));
  for (double t : r.schedule.rides) rides.push_back(number_value(t));  // minutes on board (SPEC §8)
  const bool used = !r.users.empty();
  // The times again as HH:MM (issue 34: minutes like 551.9877 are for programs; a dispatcher reads clocks).
  json clock = json::object();
  json stops = json::array();
  for (double t : r.schedule.pickups) stops.push_back(format_clock(t));
  clock[inst.is_dropoff() ? "dropoffs" : "pickups"] = std::move(stops);
  if (used) {
    clock["depart"] = format_clock(r.schedule.depart);
    clock["return"] = format_clock(r.schedule.return_time);
  }
  return {{"vehicle", id_or_null(r.vehicle != kNoVehicle, r.vehicle != kNoVehicle ? inst.vehicle_id(r.vehicle) : "")},
          {"users", std::move(users)},
          {inst.is_dropoff() ? "dropoffs" : "pickups", std::move(pickups)},
          {"rides", std::move(rides)},
          {"depart", used ? number_value(r.schedule.depart) : json(nullptr)},
          {"return", used ? number_value(r.schedule.return_time) : json(nullptr)},
          {"travel", number_value(r.schedule.travel)},
          {"stay", number_value(r.schedule.stay)},
          {"ot", number_value(r.ot)},
          {"clock", std::move(clock)}};
}

// docs/PROBLEM.md "Multi-trip": a vehicle's trips are its routes in file order; `trip` says which one a route is.
// Checked, not read: a file whose numbers disagree with its order would be planned differently than it says.
void check_trip_number(const json& route, const std::string& path, int trip_in_file) {
  if (!route.is_object() || !route.contains("trip")) return;
  const int said = read_int(route["trip"], path_key(path, "trip"));
  if (said != trip_in_file)
    throw InputError(path_key(path, "trip"), "says " + std::to_string(said) + ", but this is trip " +
                                                 std::to_string(trip_in_file) +
                                                 " of its vehicle in the file (a vehicle's trips are its routes "
                                                 "in the order the file lists them)");
}

// SPEC §8: minutes between each user's time and its requested one, written when the objective prices them.
void add_deviation(json& j, const RouteResult& r) { j["deviation"] = number_value(r.schedule.deviation); }

json violation_json(const Instance& inst, const Violation& v) {
  return {{"kind", to_string(v.kind)},
          {"vehicle", id_or_null(v.vehicle != kNoVehicle, v.vehicle != kNoVehicle ? inst.vehicle_id(v.vehicle) : "")},
          {"user", id_or_null(v.user != 0, v.user != 0 ? inst.user_id(v.user) : "")},
          {"amount", number_value(v.amount)},
          {"detail", v.detail}};
}

}  // namespace

Solution parse_solution(const json& j, const Instance& inst) {
  check_format(j, kSolutionFormat);
  ObjectReader top(j, "",
                   {"format", "instance", "routes", "objective", "feasible", "violations", "method", "seed",
                    "runtime_ms", "status", "stats", "unassigned", "unassigned_set_hint", "changes", "call_list",
                    "notes"});  // unassigned, changes and call_list (replan), notes (serve): informational
  const std::string name = read_string(top.require("instance"), "instance");
  if (name != inst.name())
    throw InputError("instance", "the solution is for instance \"" + name + "\", not \"" + inst.name() + "\"");
  Solution sol;
  const json& routes = expect_array(top.require("routes"), "routes");
  std::vector<int> trips_of_vehicle(inst.num_vehicles(), 0);
  for (size_t r = 0; r < routes.size(); ++r) {
    const std::string path = path_index("routes", r);
    sol.routes.push_back(read_route(routes[r], path, inst));
    const Route& route = sol.routes.back();
    const bool trip = route.vehicle != kNoVehicle && !route.users.empty();
    check_trip_number(routes[r], path, trip ? ++trips_of_vehicle[route.vehicle] : 0);
  }
  if (auto* v = top.find("method")) sol.method = read_string(*v, "method");
  if (auto* v = top.find("seed"); v && !v->is_null()) sol.seed = read_seed(*v);
  if (auto* v = top.find("runtime_ms")) sol.runtime_ms = read_number(*v, "runtime_ms");
  if (auto* v = top.find("status")) {
    const std::string text = read_string(*v, "status");
    sol.status = parse_status(text);
    if (!sol.status)
      throw InputError("status", "unknown status \"" + text +
                                     "\" (optimal, feasible, interrupted, partial, infeasible, no_solution)");
  }
  if (auto* v = top.find("stats")) {
    if (!v->is_object()) throw InputError("stats", "expected an object of numbers, got " + describe(*v));
    for (const auto& [key, value] : v->items())  // null: a non-finite figure (JSON has no inf/NaN)
      sol.stats[key] = value.is_null() ? std::nan("") : read_number(value, path_key("stats", key));
  }
  return sol;
}

Solution load_solution(const std::string& path, const Instance& inst) {
  const std::string text = read_text_file(path);
  try {
    return parse_solution(parse_json_text(text), inst);
  } catch (const InputError& e) {
    throw in_file(e, path);
  }
}

json solution_to_json(const Instance& inst, const Solution& sol, const Evaluation& ev) {
  if (ev.routes.size() != sol.routes.size())
    throw InternalError("solution_to_json: the evaluation has " + std::to_string(ev.routes.size()) +
                        " routes, the solution " + std::to_string(sol.routes.size()));
  json routes = json::array();
  for (size_t r = 0; r < ev.routes.size(); ++r) {
    routes.push_back(route_json(inst, ev.routes[r]));
    if (inst.multi_trip() && ev.routes[r].trip > 0) routes.back()["trip"] = ev.routes[r].trip;
    if (ev.weights.deviation > 0) add_deviation(routes.back(), ev.routes[r]);
    if (sol.routes[r].locked) routes.back()["locked"] = true;
    if (sol.routes[r].locked_to_vehicle) routes.back()["locked"] = "vehicle";
  }
  json violations = json::array();
  for (const Violation& v : ev.violations) violations.push_back(violation_json(inst, v));
  json j = {{"format", kSolutionFormat},
            {"instance", inst.name()},
            {"routes", std::move(routes)},
            {"objective",
             {{"mean_ot", number_value(ev.mean_ot)},
              {"max_ot", number_value(ev.max_ot)},
              {"ot", number_value(ev.ot)},
              {"weighted", number_value(ev.objective)},
              {"weights", json::object()}}},
            {"feasible", ev.feasible},
            {"violations", std::move(violations)},
            {"method", sol.method},
            {"seed", sol.seed ? json(*sol.seed) : json(nullptr)},
            {"runtime_ms", number_value(sol.runtime_ms)}};
  // The total objective, a vehicle cost and a deviation weight are recorded when set (docs/VRPTW.md).
  write_weights(ev.weights, WeightKeys::Names, j["objective"]["weights"]);
  if (ev.weights.deviation > 0) j["objective"]["deviation"] = number_value(ev.deviation);
  if (sol.status) j["status"] = to_string(*sol.status);
  if (!sol.stats.empty()) {
    json stats = json::object();
    for (const auto& [key, value] : sol.stats) stats[key] = std::isfinite(value) ? number_value(value) : json(nullptr);
    j["stats"] = std::move(stats);
  }
  return j;
}

}  // namespace nctd::io
