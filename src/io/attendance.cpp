#include "io/attendance.h"

#include <cstdio>

#include "io/text_cells.h"

namespace nctd::io {

namespace {

// By c_encoding: Sunday first.
constexpr std::array<std::string_view, 7> kShort = {"sun", "mon", "tue", "wed", "thu", "fri", "sat"};
constexpr std::array<std::string_view, 7> kLong = {"sunday",   "monday", "tuesday", "wednesday",
                                                   "thursday", "friday", "saturday"};
constexpr std::array<std::string_view, 7> kKanji = {"日", "月", "火", "水", "木", "金", "土"};

bool is_separator(std::string_view s, size_t i, size_t& width) {
  width = 1;
  const char c = s[i];
  if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ';') return true;
  width = 3;
  for (std::string_view sep : {"、", "・", "\xE3\x80\x80"})  // and the ideographic space U+3000
    if (s.substr(i, 3) == sep) return true;
  return false;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// "月水金", "月曜日", "月曜・水曜" split already: one or more weekday kanji, each perhaps followed by 曜 or 曜日.
bool read_kanji_days(std::string_view token, std::array<bool, 7>& days) {
  if (token.empty()) return false;
  std::array<bool, 7> seen{};
  while (!token.empty()) {
    size_t d = 0;
    while (d < 7 && token.substr(0, kKanji[d].size()) != kKanji[d]) ++d;
    if (d == 7) return false;
    seen[d] = true;
    token.remove_prefix(kKanji[d].size());
    for (std::string_view suffix : {"曜日", "曜"})
      if (token.substr(0, suffix.size()) == suffix) {
        token.remove_prefix(suffix.size());
        break;
      }
  }
  for (size_t d = 0; d < 7; ++d) days[d] = days[d] || seen[d];
  return true;
}

bool read_token(std::string_view token, Attendance& a) {
  for (size_t d = 0; d < 7; ++d)
    if (token == kShort[d] || token == kLong[d]) {
      a.weekdays[d] = true;
      return true;
    }
  if (is_digit(token.front())) {
    const auto day = parse_date(token);
    if (day) a.dates.push_back(*day);
    return day.has_value();
  }
  return read_kanji_days(token, a.weekdays);
}

}  // namespace

bool Attendance::every_day() const {
  for (bool d : weekdays)
    if (d) return false;
  return dates.empty();
}

bool Attendance::attends(const Date& day) const {
  if (every_day()) return true;
  if (weekdays[std::chrono::weekday(std::chrono::sys_days(day)).c_encoding()]) return true;
  for (const Date& d : dates)
    if (d == day) return true;
  return false;
}

std::optional<Attendance> parse_attendance(std::string_view cell, std::string& problem) {
  const std::string text = fold_ascii(trim_spaces(cell));
  Attendance a;
  const std::string_view s = text;
  size_t start = 0, width = 0;
  for (size_t i = 0; i <= s.size();) {
    if (i < s.size() && !is_separator(s, i, width)) {
      ++i;
      continue;
    }
    const std::string_view token = s.substr(start, i - start);
    if (!token.empty() && !read_token(token, a)) {
      problem = "\"" + std::string(token) +
                "\" is neither a weekday (mon tue wed thu fri sat sun, or 月火水木金土日) nor a date (YYYY-MM-DD)";
      return std::nullopt;
    }
    if (i == s.size()) break;
    i += width;
    start = i;
  }
  return a;
}

std::optional<Date> parse_date(std::string_view s) {
  // YYYY, a separator, 1-2 digits, the same separator, 1-2 digits; nothing else.
  size_t i = 0;
  const auto digits = [&](size_t min, size_t max, int& value) {
    size_t n = 0;
    value = 0;
    while (i < s.size() && is_digit(s[i]) && n < max) value = value * 10 + (s[i++] - '0'), ++n;
    return n >= min && (i == s.size() || !is_digit(s[i]));
  };
  int y = 0, m = 0, d = 0;
  if (!digits(4, 4, y) || i >= s.size() || (s[i] != '-' && s[i] != '/')) return std::nullopt;
  const char sep = s[i++];
  if (!digits(1, 2, m) || i >= s.size() || s[i++] != sep || !digits(1, 2, d) || i != s.size()) return std::nullopt;
  const Date day{std::chrono::year(y), std::chrono::month(static_cast<unsigned>(m)),
                 std::chrono::day(static_cast<unsigned>(d))};
  if (!day.ok()) return std::nullopt;
  return day;
}

std::string format_date(const Date& day) {
  char text[40];
  std::snprintf(text, sizeof text, "%04d-%02u-%02u", static_cast<int>(day.year()), static_cast<unsigned>(day.month()),
                static_cast<unsigned>(day.day()));
  return text;
}

std::string weekday_name(const Date& day) {
  std::string name(kShort[std::chrono::weekday(std::chrono::sys_days(day)).c_encoding()]);
  name[0] = static_cast<char>(name[0] - 'a' + 'A');
  return name;
}

}  // namespace nctd::io
