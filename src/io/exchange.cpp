#include "io/exchange.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/json_fields.h"
#include "io/json_text.h"

namespace nctd::io {

namespace {

bool equal_arrive_by(const Instance& inst) {
  for (int i = 2; i <= inst.num_users(); ++i)
    if (inst.arrive_by(i) != inst.arrive_by(1)) return false;
  return true;
}

// The facility's closing time in the exported files: every vehicle back by then. With different arrive_by
// (written only with --lossy) the earliest: a plan that keeps it keeps every user's.
double facility_due(const Instance& inst) {
  double due = inst.arrive_by(1);
  for (int i = 2; i <= inst.num_users(); ++i) due = std::min(due, inst.arrive_by(i));
  return due - inst.params().beta;
}

std::string format_name(ExchangeFormat f) { return f == ExchangeFormat::Vroom ? "VROOM" : "VRPLIB CVRPTW"; }

void require_representable(const Instance& inst, ExchangeFormat format, bool lossy) {
  // Not a rule to leave out but another problem: the vehicles would start full at the facility.
  if (inst.is_dropoff())
    throw InputError("--format", format_name(format) + " export takes pick-up days only; this is a drop-off day");
  const std::vector<std::string> limits = export_limits(inst, format);
  if (limits.empty() || lossy) return;
  std::string what;
  for (const std::string& l : limits) what += (what.empty() ? "" : "; ") + l;
  throw InputError("--format",
                   format_name(format) + " cannot hold this day's " + what + " (--lossy writes the file without them)");
}

// Whole seconds, VROOM's unit, rounded so that a plan VROOM keeps is one nctd keeps: durations, tasks and window
// openings up, window closings and the facility's closing down. The tolerance keeps times that are whole seconds
// (a DIMACS tenth of a minute is 6 s) from moving a second for the rounding of minutes * 60.
long long seconds_up(double minutes) { return static_cast<long long>(std::ceil(minutes * 60 - 1e-6)); }
long long seconds_down(double minutes) { return static_cast<long long>(std::floor(minutes * 60 + 1e-6)); }

// The shortest text that reads back as the same double.
std::string exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A vehicle's time window: from its shift's start (or 0) to the facility's closing or its shift's end, the earlier.
nlohmann::json vroom_vehicle_window(const VehicleShift& shift, double due) {
  const long long start = std::isfinite(shift.start) ? std::max(0LL, seconds_up(shift.start)) : 0;
  const long long end = std::max(start, seconds_down(std::min(due, shift.end)));
  return nlohmann::json{start, std::max(0LL, end)};
}

}  // namespace

std::vector<std::string> export_limits(const Instance& inst, ExchangeFormat format) {
  std::vector<std::string> out;
  int pairs = 0;
  for (int i = 1; i <= inst.num_users(); ++i)
    for (int j : inst.incompatible_with(i))
      if (j > i) ++pairs;
  if (pairs > 0) out.push_back("incompatible pairs (" + std::to_string(pairs) + ")");
  int forbidden = 0;
  for (int i = 0; i <= inst.num_users(); ++i)
    for (int j = 0; j <= inst.num_users(); ++j)
      if (i != j && !inst.arc_allowed(i, j)) ++forbidden;
  if (forbidden > 0) out.push_back("the visiting restriction (gamma forbids " + std::to_string(forbidden) + " arcs)");
  if (!equal_arrive_by(inst)) out.push_back("different arrive_by times (only one facility closing time)");
  if (inst.has_ride_limits()) out.push_back("ride limits (max_ride)");
  if (inst.multi_trip())  // neither format has a vehicle that goes out again (docs/PROBLEM.md, Multi-trip)
    out.push_back("second trips (params.max_trips " + std::to_string(inst.max_trips()) + ")");
  if (format == ExchangeFormat::Vrplib) {
    int wheelchairs = 0;
    for (int i = 1; i <= inst.num_users(); ++i) wheelchairs += inst.wheelchair(i) ? 1 : 0;
    if (wheelchairs > 0)
      out.push_back("wheelchair users (" + std::to_string(wheelchairs) + "; the format has one kind of seat)");
    bool mixed = false;
    for (int k = 0; k < inst.num_vehicles(); ++k)
      mixed = mixed || inst.wheelchair_seats(k) > 0 || inst.normal_seats(k) != inst.normal_seats(0);
    if (mixed) out.push_back("mixed fleet (one capacity for every vehicle, no wheelchair seats)");
    if (inst.has_fixed_vehicles()) out.push_back("users fixed to a vehicle");
    if (inst.has_shifts()) out.push_back("vehicle shifts (available_from / available_until; one depot window for all)");
  }
  return out;
}

std::vector<std::string> export_notes(const Instance& inst, ExchangeFormat format) {
  bool fractional = false, asymmetric = false;
  for (int a = 0; a <= inst.num_users(); ++a)
    for (int b = 0; b <= inst.num_users(); ++b) {
      const double t = inst.travel(a, b);
      const double unit = format == ExchangeFormat::Vroom ? t * 60 : t;
      fractional = fractional || std::fabs(unit - std::round(unit)) > 1e-6;
      asymmetric = asymmetric || t != inst.travel(b, a);
    }
  std::vector<std::string> out;
  if (format == ExchangeFormat::Vroom) {
    if (fractional) out.push_back("travel times are not whole seconds: rounded up (VROOM counts seconds)");
    return out;
  }
  if (fractional)
    out.push_back(
        "travel minutes are not whole numbers: tools that read integer weights (LKH-3 rounds them) solve a "
        "rounded day");
  if (asymmetric) out.push_back("the travel matrix is asymmetric: some CVRPTW readers assume a symmetric one");
  return out;
}

std::string vroom_input_json(const Instance& inst, bool lossy) {
  require_representable(inst, ExchangeFormat::Vroom, lossy);
  using nlohmann::json;
  const int n = inst.num_users();
  json jobs = json::array(), vehicles = json::array();
  for (int i = 1; i <= n; ++i) {
    json job = {{"id", i},
                {"description", inst.user_id(i)},
                {"location_index", i},
                {"service", seconds_up(inst.task(i))},
                {"pickup", inst.wheelchair(i) ? json{0, inst.seats(i)} : json{inst.seats(i), 0}},
                {"time_windows",
                 json::array({json{std::max(0LL, seconds_up(inst.earliest(i))), seconds_down(inst.latest(i))}})}};
    if (seconds_down(inst.latest(i)) < 0)  // VROOM's times are non-negative
      throw InputError("users[" + std::to_string(i - 1) + "]",
                       "a window that closes before midnight cannot be exported");
    if (inst.fixed_vehicle(i) >= 0) job["skills"] = json{inst.fixed_vehicle(i) + 1};
    jobs.push_back(std::move(job));
  }
  const double due = facility_due(inst);
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    json v = {{"id", k + 1},
              {"description", inst.vehicle_id(k)},
              {"start_index", 0},
              {"end_index", 0},
              {"capacity", json{inst.normal_seats(k), inst.wheelchair_seats(k)}},
              {"time_window", vroom_vehicle_window(inst.shift(k), due)}};
    if (inst.has_fixed_vehicles()) v["skills"] = json{k + 1};
    if (inst.params().weights.vehicle > 0) v["costs"] = {{"fixed", std::llround(inst.params().weights.vehicle * 60)}};
    vehicles.push_back(std::move(v));
  }
  // The matrix is written as text, row by row: as a JSON tree its (N + 1)^2 numbers took 3.7 times the memory
  // of the text at N = 5000 (0.9 GB).
  json doc = {{"vehicles", std::move(vehicles)}, {"jobs", std::move(jobs)}};
  std::string text = doc.dump(1);
  text.pop_back();  // the closing brace
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  text += ",\n \"matrices\": {\"car\": {\"durations\": [\n";
  text.reserve(text.size() + static_cast<size_t>(n + 1) * (n + 1) * 6);
  char buf[24];
  for (int a = 0; a <= n; ++a) {
    text += a ? ",\n  [" : "  [";
    for (int b = 0; b <= n; ++b) {
      if (b) text += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, a == b ? 0LL : seconds_up(inst.travel(a, b)));
      text.append(buf, r.ptr);
    }
    text += ']';
  }
  text += "\n ]}}\n}\n";
  return text;
}

