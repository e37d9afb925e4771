#pragma once
// A day from a facility's spreadsheets (`nctd import`, docs/IMPORT.md): the
// roster (one row per user), the fleet and optionally the incompatible pairs,
// each a CSV file with a header row; columns in any order.
//
//   roster: id, pickup, arrive_by, task (required); lat + lng, or x + y (km);
//           name, wheelchair (yes/no, true/false, 1/0, y/n; empty: no), seats
//           (empty: 1), notes (free text, travels to every output), max_ride
//           (minutes; empty: none), vehicle (a fleet id the user must ride in)
//           A drop-off roster (direction dropoff): dropoff and depart_after in
//           place of pickup and arrive_by.
//   fleet:  id, wheelchair_seats, normal_seats
//   pairs:  a, b (user ids that must not ride together)
//
// Times are HH:MM or HH:MM:SS (or minutes since midnight as a number). Every
// problem of every file is found in one pass and reported together, each
// named by file, line and column; nothing is written when there is one.
#include <string>

#include "core/instance.h"
#include "io/text_encoding.h"

namespace nctd::io {

struct RosterRequest {
  std::string roster, fleet, pairs;  // pairs: "" for none
  std::string facility;              // "LAT,LNG" (or "X,Y" for a planar roster)
  std::string name;                  // the day's name; default: the roster file's stem
  Direction direction = Direction::Pickup;
  // Of all three files (io/text_encoding.h): UTF-8, or CP932 (Shift-JIS as Excel in Japan saves "CSV").
  TextEncoding encoding = TextEncoding::Utf8;
};

// The day, checked as every instance is (io::build_instance). InputError
// listing every problem found otherwise.
InstanceSpec import_roster(const RosterRequest& request);

}  // namespace nctd::io
