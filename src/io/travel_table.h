#pragma once
// Road-network travel tables: the provider that replaces the SPEC §1 default
// with times measured along roads, read from a file that another tool wrote.
// The table is (N+1) x (N+1) in the day's node order: row/column 0 the
// facility, then the users as listed in the day file. The diagonal is checked
// like any cell, then taken as 0. No detour factor applies (the times already
// follow the roads).
//
// Two formats, told apart by content: text whose first non-blank character
// is '{' is an OSRM table response, anything else a CSV matrix.
//
// OSRM (the `table` service, GET /table/v1/driving/<facility>;<users...>):
//   {"code": "Ok", "durations": [[0, 312.4, ...], ...], ...}
//   durations are SECONDS, converted to minutes (s / 60). A null cell
//   (OSRM found no route) is an error naming it ("durations[3][5]"); a code
//   other than "Ok" is an error quoting OSRM's message. Other keys
//   (distances, sources, destinations, ...) are ignored.
//
// CSV: MINUTES, one row per line, values separated by commas; spaces and tabs
// around a value, a UTF-8 byte-order mark, '\r\n' line ends and blank lines
// are allowed. The first line is a header, and is skipped, when its first
// value is not a number (e.g. "from,facility,u01,u02" or ",0,1,2"). Every
// other value must be a finite number >= 0, every row equally long and the
// table square; errors name the line and column (1-based, as an editor shows
// them): "line 4, column 2: not a number: \"x\"".
#include <cstddef>
#include <string>

#include "core/travel_matrix.h"

namespace nctd::io {

// Parse one format; InputError with the JSON path or "line L, column C".
TravelMatrix parse_osrm_table(const std::string& text);
TravelMatrix parse_csv_table(const std::string& text);

// Reads the file, parses it in the format its content shows, and checks it has
// `nodes` rows and columns. Every error names the file; a wrong size also says
// the size the day needs.
TravelMatrix load_travel_table(const std::string& path, size_t nodes);

}  // namespace nctd::io
