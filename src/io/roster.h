#pragma once
// A day from a facility's spreadsheets (`nctd import`, docs/IMPORT.md): the
// roster (one row per user), the fleet and optionally the incompatible pairs,
// each a CSV file with a header row; columns in any order.
//
//   roster: id, pickup, arrive_by, task (required); lat + lng, or x + y (km);
//           name, wheelchair (io/yes_no.h; empty: no), seats (empty: 1),
//           notes (free text, travels to every output), max_ride (minutes;
//           empty: none), vehicle (a fleet id the user must ride in), days
//           (io/attendance.h: the weekdays or dates the user comes; empty:
//           every day). A drop-off roster (direction dropoff): dropoff and
//           depart_after in place of pickup and arrive_by.
//   fleet:  id, wheelchair_seats, normal_seats; available_from,
//           available_until, driver (the driver's name)
//   pairs:  a, b (user ids that must not ride together)
// Any other column of the roster or the fleet is kept as text, per user or
// vehicle, in `extra` (by its header as written); with `strict` it is an
// error instead.
//
// Times are HH:MM or HH:MM:SS (or minutes since midnight as a number). Every
// problem of every file is found in one pass and reported together, each
// named by file, line and column; nothing is written when there is one.
#include <map>
#include <string>
#include <vector>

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
  bool strict = false;  // an unknown column is an error (as before issue 34), not kept as extra text
  std::string date;     // YYYY-MM-DD: keep only the users whose `days` include it ("": everyone)
  // Files given as text, by the path that names them above (and in the messages): read from here rather than
  // from disk (the service's POST /import, which reads no file of its host).
  std::map<std::string, std::string> texts;
};

// What the import did beyond the day itself, for the command to tell the dispatcher.
struct RosterImportNotes {
  std::vector<std::string> roster_extra, fleet_extra;  // the columns kept as extra text, as headed
  bool has_days = false;                               // the roster has a days column
  size_t listed = 0, absent = 0;                       // users in the roster, and those --date left out
  std::vector<std::string> lines;                      // each of the above as one line of text
};

// The day, checked as every instance is (io::build_instance). InputError
// listing every problem found otherwise.
InstanceSpec import_roster(const RosterRequest& request, RosterImportNotes* notes = nullptr);

}  // namespace nctd::io
