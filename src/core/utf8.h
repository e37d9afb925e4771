#pragma once
// UTF-8 checks for text that did not come through the JSON parser (CSV and
// VRPTW files, file names, options, HTTP request lines): nlohmann::json
// refuses to serialise a string that is not UTF-8 (type_error.316), so such
// bytes must be refused with a named error where they enter, or replaced
// where they are only echoed (io::dump_json). nlohmann exposes no validator,
// so this is RFC 3629's table: no overlong forms, no surrogates, at most
// U+10FFFF.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace nctd {

// The byte offset of the first byte that does not start or continue a valid
// UTF-8 sequence; nullopt when the whole text is UTF-8.
std::optional<size_t> invalid_utf8_offset(std::string_view text);

// "line L, column C" of a byte offset (1-based; CR, LF and CRLF each end a
// line; columns count bytes).
std::string line_column_at(std::string_view text, size_t offset);

// "not UTF-8 at line L, column C (byte 0x82)", or "" when the text is UTF-8.
std::string utf8_problem(std::string_view text);

// Whether the text is UTF-16 (as Windows tools save "Unicode" text): it starts with a byte-order mark (FF FE or
// FE FF), or one of its first two bytes is zero (ASCII in UTF-16 without a mark).
bool looks_utf16(std::string_view text);

// The text with every invalid byte shown as \xNN, for messages that quote
// input (so that a message is always UTF-8).
std::string printable_utf8(std::string_view text);

}  // namespace nctd
