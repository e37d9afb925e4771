#include "apps/travel_options.h"

#include <charconv>
#include <cmath>

namespace nctd::cli {

namespace {

// CLI11's Range lets NaN through (no comparison fails), so the factor is read here.
CLI::Validator detour_factor() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < 1)
          return "must be a finite number >= 1 (1 = straight line), got " + text;
        return {};
      },
      "FACTOR >= 1");
}

}  // namespace

void add_travel_options(CLI::App& cmd, io::LoadOptions& into) {
  CLI::Option* table =
      cmd.add_option("--travel-table", into.travel_table,
                     "road-network travel times replacing the day's own (SPEC §1): an OSRM table response\n"
                     "(JSON, durations in seconds) or a CSV of minutes, (N+1) x (N+1) with the facility first,\n"
                     "then the users in the day file's order (formats: src/io/travel_table.h)")
          ->check(CLI::ExistingFile);
  cmd.add_option("--detour", into.detour,
                 "multiply crow-flies travel times (lat/lng or x/y) by this factor, e.g. 1.3 for roads;\n"
                 "not with --travel-table or a day's travel_minutes")
      ->check(detour_factor())
      ->excludes(table);
}

}  // namespace nctd::cli
