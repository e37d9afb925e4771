#include "io/travel_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "io/csv.h"
#include "io/files.h"
#include "io/json_fields.h"
#include "io/json_text.h"

namespace nctd::io {

using nlohmann::json;

namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

std::string_view without_bom(std::string_view text) {
  if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) text.remove_prefix(kByteOrderMark.size());
  return text;
}

std::string_view trimmed(std::string_view s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool looks_like_json(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '{';
}

// One CSV value; nullopt when it is not a number at all (a header's label).
std::optional<double> csv_number(std::string_view field, const std::string& where) {
  double v = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || end != field.data() + field.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range)
    throw InputError(where, "number out of range: \"" + std::string(field) + "\"");
  if (ec != std::errc()) return std::nullopt;
  return v;
}

struct CsvLine {
  size_t number;  // 1-based line in the file
  std::vector<std::string> fields;
};

// The rows of io::parse_csv (quotes, CRLF, BOM), fields trimmed, rows of blanks skipped.
std::vector<CsvLine> csv_lines(const std::string& text) {
  std::vector<CsvLine> lines;
  for (CsvRow& row : parse_csv(text, "")) {
    CsvLine line{static_cast<size_t>(row.line), {}};
    bool blank = true;
    for (const std::string& f : row.fields) {
      line.fields.emplace_back(trimmed(f));
      blank = blank && line.fields.back().empty();
    }
    if (!blank) lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

TravelMatrix parse_osrm_table(const std::string& text) {
  const json j = parse_json_text(std::string(without_bom(text)));
  if (!j.is_object()) throw InputError("", "expected an OSRM table response (a JSON object), got " + describe(j));
  const auto code = j.find("code");
  if (code == j.end()) throw InputError("code", "required (an OSRM table response has \"code\": \"Ok\")");
  const std::string code_text = read_string(*code, "code");
  if (code_text != "Ok") {
    const auto message = j.find("message");
    const std::string said =
        message != j.end() && message->is_string() ? "\"" + message->get<std::string>() + "\"" : "no message";
    throw InputError("code", "OSRM answered \"" + code_text + "\", not \"Ok\": " + said);
  }
  const auto durations = j.find("durations");
  if (durations == j.end()) throw InputError("durations", "required (ask OSRM for annotations=duration)");
  const json& rows = expect_array(*durations, "durations");
  std::vector<std::vector<double>> minutes;
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string rpath = path_index("durations", r);
    const json& row = expect_array(rows[r], rpath);
    std::vector<double> values;
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string cpath = path_index(rpath, c);
      if (row[c].is_null())
        throw InputError(cpath, "null: OSRM found no route from node " + std::to_string(r) + " to node " +
                                    std::to_string(c) + " (unreachable; check that location)");
      const double seconds = read_number(row[c], cpath);
      if (seconds < 0) throw InputError(cpath, "must be >= 0 seconds, got " + num(seconds));
      if (seconds / 60.0 > limits::kMaxMinutes)
        throw InputError(cpath, "must be at most " + detail::fmtnum(60 * limits::kMaxMinutes) +
                                    " seconds (nctd's limit of " + detail::fmtnum(limits::kMaxMinutes) +
                                    " minutes), got " + num(seconds));
      values.push_back(seconds / 60.0);
    }
    minutes.push_back(std::move(values));
  }
  return TravelMatrix::from_rows(minutes, minutes.size(), "durations");
}

TravelMatrix parse_csv_table(const std::string& text) {
  std::vector<CsvLine> lines = csv_lines(text);
  if (!lines.empty() && !csv_number(lines.front().fields.front(), "line " + std::to_string(lines.front().number)))
    lines.erase(lines.begin());  // the header
  if (lines.empty()) throw InputError("", "no rows of travel times");
  const size_t width = lines.front().fields.size();
  std::vector<std::vector<double>> minutes;
  for (const CsvLine& line : lines) {
    const std::string at_line = "line " + std::to_string(line.number);
    if (line.fields.size() != width)
      throw InputError(at_line, "has " + std::to_string(line.fields.size()) + " values, line " +
                                    std::to_string(lines.front().number) + " has " + std::to_string(width) +
                                    " (every row must be equally long)");
    std::vector<double> values;
    for (size_t c = 0; c < width; ++c) {
      const std::string where = at_line + ", column " + std::to_string(c + 1);
      const std::optional<double> v = csv_number(line.fields[c], where);
      if (!v) throw InputError(where, "not a number: \"" + std::string(line.fields[c]) + "\"");
      if (!std::isfinite(*v)) throw InputError(where, "must be a finite number, got " + std::string(line.fields[c]));
      if (*v < 0) throw InputError(where, "must be >= 0 minutes, got " + std::string(line.fields[c]));
      if (*v > limits::kMaxMinutes) throw InputError(where, limits::above_max_minutes(std::string(line.fields[c])));
      values.push_back(*v);
    }
    minutes.push_back(std::move(values));
  }
  if (minutes.size() != width)
    throw InputError("", "has " + std::to_string(minutes.size()) + " rows of " + std::to_string(width) +
                             " values; a travel table is square (the facility, then the users)");
  return TravelMatrix::from_rows(minutes, width, "table");
}

TravelMatrix load_travel_table(const std::string& path, size_t nodes) {
  const std::string text = read_text_file(path);
  const bool osrm = looks_like_json(without_bom(text));
  try {
    TravelMatrix table = osrm ? parse_osrm_table(text) : parse_csv_table(text);
    if (table.nodes() != nodes)
      throw InputError("", std::string(osrm ? "OSRM" : "CSV") + " travel table is " + std::to_string(table.nodes()) +
                               " x " + std::to_string(table.nodes()) + "; this day needs " + std::to_string(nodes) +
                               " x " + std::to_string(nodes) + " (the facility, then its " + std::to_string(nodes - 1) +
                               " users in the day file's order)");
    return table;
  } catch (const InputError& e) {
    throw in_file(e, path);
  }
}

}  // namespace nctd::io