std::string vrplib_text(const Instance& inst, bool lossy) {
  require_representable(inst, ExchangeFormat::Vrplib, lossy);
  const int n = inst.num_users();
  int capacity = 0;
  for (int k = 0; k < inst.num_vehicles(); ++k) capacity = std::max(capacity, inst.normal_seats(k));
  std::string out;
  auto line = [&](const std::string& s) { out += s + "\n"; };
  // The name on one line: a line break (or any control character) in it would start header lines of its own.
  std::string name = inst.name();
  for (char& c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  line("NAME : " + name);
  line("COMMENT : nctd export of " + name + "; node i+1 is user i; times and distances in minutes");
  line("TYPE : CVRPTW");
  line("DIMENSION : " + std::to_string(n + 1));
  line("VEHICLES : " + std::to_string(inst.num_vehicles()));
  line("CAPACITY : " + std::to_string(capacity));
  line("EDGE_WEIGHT_TYPE : EXPLICIT");
  line("EDGE_WEIGHT_FORMAT : FULL_MATRIX");
  line("EDGE_WEIGHT_SECTION");
  for (int a = 0; a <= n; ++a) {
    std::string row;
    for (int b = 0; b <= n; ++b) row += (b ? " " : "") + exact(a == b ? 0.0 : inst.travel(a, b));
    line(row);
  }
  line("DEMAND_SECTION");
  line("1 0");
  for (int i = 1; i <= n; ++i) line(std::to_string(i + 1) + " " + std::to_string(inst.seats(i)));
  line("TIME_WINDOW_SECTION");
  line("1 0 " + exact(std::max(0.0, facility_due(inst))));
  for (int i = 1; i <= n; ++i)
    line(std::to_string(i + 1) + " " + exact(inst.earliest(i)) + " " + exact(inst.latest(i)));
  line("SERVICE_TIME_SECTION");
  line("1 0");
  for (int i = 1; i <= n; ++i) line(std::to_string(i + 1) + " " + exact(inst.task(i)));
  line("DEPOT_SECTION");
  line("1");
  line("-1");
  line("EOF");
  return out;
}

VroomSolution parse_vroom_solution(const std::string& text, const std::string& where, const Instance& inst) {
  nlohmann::json j;
  try {
    j = parse_json_text(text);
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
  auto fail = [&](const std::string& path, const std::string& why) -> void {
    throw InputError(where, (path.empty() ? "" : path + ": ") + why);
  };
  if (j.is_object() && j.contains("code") && j["code"] != 0)  // VROOM's error output: {"code": 2, "error": "..."}
    fail("code", "VROOM reported an error (code " + j["code"].dump() +
                     "): " + (j.contains("error") ? j["error"].dump() : std::string("no message")));
  if (!j.is_object() || !j.contains("routes")) fail("", "not a VROOM solution (no \"routes\")");
  VroomSolution out;
  out.plan.method = "vroom-import";
  try {
    if (j.contains("summary") && j["summary"].contains("cost"))
      out.cost = read_number(j["summary"]["cost"], "summary.cost");
    if (j.contains("unassigned")) out.unassigned = static_cast<int>(expect_array(j["unassigned"], "unassigned").size());
    std::vector<int> served(static_cast<size_t>(inst.num_users()) + 1, 0);
    std::vector<char> vehicle_used(static_cast<size_t>(inst.num_vehicles()), 0);
    const nlohmann::json& routes = expect_array(j["routes"], "routes");
    for (size_t r = 0; r < routes.size(); ++r) {
      const std::string rp = path_index("routes", r);
      if (!routes[r].is_object() || !routes[r].contains("vehicle")) fail(rp, "a route without \"vehicle\"");
      const int v = read_int(routes[r]["vehicle"], rp + ".vehicle");
      if (v < 1 || v > inst.num_vehicles()) fail(rp + ".vehicle", "no vehicle " + std::to_string(v) + " in the day");
      if (vehicle_used[static_cast<size_t>(v - 1)]++)
        fail(rp + ".vehicle", "vehicle " + std::to_string(v) + " has two routes");
      Route route;
      route.vehicle = v - 1;
      if (!routes[r].contains("steps")) fail(rp, "a route without \"steps\"");
      const nlohmann::json& steps = expect_array(routes[r]["steps"], rp + ".steps");
      for (size_t s = 0; s < steps.size(); ++s) {
        const std::string sp = path_index(rp + ".steps", s);
        if (!steps[s].is_object()) fail(sp, "a step must be an object");
        if (!steps[s].contains("type")) fail(sp, "a step without \"type\"");
        const std::string type = read_string(steps[s]["type"], sp + ".type");
        if (type == "start" || type == "end" || type == "break") continue;
        if (type != "job") fail(sp + ".type", "\"" + type + "\": only jobs are exported");
        const int id =
            read_int(steps[s].contains("id") ? steps[s]["id"] : steps[s].value("job", nlohmann::json()), sp + ".id");
        if (id < 1 || id > inst.num_users()) fail(sp + ".id", "no job " + std::to_string(id) + " in the day");
        if (served[static_cast<size_t>(id)]++) fail(sp + ".id", "job " + std::to_string(id) + " is served twice");
        route.users.push_back(id);
      }
      if (!route.users.empty()) out.plan.routes.push_back(std::move(route));
    }
  } catch (const InputError& e) {
    if (std::string(e.what()).rfind(where, 0) == 0) throw;
    throw InputError(where, e.what());
  }
  std::sort(out.plan.routes.begin(), out.plan.routes.end(),
            [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
  return out;
}

}  // namespace nctd::io
