#pragma once
// Minutes since midnight <-> "HH:MM"; elapsed seconds as "1h02m" for progress lines.
#include <optional>
#include <string>
#include <string_view>

namespace nctd {

// Parses "H:MM" or "HH:MM" (hours 0-47, minutes 00-59); with allow_seconds
// also "HH:MM:SS" (seconds 00-59, as a fraction of the minute: spreadsheets
// write times so). nullopt when malformed.
std::optional<double> parse_clock(std::string_view text, bool allow_seconds = false);

// Formats minutes as "HH:MM" (rounded to the nearest minute), or "HH:MM:SS"
// when with_seconds is set. Negative values get a leading '-'.
std::string format_clock(double minutes, bool with_seconds = false);

// Seconds as "12s", "3m05s" or "1h02m" (rounded to the second); "?" for a
// negative or non-finite value (an ETA not known yet).
std::string format_duration(double seconds);

}  // namespace nctd
