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
// are allowed. Every value must be a finite number >= 0; errors name the line
// and column (1-based, as an editor shows them): "line 4, column 2: not a
// number: \"x\"". Three layouts (docs/ROAD_TIMES.md):
//   - no header (the first value is a number): the day file's order, square;
//   - a header of node indices (",0,1,2"): the same, named so;
//   - keyed by id (issue 34): a header naming the columns by "facility" and
//     the day's user ids, in any order, after an optional corner cell; rows
//     labelled by id in their first field (any order), or unlabelled in the
//     columns' order. Every node of the day must have its row and column (an
//     error names the one missing); a label given twice is an error; labels
//     the day does not have are ignored, so one roster-wide table serves every
//     day made from the roster (and `replan --add`).
#include <cstddef>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/travel_matrix.h"

namespace nctd::io {

// Parse one format; InputError with the JSON path or "line L, column C".
TravelMatrix parse_osrm_table(const std::string& text);
TravelMatrix parse_csv_table(const std::string& text);

// A CSV table for the day whose nodes are `node_ids` (table_node_ids): any of
// the layouts above, the result in the day's node order.
TravelMatrix parse_csv_table_for(const std::string& text, const std::vector<std::string>& node_ids);

// The names a table keys a day's nodes by: "facility", then the user ids.
std::vector<std::string> table_node_ids(const InstanceSpec& spec);

// The id-keyed CSV of a day's matrix (minutes, full precision): a corner cell
// "from\\to", the columns "facility" and the user ids, one labelled row per
// node; what `nctd matrix` writes and load_travel_table reads back exactly.
std::string travel_table_csv(const std::vector<std::string>& node_ids, const TravelMatrix& minutes);

// Reads the file, parses it in the format its content shows, and gives the
// day's matrix (an OSRM response must be in the day's node order). Every error
// names the file; a wrong size also says the size the day needs.
TravelMatrix load_travel_table(const std::string& path, const std::vector<std::string>& node_ids);

}  // namespace nctd::io
