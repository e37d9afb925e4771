#pragma once
// Every bound nctd puts on its input, in one place (docs/RELIABILITY.md lists
// them). Validation messages print these constants, so the rule a user reads
// and the rule that is enforced cannot drift apart.
//
// Why bounds at all: a finite number is not yet a usable one. Coordinates of
// 1e308 km or a speed of 1e-320 km/h are finite, yet their travel times are
// infinite; a pickup at 1e50 minutes makes every sum over a route lose all its
// minutes to rounding. Within these bounds every time, every sum of times over
// a route and every big-M of the MILP stays finite and exact to well below the
// one time tolerance (core/tolerance.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/fmt_detail.h"

namespace nctd::limits {

// Any time in minutes: pickup, arrive_by, window bounds, task, the params
// alpha, beta, gamma, and every travel time (given or derived). 1e6 minutes is
// almost two years, far beyond any day.
inline constexpr double kMaxMinutes = 1e6;

// Planar coordinates x, y in km: |x|, |y| <= 1e5 (the Earth's circumference
// is 4e4 km).
inline constexpr double kMaxPlanarKm = 1e5;

// params.speed_kmh: from a walking tortoise to ten times an airliner.
inline constexpr double kMinSpeedKmh = 1e-3;
inline constexpr double kMaxSpeedKmh = 1e4;

// Objective weights (params.w_*, --weights).
inline constexpr double kMaxWeight = 1e6;

// Users in one day. The Instance holds (N+1)^2 travel times and two (N+1)^2
// flag tables (about 10 (N+1)^2 bytes: 250 MB at 5000), and `nctd generate`
// proves feasibility with an O(N^2) cheapest insertion (4.5 s at 5000 users,
// measured in docs/RELIABILITY.md).
inline constexpr int kMaxUsers = 5000;

// Trips one vehicle may make in a morning (params.max_trips): the search keeps a slot per vehicle and trip, so
// the fleet it works on is this many times the day's.
inline constexpr int kMaxTrips = 8;

// Nesting of JSON arrays and objects in any document nctd reads (a day, a
// plan, a service request): the deepest the formats use is 5, an envelope
// adds 1. Refused while parsing, before anything recurses over the tree
// (issue 31: 100 000 nested objects crashed `nctd serve` by stack overflow).
inline constexpr int kMaxJsonDepth = 64;

// Bytes nctd reads from one input file, unless the environment variable
// kMaxInputBytesVariable says otherwise (a positive integer).
inline constexpr uint64_t kDefaultMaxInputBytes = uint64_t{256} << 20;  // 256 MiB
inline constexpr const char* kMaxInputBytesVariable = "NCTD_MAX_INPUT_BYTES";

// "[0, 1000000] minutes", "[0, 1000000]" (no unit) and the like, for messages.
inline std::string range_text(double lo, double hi, const std::string& unit = "") {
  return "[" + detail::fmtnum(lo) + ", " + detail::fmtnum(hi) + "]" + (unit.empty() ? "" : " " + unit);
}

// The rule a time above kMaxMinutes breaks: "must be at most 1000000 minutes
// (nctd's limit), got 1e+50", with `got` as the input wrote it or as printed.
inline std::string above_max_minutes(const std::string& got) {
  return "must be at most " + detail::fmtnum(kMaxMinutes) + " minutes (nctd's limit), got " + got;
}

}  // namespace nctd::limits
