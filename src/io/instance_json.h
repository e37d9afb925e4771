#pragma once
// The instance file of SPEC §7 ("format": "nctd-instance/1"), both ways.
//
// Reading checks the JSON itself — structure, types, unknown keys (at every
// level), "HH:MM" times, one coordinate kind — and leaves the semantic rules
// (duplicate ids, negative times, matrix size, ...) to the Instance
// constructor, which reports them with the same JSON-path convention.
//
// Per user, required: id, arrive_by, task; pickup unless window is given.
// Optional: name, wheelchair (default false), window [earliest, latest],
// seats (default 1), and lat/lng or x/y (absent only with travel_minutes).
// Per vehicle, required: id, wheelchair_seats, normal_seats.
#include <nlohmann/json.hpp>
#include <string>

#include "core/instance.h"

namespace nctd::io {

inline constexpr const char* kInstanceFormat = "nctd-instance/1";

// Throws InputError(path, rule) for any rejected input.
InstanceSpec parse_instance(const nlohmann::json& j);

// Where a loaded day's travel times come from (the CLI's --travel-table and
// --detour); the defaults give SPEC §1's own precedence.
struct LoadOptions {
  std::string travel_table;  // road table file (io/travel_table.h); empty: none
  double detour = 1;         // crow-flies correction (io/travel_providers.h)
};

// Reads, parses and validates the file, then builds the Instance
// (io::build_instance) with the table, if any, in place of the default
// provider. Errors name the file and the JSON path (malformed JSON: the line
// and column); a table's errors name the table file.
Instance load_instance(const std::string& path, const LoadOptions& options = {});

// Users to add to a day (nctd replan --add): one user object, an array of
// them, or {"users": [...]}, each in the day's form (its direction's keys,
// its kind of coordinates). Paths are "users[i]..." as in a day file.
std::vector<UserSpec> parse_users(const nlohmann::json& j, Direction direction, CoordKind coords);

// SPEC §7 form; parse_instance(instance_to_json(s)) == s exactly.
nlohmann::json instance_to_json(const InstanceSpec& spec);

}  // namespace nctd::io
