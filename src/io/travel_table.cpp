#include "io/travel_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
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

namespace {

bool is_number(std::string_view field) { return csv_number(field, "").has_value(); }

// A table in the day file's order must have the day's size.
TravelMatrix of_size(TravelMatrix table, size_t nodes, const std::string& kind) {
  if (table.nodes() == nodes) return table;
  throw InputError("", kind + " travel table is " + std::to_string(table.nodes()) + " x " +
                           std::to_string(table.nodes()) + "; this day needs " + std::to_string(nodes) + " x " +
                           std::to_string(nodes) + " (the facility, then its " + std::to_string(nodes - 1) +
                           " users in the day file's order)" +
                           (kind == "CSV" ? ", or label the rows and columns by id" : ""));
}

// Whether labels are the node indices 0, 1, ..., n-1 in order (",0,1,2": the day-file order, named).
bool positional_labels(const std::vector<std::string>& labels) {
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != std::to_string(i)) return false;
  return true;
}

// label -> position among `labels`; a label given twice is an error naming both places.
std::map<std::string, size_t> label_positions(const std::vector<std::string>& labels, const std::string& what,
                                              const std::function<std::string(size_t)>& where) {
  std::map<std::string, size_t> out;
  for (size_t i = 0; i < labels.size(); ++i)
    if (const auto [it, fresh] = out.emplace(labels[i], i); !fresh)
      throw InputError(where(i), what + " \"" + labels[i] + "\" again (first at " + where(it->second) + ")");
  return out;
}

}  // namespace

TravelMatrix parse_csv_table_for(const std::string& text, const std::vector<std::string>& node_ids) {
  std::vector<CsvLine> lines = csv_lines(text);
  if (lines.empty() || is_number(lines.front().fields.front())) {  // no header: the day-file order
    return of_size(parse_csv_table(text), node_ids.size(), "CSV");
  }
  const CsvLine header = lines.front();
  lines.erase(lines.begin());
  if (lines.empty()) throw InputError("", "no rows of travel times below the header");
  const bool rows_labelled =
      std::all_of(lines.begin(), lines.end(), [](const CsvLine& l) { return !is_number(l.fields.front()); });
  const size_t values = lines.front().fields.size() - (rows_labelled ? 1 : 0);
  std::vector<std::string> columns(header.fields.begin(), header.fields.end());
  if (rows_labelled || columns.size() == values + 1) columns.erase(columns.begin());  // the corner cell
  const std::string header_at = "line " + std::to_string(header.number);
  if (columns.size() != values)
    throw InputError(header_at, "names " + std::to_string(columns.size()) + " columns, the rows hold " +
                                    std::to_string(values) + " values");
  if (!rows_labelled && positional_labels(columns)) {  // ",0,1,2": the day-file order, named so
    return of_size(parse_csv_table(text), node_ids.size(), "CSV");
  }
  const size_t offset = columns.size() < header.fields.size() ? 1 : 0;
  const auto col = label_positions(columns, "column",
                                   [&](size_t i) { return header_at + ", column " + std::to_string(i + 1 + offset); });
  std::vector<std::string> row_labels;
  if (rows_labelled) {
    for (const CsvLine& l : lines) row_labels.push_back(l.fields.front());
  } else {
    if (lines.size() != columns.size())
      throw InputError("", "has " + std::to_string(lines.size()) + " rows under " + std::to_string(columns.size()) +
                               " labelled columns; unlabelled rows follow the columns' order, so the table is square");
    row_labels = columns;
  }
  const auto row = label_positions(row_labels, "row",
                                   [&](size_t i) { return "line " + std::to_string(lines[i].number) + ", column 1"; });
  // Every node of the day needs its row and column; labels the day does not have (a roster-wide table) are
  // ignored.
  std::vector<size_t> row_of(node_ids.size()), col_of(node_ids.size());
  for (size_t n = 0; n < node_ids.size(); ++n) {
    const std::string what = n == 0 ? "the facility (\"facility\")" : "user \"" + node_ids[n] + "\"";
    const auto c = col.find(node_ids[n]);
    if (c == col.end())
      throw InputError(header_at, "no column for " + what +
                                      ": the header names columns by id (\"facility\" and the day's user ids, any "
                                      "order), or by 0, 1, 2 ... in the day file's order");
    col_of[n] = c->second;
    const auto r = row.find(node_ids[n]);
    if (r == row.end()) throw InputError("", "no row for " + what);
    row_of[n] = r->second;
  }
  const size_t nodes = node_ids.size();
  std::vector<std::vector<double>> minutes(nodes, std::vector<double>(nodes));
  for (size_t i = 0; i < nodes; ++i) {
    const CsvLine& line = lines[row_of[i]];
    if (line.fields.size() != values + (rows_labelled ? 1 : 0))
      throw InputError("line " + std::to_string(line.number),
                       "has " + std::to_string(line.fields.size()) + " values, the header names " +
                           std::to_string(values) + " columns" + (rows_labelled ? " (and the row's label)" : ""));
    for (size_t j = 0; j < nodes; ++j) {
      const size_t field = col_of[j] + (rows_labelled ? 1 : 0);
      const std::string where = "line " + std::to_string(line.number) + ", column " + std::to_string(field + 1);
      const std::string_view text_value = line.fields[field];
      const std::optional<double> v = csv_number(text_value, where);
      if (!v) throw InputError(where, "not a number: \"" + std::string(text_value) + "\"");
      if (!std::isfinite(*v) || *v < 0)
        throw InputError(where, "must be a finite number >= 0 minutes, got " + std::string(text_value));
      if (*v > limits::kMaxMinutes) throw InputError(where, limits::above_max_minutes(std::string(text_value)));
      minutes[i][j] = *v;
    }
  }
  return TravelMatrix::from_rows(minutes, nodes, "table");
}

TravelMatrix load_travel_table(const std::string& path, const std::vector<std::string>& node_ids) {
  const std::string text = read_text_file(path);
  const bool osrm = looks_like_json(without_bom(text));
  const size_t nodes = node_ids.size();
  try {
    return osrm ? of_size(parse_osrm_table(text), nodes, "OSRM") : parse_csv_table_for(text, node_ids);
  } catch (const InputError& e) {
    throw in_file(e, path);
  }
}

std::string travel_table_csv(const std::vector<std::string>& node_ids, const TravelMatrix& minutes) {
  if (node_ids.size() != minutes.nodes()) throw InternalError("travel_table_csv: one id per node");
  auto cell = [](const std::string& text) {  // CSV quoting where an id needs it
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string q = "\"";
    for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out = "from\\to";
  for (const std::string& id : node_ids) out += "," + cell(id);
  out += "\n";
  char number[32];
  for (size_t i = 0; i < node_ids.size(); ++i) {
    out += cell(node_ids[i]);
    for (size_t j = 0; j < node_ids.size(); ++j) {
      std::snprintf(number, sizeof number, "%.17g", minutes(i, j));
      out += ",";
      out += number;
    }
    out += "\n";
  }
  return out;
}

std::vector<std::string> table_node_ids(const InstanceSpec& spec) {
  std::vector<std::string> ids = {"facility"};
  for (const UserSpec& u : spec.users) ids.push_back(u.id);
  return ids;
}

}  // namespace nctd::io
