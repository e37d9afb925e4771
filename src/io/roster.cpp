#include "io/roster.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <set>

#include "core/clock.h"
#include "core/errors.h"
#include "core/utf8.h"
#include "io/attendance.h"
#include "io/build_instance.h"
#include "io/csv.h"
#include "io/files.h"
#include "io/yes_no.h"

namespace nctd::io {

namespace {

// Every problem found, in file order; reported together at the end.
struct Problems {
  std::vector<std::string> lines;
  void add(const std::string& file, int line, const std::string& column, const std::string& what) {
    lines.push_back(file + " line " + std::to_string(line) + (column.empty() ? "" : ", column " + column) + ": " +
                    what);
  }
};

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A roster file's text as UTF-8: converted from CP932 when asked (issue 31, item 14); in UTF-8, a file that is
// not (Excel in Japan saves plain "CSV" as Shift-JIS) is refused with its line and what to do.
// A file the request carries as text (the service's POST /import) is not read from disk.
std::string read_roster_text(const std::string& path, const RosterRequest& request) {
  const TextEncoding encoding = request.encoding;
  const auto given = request.texts.find(path);
  const std::string text = given != request.texts.end() ? given->second : read_text_file(path);
  if (encoding != TextEncoding::Utf8) return to_utf8(text, encoding, path);
  const std::string_view body = std::string_view(text).substr(text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0);
  if (!looks_utf16(body))  // UTF-16: the CSV reader says so
    if (const std::string problem = utf8_problem(body); !problem.empty())
      throw InputError(path, problem +
                                 ": the file must be UTF-8 (Shift-JIS? save it as \"CSV UTF-8\", or give --encoding "
                                 "cp932)");
  return text;
}

// The known column a kept one is likely a typo of ("wheelchiar": wheelchair), or "": edit distance at most a
// quarter of the name's length (bytes), so that short names (x, y) hint at nothing.
std::string near_known(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  size_t best_distance = (name.size() + 1) / 4 + 1;
  for (const std::string& k : known) {
    std::vector<size_t> row(k.size() + 1);
    for (size_t j = 0; j <= k.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= name.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= k.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (name[i - 1] == k[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    if (row[k.size()] < best_distance) best_distance = row[k.size()], best = k;
  }
  return best;
}

// One CSV file with a header: the known columns, which are required, and each row's cells by column name.
// The other columns are kept as extra text (issue 34) when `keep_unknown`, and are errors otherwise.
class Table {
 public:
  Table(const std::string& path, const RosterRequest& request, const std::vector<std::string>& known,
        const std::vector<std::string>& required, Problems& problems, bool keep_unknown = false,
        const std::vector<std::string>& other_direction = {})
      : file_(std::filesystem::path(path).filename().string()) {
    const std::vector<CsvRow> rows = parse_csv(read_roster_text(path, request), path);
    if (rows.empty()) {
      problems.add(file_, 1, "", "empty: a header row is needed (" + join(known) + ")");
      return;
    }
    std::set<std::string> extra_names;  // lowered: "Phone" and "phone" are one column twice
    for (size_t c = 0; c < rows[0].fields.size(); ++c) {
      const std::string as_headed = trim(rows[0].fields[c]);
      const std::string name = lower(as_headed);
      const bool is_known = std::find(known.begin(), known.end(), name) != known.end();
      // The other direction's times are never extra text: the roster is for the other --direction, or mixes both.
      const bool other = std::find(other_direction.begin(), other_direction.end(), name) != other_direction.end();
      if (other) {
        problems.add(file_, 1, name, "unknown column: a time of the other --direction (known: " + join(known) + ")");
      } else if (!is_known && keep_unknown && name.empty()) {
        // A column without a header: nothing to call it by. Fine while empty (spreadsheets leave such columns).
        for (size_t i = 1; i < rows.size(); ++i)
          if (c < rows[i].fields.size() && !trim(rows[i].fields[c]).empty()) {
            problems.add(file_, rows[i].line, "#" + std::to_string(c + 1),
                         "\"" + trim(rows[i].fields[c]) +
                             "\" is in a column without a header: give the column a name (kept as extra text then)");
            break;
          }
      } else if (!is_known && keep_unknown) {
        if (!extra_names.insert(name).second)
          problems.add(file_, 1, as_headed, "appears twice in the header");
        else
          extra_.emplace_back(as_headed, c), hints_.push_back(near_known(name, known));
      } else if (!is_known) {
        problems.add(file_, 1, name.empty() ? "#" + std::to_string(c + 1) : name,
                     "unknown column (known: " + join(known) + ")");
      } else if (index_.count(name)) {
        problems.add(file_, 1, name, "appears twice in the header");
      } else {
        index_[name] = c;
      }
    }
    for (const std::string& r : required)
      if (!index_.count(r)) problems.add(file_, 1, r, "required column missing");
    for (size_t i = 1; i < rows.size(); ++i) {
      if (rows[i].fields.size() != rows[0].fields.size()) {
        problems.add(file_, rows[i].line, "",
                     "has " + std::to_string(rows[i].fields.size()) + " fields, the header " +
                         std::to_string(rows[0].fields.size()));
        continue;
      }
      rows_.push_back(rows[i]);
    }
  }
  const std::string& file() const { return file_; }
  const std::vector<CsvRow>& rows() const { return rows_; }
  bool has(const std::string& column) const { return index_.count(column) != 0; }
  std::string cell(const CsvRow& row, const std::string& column) const {
    const auto it = index_.find(column);
    return it == index_.end() ? "" : trim(row.fields[it->second]);
  }
  // The columns kept as extra text, as headed, in file order; and a row's non-empty cells of them.
  std::vector<std::string> extra_columns() const {
    std::vector<std::string> names;
    for (const auto& [name, c] : extra_) names.push_back(name);
    return names;
  }
  // The same, each with the known column it may be a typo of: "wheelchiar (wheelchair?)".
  std::vector<std::string> extra_columns_hinted() const {
    std::vector<std::string> names = extra_columns();
    for (size_t i = 0; i < names.size(); ++i)
      if (!hints_[i].empty()) names[i] += " (" + hints_[i] + "?)";
    return names;
  }
  std::map<std::string, std::string> extra(const CsvRow& row) const {
    std::map<std::string, std::string> cells;
    for (const auto& [name, c] : extra_)
      if (std::string text = trim(row.fields[c]); !text.empty()) cells.emplace(name, std::move(text));
    return cells;
  }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }
  std::string file_;
  std::map<std::string, size_t> index_;
  std::vector<std::pair<std::string, size_t>> extra_;
  std::vector<std::string> hints_;  // per extra column: a known column it is close to, or ""
  std::vector<CsvRow> rows_;
};

std::optional<double> time_cell(const Table& t, const CsvRow& row, const std::string& column, Problems& p,
                                bool required) {
  const std::string s = t.cell(row, column);
  if (s.empty()) {
    if (required) p.add(t.file(), row.line, column, "empty: a time (HH:MM or HH:MM:SS) is needed");
    return std::nullopt;
  }
  if (auto m = parse_clock(s, true)) return m;
  if (auto m = number(s); m && *m >= 0) return m;
  p.add(t.file(), row.line, column, "\"" + s + "\" is not a time (HH:MM or HH:MM:SS, hours 0-47)");
  return std::nullopt;
}

std::optional<int> count_cell(const Table& t, const CsvRow& row, const std::string& column, Problems& p, int min) {
  const std::string s = t.cell(row, column);
  const auto v = number(s);
  if (!v || *v != std::floor(*v) || *v < min || *v > 10000) {
    p.add(t.file(), row.line, column, "\"" + s + "\" is not a whole number from " + std::to_string(min) + " to 10000");
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

Point facility_of(const std::string& text, CoordKind kind, Problems& p) {
  const size_t comma = text.find(',');
  const auto a = comma == std::string::npos ? std::nullopt : number(trim(text.substr(0, comma)));
  const auto b = comma == std::string::npos ? std::nullopt : number(trim(text.substr(comma + 1)));
  if (!a || !b) {
    p.lines.push_back(std::string("--facility: \"") + text + "\" is not " +
                      (kind == CoordKind::Planar ? "X,Y" : "LAT,LNG"));
    return {};
  }
  return {*a, *b};
}

// The notes as lines for the dispatcher: the columns kept as extra text (a typo shows here), and the days.
void describe(RosterImportNotes& n, const Table& roster_table, const Table& fleet_table, const std::string& day,
              const std::optional<Date>& date) {
  const std::string &roster = roster_table.file(), &fleet = fleet_table.file();
  const auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& x : names) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  std::string kept;
  if (!n.roster_extra.empty()) kept += roster + ": " + list(roster_table.extra_columns_hinted());
  if (!n.fleet_extra.empty())
    kept += (kept.empty() ? "" : "; ") + fleet + ": " + list(fleet_table.extra_columns_hinted());
  if (!kept.empty())
    n.lines.push_back("kept as extra text (not read by nctd; --strict refuses unknown columns): " + kept);
  if (date && n.has_days)
    n.lines.push_back("--date " + day + " (" + weekday_name(*date) + "): " + std::to_string(n.listed - n.absent) +
                      " of " + std::to_string(n.listed) + " users come that day; " + std::to_string(n.absent) +
                      " left out");
  else if (date)
    n.lines.push_back("--date " + day + ": " + roster + " has no days column; every user comes");
  else if (n.has_days)
    n.lines.push_back(roster + " has a days column: every user kept; --date YYYY-MM-DD keeps that day's users only");
}

}  // namespace

InstanceSpec import_roster(const RosterRequest& r, RosterImportNotes* notes_out) {
  Problems p;
  RosterImportNotes notes;
  InstanceSpec spec;
  std::optional<Date> date;
  if (!r.date.empty()) {
    date = parse_date(trim(r.date));
    if (!date)
      p.lines.push_back("--date: \"" + r.date + "\" is not a date (YYYY-MM-DD)");
    else
      spec.date = format_date(*date);
  }
  // The day's name: the roster file's, and its date when one is given (two days of one roster differ).
  spec.name = !r.name.empty()
                  ? r.name
                  : std::filesystem::path(r.roster).stem().string() + (spec.date.empty() ? "" : "-" + spec.date);
  require_utf8_name(spec.name, r.name, r.roster);
  // A drop-off roster has the requested home arrival and the time each user is ready to leave instead.
  spec.direction = r.direction;
  const bool dropoff = r.direction == Direction::Dropoff;
  const std::string time_col = dropoff ? "dropoff" : "pickup", bound_col = dropoff ? "depart_after" : "arrive_by";
  const Table roster(
      r.roster, r,
      {"id", "name", "lat", "lng", "x", "y", time_col, bound_col, "task", "wheelchair", "seats", "notes", "max_ride",
       "vehicle", "days"},
      {"id", time_col, bound_col, "task"}, p, !r.strict,
      dropoff ? std::vector<std::string>{"pickup", "arrive_by"} : std::vector<std::string>{"dropoff", "depart_after"});
  const bool latlng = roster.has("lat") || roster.has("lng");
  const bool planar = roster.has("x") || roster.has("y");
  if (latlng && planar)
    p.add(roster.file(), 1, "", "give locations as lat + lng or as x + y, not both");
  else if (!latlng && !planar)
    p.add(roster.file(), 1, "", "no location columns (lat + lng, or x + y in km)");
  else if (latlng && !(roster.has("lat") && roster.has("lng")))
    p.add(roster.file(), 1, roster.has("lat") ? "lng" : "lat", "required column missing (lat and lng go together)");
  else if (planar && !(roster.has("x") && roster.has("y")))
    p.add(roster.file(), 1, roster.has("x") ? "y" : "x", "required column missing (x and y go together)");
  spec.coords = planar ? CoordKind::Planar : CoordKind::LatLng;
  const std::string ca = planar ? "x" : "lat", cb = planar ? "y" : "lng";

  std::map<std::string, int> line_of;  // user id -> roster line
  std::vector<int> user_lines;
  std::set<std::string> absent;  // the users --date leaves out
  notes.has_days = roster.has("days");
  for (const CsvRow& row : roster.rows()) {
    UserSpec u;
    u.id = roster.cell(row, "id");
    if (u.id.empty()) {
      p.add(roster.file(), row.line, "id", "empty: every user needs an id");
    } else if (auto [it, fresh] = line_of.emplace(u.id, row.line); !fresh) {
      p.add(roster.file(), row.line, "id", "\"" + u.id + "\" is also the id on line " + std::to_string(it->second));
    }
    u.name = roster.cell(row, "name");
    u.notes = roster.cell(row, "notes");
    const auto a = number(roster.cell(row, ca)), b = number(roster.cell(row, cb));
    if (!a) p.add(roster.file(), row.line, ca, "\"" + roster.cell(row, ca) + "\" is not a number");
    if (!b) p.add(roster.file(), row.line, cb, "\"" + roster.cell(row, cb) + "\" is not a number");
    if (a && b) u.location = Point{*a, *b};
    if (roster.has(time_col)) u.pickup = time_cell(roster, row, time_col, p, true);
    if (auto t = time_cell(roster, row, bound_col, p, true)) (dropoff ? u.depart_after : u.arrive_by) = *t;
    if (!roster.cell(row, "max_ride").empty()) {
      const auto ride = number(roster.cell(row, "max_ride"));
      if (!ride || *ride < 0)
        p.add(roster.file(), row.line, "max_ride",
              "\"" + roster.cell(row, "max_ride") + "\" is not minutes (a number >= 0)");
      else
        u.max_ride = *ride;
    }
    u.vehicle = roster.cell(row, "vehicle");
    const auto task = number(roster.cell(row, "task"));
    if (!task || *task < 0)
      p.add(roster.file(), row.line, "task", "\"" + roster.cell(row, "task") + "\" is not minutes (a number >= 0)");
    else
      u.task = *task;
    if (const std::string w = roster.cell(row, "wheelchair"); !w.empty()) {
      if (const auto yes = parse_yes_no(w))
        u.wheelchair = *yes;
      else
        p.add(roster.file(), row.line, "wheelchair", "\"" + w + "\" is not yes/no (accepted: " + kYesNoForms + ")");
    }
    if (!roster.cell(row, "seats").empty())
      if (auto s = count_cell(roster, row, "seats", p, 1)) u.seats = *s;
    // The days the user comes (empty: every day); with --date, a user who does not come that day is left out.
    bool comes = true;
    if (const std::string days = roster.cell(row, "days"); !days.empty()) {
      std::string why;
      if (const auto attendance = parse_attendance(days, why); !attendance)
        p.add(roster.file(), row.line, "days", "\"" + days + "\": " + why);
      else
        comes = !date || attendance->attends(*date);
    }
    u.extra = roster.extra(row);
    ++notes.listed;
    if (!comes) {
      absent.insert(u.id);
      ++notes.absent;
      continue;
    }
    spec.users.push_back(std::move(u));
    user_lines.push_back(row.line);
  }
  if (roster.rows().empty()) p.add(roster.file(), 1, "", "no users: the roster has a header only");
  if (date && !roster.rows().empty() && spec.users.empty())
    p.lines.push_back("--date " + spec.date + " (" + weekday_name(*date) + "): no user of " + roster.file() +
                      " comes that day (column days)");

  const Table fleet(r.fleet, r,
                    {"id", "wheelchair_seats", "normal_seats", "available_from", "available_until", "driver"},
                    {"id", "wheelchair_seats", "normal_seats"}, p, !r.strict);
  std::set<std::string> vehicle_ids;
  for (const CsvRow& row : fleet.rows()) {
    VehicleSpec v;
    v.id = fleet.cell(row, "id");
    if (v.id.empty())
      p.add(fleet.file(), row.line, "id", "empty: every vehicle needs an id");
    else if (!vehicle_ids.insert(v.id).second)
      p.add(fleet.file(), row.line, "id", "\"" + v.id + "\" names two vehicles");
    if (auto s = count_cell(fleet, row, "wheelchair_seats", p, 0)) v.wheelchair_seats = *s;
    if (auto s = count_cell(fleet, row, "normal_seats", p, 0)) v.normal_seats = *s;
    // The vehicle's shift (docs/PROBLEM.md), each end optional: an empty cell is no bound.
    v.available_from = time_cell(fleet, row, "available_from", p, false);
    v.available_until = time_cell(fleet, row, "available_until", p, false);
    v.driver = fleet.cell(row, "driver");
    v.extra = fleet.extra(row);
    spec.vehicles.push_back(v);
  }
  if (fleet.rows().empty()) p.add(fleet.file(), 1, "", "no vehicles: the fleet has a header only");
  for (size_t i = 0; i < spec.users.size(); ++i)
    if (!spec.users[i].vehicle.empty() && !vehicle_ids.count(spec.users[i].vehicle))
      p.add(roster.file(), user_lines[i], "vehicle", "\"" + spec.users[i].vehicle + "\" is no vehicle of the fleet");

  if (!r.pairs.empty()) {
    const Table pairs(r.pairs, r, {"a", "b"}, {"a", "b"}, p);
    for (const CsvRow& row : pairs.rows()) {
      const std::string a = pairs.cell(row, "a"), b = pairs.cell(row, "b");
      bool ok = true;
      for (const auto& [col, id] : {std::pair{"a", a}, std::pair{"b", b}})
        if (!line_of.count(id)) {
          p.add(pairs.file(), row.line, col, "\"" + id + "\" is no user of the roster");
          ok = false;
        }
      if (ok && a == b) p.add(pairs.file(), row.line, "b", "a user cannot be incompatible with itself");
      // A pair with a user who does not come that day (--date) says nothing about the day.
      if (ok && a != b && !absent.count(a) && !absent.count(b)) spec.incompatible.emplace_back(a, b);
    }
  }
  spec.facility = facility_of(r.facility, spec.coords, p);

  if (!p.lines.empty()) {
    std::string text =
        std::to_string(p.lines.size()) + (p.lines.size() == 1 ? " problem" : " problems") + ", nothing written:";
    for (const std::string& l : p.lines) text += "\n  " + l;
    throw InputError("import", text);
  }
  try {
    build_instance(spec);  // the checks every instance passes (windows, seats, limits, ...)
  } catch (const InputError& e) {
    std::string where;
    std::smatch m;
    const std::string what = e.what();
    if (std::regex_search(what, m, std::regex(R"(users\[(\d+)\])"))) {
      const size_t i = std::stoul(m[1].str());
      if (i < user_lines.size())
        where = " (users[" + m[1].str() + "] is " + roster.file() + " line " + std::to_string(user_lines[i]) + ")";
    }
    throw InputError("import", what + where);
  }
  notes.roster_extra = roster.extra_columns();
  notes.fleet_extra = fleet.extra_columns();
  describe(notes, roster, fleet, spec.date, date);
  if (notes_out) *notes_out = std::move(notes);
  return spec;
}

}  // namespace nctd::io
