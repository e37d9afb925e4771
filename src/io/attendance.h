#pragma once
// Which days a user comes (nctd import's `days` column, docs/IMPORT.md): weekdays (`mon tue fri`, `Mon,Wed`,
// `Monday`, Japanese `月水金`, `月曜日`), dates (`2026-12-24;2026-12-28`, also `2026/12/24` as Excel in Japan
// writes them), or both: a user comes on each weekday listed and on each date listed. Tokens are separated
// by spaces, commas, semicolons, `、` or `・`; fullwidth letters and digits read as ASCII. An empty cell
// lists nothing: the user comes every day.
#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nctd::io {

using Date = std::chrono::year_month_day;

struct Attendance {
  std::array<bool, 7> weekdays{};  // indexed by std::chrono::weekday::c_encoding(): 0 Sunday .. 6 Saturday
  std::vector<Date> dates;
  bool every_day() const;  // nothing listed
  bool attends(const Date& day) const;
};

// The cell read, or nullopt with `problem` saying which token is neither a weekday nor a date.
std::optional<Attendance> parse_attendance(std::string_view cell, std::string& problem);

// YYYY-MM-DD (or YYYY/MM/DD; month and day of one or two digits), a real calendar date; nullopt otherwise.
std::optional<Date> parse_date(std::string_view text);
std::string format_date(const Date& day);   // YYYY-MM-DD
std::string weekday_name(const Date& day);  // "Mon" .. "Sun"

}  // namespace nctd::io
