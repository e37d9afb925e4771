#pragma once
// Asks an OSRM server for a day's road times (issue 34, `nctd matrix --osrm`):
// GET <url>/table/v1/<profile>/<lng,lat of the facility>;<lng,lat of each
// user>?annotations=duration, the nodes in the day's order, by Debian's
// cpp-httplib. The answer is read by io::parse_osrm_table (seconds to
// minutes, a null cell or a code other than "Ok" is an error naming it).
#include <string>

#include "core/instance.h"
#include "core/travel_matrix.h"

namespace nctd::service {

struct OsrmRequest {
  std::string url;  // http://host[:port][/prefix], the server's base
  std::string profile = "driving";
  double timeout_s = 30;
};

// The (N+1) x (N+1) matrix in minutes. InputError naming "--osrm" for a day
// without lat/lng coordinates, a URL that is not http://host[:port][/path], an
// unreachable server or an HTTP status other than 200 (with OSRM's message
// where it sent one), and the answer's own errors (from parse_osrm_table).
TravelMatrix osrm_travel_matrix(const InstanceSpec& day, const OsrmRequest& request);

// The request path for a day (for tests and the error messages).
std::string osrm_table_path(const InstanceSpec& day, const std::string& prefix, const std::string& profile);

}  // namespace nctd::service
