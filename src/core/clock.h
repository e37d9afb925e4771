#pragma once
// Minutes since midnight <-> "HH:MM".
#include <optional>
#include <string>
#include <string_view>

namespace nctd {

// Parses "H:MM" or "HH:MM" (hours 0-47, minutes 00-59). nullopt when malformed.
std::optional<double> parse_clock(std::string_view text);

// Formats minutes as "HH:MM" (rounded to the nearest minute), or "HH:MM:SS"
// when with_seconds is set. Negative values get a leading '-'.
std::string format_clock(double minutes, bool with_seconds = false);

}  // namespace nctd
