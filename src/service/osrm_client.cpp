#include "service/osrm_client.h"

#include <httplib.h>

#include <cstdio>

#include "core/errors.h"
#include "io/json_fields.h"
#include "io/travel_table.h"

namespace nctd::service {

namespace {

struct Base {
  std::string host_port, prefix;  // "http://host:port", "/osrm" (no trailing '/')
};

Base split_url(const std::string& url) {
  const std::string scheme = "http://";
  if (url.rfind(scheme, 0) != 0)
    throw InputError("--osrm", "expected http://host[:port][/path], got \"" + url +
                                   "\" (https is not built in: put a local OSRM or a proxy in front)");
  const size_t slash = url.find('/', scheme.size());
  Base b{url.substr(0, slash), slash == std::string::npos ? "" : url.substr(slash)};
  while (!b.prefix.empty() && b.prefix.back() == '/') b.prefix.pop_back();
  if (b.host_port.size() == scheme.size()) throw InputError("--osrm", "no host in \"" + url + "\"");
  return b;
}

std::string lng_lat(const Point& p) {  // OSRM wants longitude first
  char text[64];
  std::snprintf(text, sizeof text, "%.7f,%.7f", p.b, p.a);
  return text;
}

}  // namespace

std::string osrm_table_path(const InstanceSpec& day, const std::string& prefix, const std::string& profile) {
  if (day.coords != CoordKind::LatLng || !day.facility)
    throw InputError("--osrm", "needs a day with lat/lng coordinates (OSRM routes on a map); this day has " +
                                   std::string(day.coords == CoordKind::Planar ? "planar x/y" : "no") + " coordinates");
  std::string path = prefix + "/table/v1/" + profile + "/" + lng_lat(*day.facility);
  for (const UserSpec& u : day.users) {
    if (!u.location) throw InputError("--osrm", "user \"" + u.id + "\" has no location");
    path += ";" + lng_lat(*u.location);
  }
  return path + "?annotations=duration";
}

TravelMatrix osrm_travel_matrix(const InstanceSpec& day, const OsrmRequest& request) {
  const Base base = split_url(request.url);
  const std::string path = osrm_table_path(day, base.prefix, request.profile);
  httplib::Client client(base.host_port);
  const auto seconds = static_cast<time_t>(request.timeout_s);
  const auto micros = static_cast<time_t>((request.timeout_s - static_cast<double>(seconds)) * 1e6);
  client.set_connection_timeout(seconds, micros);
  client.set_read_timeout(seconds, micros);
  const httplib::Result answer = client.Get(path);
  if (!answer)
    throw InputError("--osrm", "no answer from " + base.host_port + " (" + httplib::to_string(answer.error()) + ")");
  if (answer->status != 200) {
    std::string said;
    try {
      const nlohmann::json j = nlohmann::json::parse(answer->body);
      if (j.is_object() && j.contains("message") && j["message"].is_string())
        said = ": " + j["message"].get<std::string>();
    } catch (const nlohmann::json::exception&) {
    }
    throw InputError("--osrm", base.host_port + " answered HTTP " + std::to_string(answer->status) + said);
  }
  TravelMatrix minutes = [&] {
    try {
      return io::parse_osrm_table(answer->body);
    } catch (const InputError& e) {
      throw InputError("--osrm", std::string("the answer: ") + e.what());
    }
  }();
  if (minutes.nodes() != day.users.size() + 1)
    throw InputError("--osrm", "the answer is " + std::to_string(minutes.nodes()) + " x " +
                                   std::to_string(minutes.nodes()) + ", the day has " +
                                   std::to_string(day.users.size() + 1) + " nodes");
  return minutes;
}

}  // namespace nctd::service
