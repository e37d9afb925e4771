#include "report/exports.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <set>

#include "core/clock.h"
#include "core/errors.h"
#include "io/csv.h"
#include "report/plan_view.h"

namespace nctd::report {

namespace {

nlohmann::json lng_lat(const Point& p) { return nlohmann::json::array({p.b, p.a}); }

double minutes(double value) { return std::round(value * 100) / 100; }  // to the 1/100 min the schedule shows

// The columns after notes (issue 34): `driver` when a vehicle of the day names one, then every extra text a
// user of the day has, by name (a name that is already a column of the schedule gets "extra." before it).
struct TrailingColumns {
  bool driver = false;
  std::vector<std::string> extra;  // the keys, sorted
  std::string header;              // ",driver,address,phone" or ""

  TrailingColumns(const Instance& inst, const std::string& base) {
    for (int k = 0; k < inst.num_vehicles(); ++k) driver = driver || !inst.vehicle(k).driver.empty();
    std::set<std::string> keys;
    for (int u = 1; u <= inst.num_users(); ++u)
      for (const auto& [key, value] : inst.user(u).extra) keys.insert(key);
    extra.assign(keys.begin(), keys.end());
    std::set<std::string> taken;
    for (size_t at = 0, end; at <= base.size(); at = end + 1) {
      end = std::min(base.find(',', at), base.size());
      taken.insert(base.substr(at, end - at));
    }
    if (driver) header += ",driver", taken.insert("driver");
    for (const std::string& key : extra) header += "," + io::csv_text_cell(taken.count(key) ? "extra." + key : key);
  }
  std::string cells(const Instance& inst, int user, int vehicle) const {
    std::string s;
    if (driver) s += "," + (vehicle >= 0 ? io::csv_text_cell(inst.vehicle(vehicle).driver) : std::string());
    const auto& mine = inst.user(user).extra;
    for (const std::string& key : extra) {
      const auto it = mine.find(key);
      s += "," + (it == mine.end() ? std::string() : io::csv_text_cell(it->second));
    }
    return s;
  }
};

}  // namespace

std::string geojson_export(const Instance& inst, const Evaluation& ev) {
  if (inst.coords() != CoordKind::LatLng || !inst.spec().facility)
    throw InputError("--format",
                     "geojson needs a day with lat/lng locations; this day has " +
                         std::string(inst.coords() == CoordKind::Planar ? "x/y km coordinates" : "no coordinates") +
                         " (use --format csv)");
  for (int u = 1; u <= inst.num_users(); ++u)
    if (!inst.user(u).location)
      throw InputError("--format", "geojson needs every user's location; user " + inst.user_id(u) + " has none");
  const PlanView v = plan_view(inst, ev);
  nlohmann::json features = nlohmann::json::array();
  features.push_back({{"type", "Feature"},
                      {"geometry", {{"type", "Point"}, {"coordinates", lng_lat(*v.facility)}}},
                      {"properties", {{"kind", "facility"}, {"day", v.day}}}});
  for (size_t r = 0; r < v.routes.size(); ++r) {
    const RouteRow& route = v.routes[r];
    nlohmann::json line = nlohmann::json::array({lng_lat(*v.facility)});
    for (const StopRow& st : v.stops)
      if (st.route == static_cast<int>(r)) line.push_back(lng_lat(*st.location));
    line.push_back(lng_lat(*v.facility));
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(line)}}},
                        {"properties",
                         {{"kind", "route"},
                          {"vehicle", route.vehicle},
                          {"users", route.users},
                          {"leaves", format_clock(route.leaves)},
                          {"returns", format_clock(route.returns)},
                          {"ot_min", minutes(route.ot)}}}});
  }
  for (const StopRow& st : v.stops) {
    nlohmann::json properties = {{"kind", "stop"},
                                 {"vehicle", v.routes[static_cast<size_t>(st.route)].vehicle},
                                 {"order", st.order},
                                 {"user", st.user},
                                 {"name", st.name},
                                 {"notes", st.notes},
                                 {"wheelchair", st.wheelchair},
                                 {"seats", st.seats},
                                 {v.dropoff ? "dropoff" : "pickup", format_clock(st.pickup)},
                                 {"window", format_clock(st.window_open) + "-" + format_clock(st.window_close)},
                                 {"ride_min", minutes(st.ride)}};
    if (!st.extra.empty()) properties["extra"] = st.extra;  // address, phone, ... (docs/PROBLEM.md §7)
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", lng_lat(*st.location)}}},
                        {"properties", std::move(properties)}});
  }
  for (int u : v.unassigned)
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", lng_lat(*inst.user(u).location)}}},
                        {"properties",
                         {{"kind", "unassigned"},
                          {"user", inst.user_id(u)},
                          {"name", inst.user(u).name},
                          {"notes", inst.user(u).notes},
                          {"wheelchair", inst.user(u).wheelchair}}}});
  return nlohmann::json({{"type", "FeatureCollection"}, {"features", std::move(features)}}).dump(1) + "\n";
}

std::string schedule_csv(const Instance& inst, const Evaluation& ev) {
  const PlanView v = plan_view(inst, ev);
  const std::string base = inst.is_dropoff() ? kDropoffScheduleCsvHeader : kScheduleCsvHeader;
  const TrailingColumns more(inst, base);
  std::string s = base + more.header + "\n";
  for (const StopRow& st : v.stops)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.2f},{},{}{}\n",
                     io::csv_text_cell(v.routes[static_cast<size_t>(st.route)].vehicle), st.order,
                     io::csv_text_cell(st.user), io::csv_text_cell(st.name), format_clock(st.pickup),
                     format_clock(st.window_open), format_clock(st.window_close), format_clock(st.requested),
                     format_clock(st.arrive_by), st.wheelchair ? "yes" : "no", st.seats, st.ride,
                     format_clock(v.routes[static_cast<size_t>(st.route)].returns), io::csv_text_cell(st.notes),
                     more.cells(inst, st.node, v.routes[static_cast<size_t>(st.route)].vehicle_index));
  // Users no route serves: a row without a vehicle, so the sheet still lists everyone.
  for (int u : v.unassigned)
    s += fmt::format(
        ",,{},{},,{},{},{},{},{},{},,,{}{}\n", io::csv_text_cell(inst.user_id(u)), io::csv_text_cell(inst.user(u).name),
        format_clock(inst.earliest(u)), format_clock(inst.latest(u)), format_clock(inst.requested(u)),
        format_clock(inst.is_dropoff() ? inst.depart_after(u) : inst.arrive_by(u)), inst.wheelchair(u) ? "yes" : "no",
        inst.seats(u), io::csv_text_cell(inst.user(u).notes), more.cells(inst, u, -1));
  return s;
}

}  // namespace nctd::report
