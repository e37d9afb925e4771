#pragma once
// Parses JSON text strictly: malformed text names the line and column, a
// number too large for a double (1e999) and a repeated key (which plain
// nlohmann would silently resolve to the last value) name the JSON path.
#include <nlohmann/json.hpp>
#include <string>

namespace nctd::io {

// Throws InputError: path "" with "malformed JSON at line L, column C: ...",
// or the JSON path of an out-of-range number or a duplicate key.
nlohmann::json parse_json_text(const std::string& text);

}  // namespace nctd::io
