#pragma once
// Parses JSON text strictly: malformed text names the line and column, a
// number too large for a double (1e999) and a repeated key (which plain
// nlohmann would silently resolve to the last value) name the JSON path.
#include <nlohmann/json.hpp>
#include <string>

namespace nctd::io {

// Throws InputError: path "" with "malformed JSON at line L, column C: ...",
// or the JSON path of an out-of-range number or a duplicate key. Text that is
// not UTF-8 (or is UTF-16) is refused with its line and column, and nesting
// deeper than limits::kMaxJsonDepth with the path where it passes the limit.
nlohmann::json parse_json_text(const std::string& text);

// j.dump(indent), except that bytes that are not UTF-8 become U+FFFD instead
// of throwing type_error.316: the one way from text that may echo input (an
// error message, a request path) to JSON.
std::string dump_json(const nlohmann::json& j, int indent = -1);

}  // namespace nctd::io
