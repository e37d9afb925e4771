#pragma once
// Wall-clock timestamps for records (the experiment store, the access log).
#include <string>

namespace nctd {

// Now in UTC, ISO 8601 to the second: "2026-12-18T16:37:57Z".
std::string utc_now();

}  // namespace nctd
