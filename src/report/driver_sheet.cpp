#include "report/driver_sheet.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

#include "core/clock.h"
#include "core/fmt_detail.h"
#include "io/attendance.h"
#include "report/html.h"
#include "report/svg_map.h"

namespace nctd::report {

namespace {

std::string clock(double minutes) { return format_clock(minutes); }

std::string lower_ascii(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The column names read as an address or a phone number: what a roster is likely to call them, in English or
// Japanese (docs/DISPATCH.md). Anything else is shown after them, under its own name.
bool is_address_column(const std::string& name) {
  const std::string n = lower_ascii(name);
  return n == "address" || n == "addr" || n == "住所";
}
bool is_phone_column(const std::string& name) {
  const std::string n = lower_ascii(name);
  return n == "phone" || n == "tel" || n == "telephone" || n == "mobile" || n == "電話" || n == "電話番号" ||
         n == "携帯" || n == "連絡先";
}

std::string extra_class(const std::string& name) {
  return is_address_column(name) ? "extra address" : is_phone_column(name) ? "extra phone" : "extra";
}

// "2026-12-24 (Thu)": the weekday helps a driver who keeps a week's sheets; the day's name when it has no date.
std::string sheet_date(const PlanView& v) {
  if (v.date.empty()) return "day: <b>" + html_escape(v.day.empty() ? std::string("(unnamed day)") : v.day) + "</b>";
  const auto date = io::parse_date(v.date);
  return "date: <b>" + html_escape(v.date) + (date ? " (" + io::weekday_name(*date) + ")" : "") + "</b>";
}

std::string sheet_heading(const PlanView& v, const RouteRow& route, int r) {
  std::string facts = sheet_date(v) + " · vehicle: <b>" + html_escape(vehicle_label(route)) + "</b> (" +
                      html_escape(route.seats) + " seats)";
  if (!route.driver.empty()) facts += " · driver: <b class=\"driver\">" + html_escape(route.driver) + "</b>";
  for (const auto& [key, value] : extras_for_driver(route.extra))
    facts += " · " + html_escape(key) + ": " + html_escape(value);
  return fmt::format(
      "<h2><span class=\"swatch\" style=\"background:{}\"></span>Driver sheet: {}</h2>\n<p class=\"sheet-facts\">{}"
      "</p>\n",
      route_colour(r), html_escape(vehicle_label(route)), facts);
}

// When to leave and be back, with where the deadline comes from (SPEC §2 rule 3: the earliest arrive_by on board
// less beta); on a drop-off day the earliest departure (everyone on board may leave the facility by then).
std::string route_times(const PlanView& v, const RouteRow& route) {
  const std::string users = fmt::format("{} user{}", route.users, route.users == 1 ? "" : "s");
  if (v.dropoff)
    return fmt::format(
        "<p class=\"times\">Leave the facility at <b>{}</b> (not before {}: the last user on board may leave then); "
        "back at <b>{}</b>. {}.</p>\n",
        clock(route.leaves), clock(route.due), clock(route.returns), users);
  if (route.next_trip_latest >= 0)  // a second trip follows and binds: its latest departure, less the turnaround
    return fmt::format(
        "<p class=\"times\">Leave the facility at <b>{}</b>; back by <b>{}</b> (latest {}: trip {} must leave by {}, "
        "less the {} min turnaround). {}.</p>\n",
        clock(route.leaves), clock(route.returns), clock(route.due), route.trip + 1, clock(route.next_trip_latest),
        detail::fmtnum(route.turnaround), users);
  return fmt::format(
      "<p class=\"times\">Leave the facility at <b>{}</b>; back by <b>{}</b> (latest {}: the earliest arrival due on "
      "board is {}, less {} min to get everyone in). {}.</p>\n",
      clock(route.leaves), clock(route.returns), clock(route.due), clock(route.due + v.beta), detail::fmtnum(v.beta),
      users);
}

std::string reading_note(const PlanView& v, const SheetOptions& options) {
  if (v.dropoff)
    return "<p class=\"note\">Requested: the time the user asked to be home. Home at: the time this plan promises. "
           "Tick a box at each drop-off.</p>\n";
  return fmt::format(
      "<p class=\"note\">Requested: the time the user asked for. Pickup: the time this plan promises. Be ready at: "
      "the pickup less {} min, never before the window opens: on a clear road the car may come that early, never "
      "earlier. Tick one box per stop.</p>\n",
      detail::fmtnum(options.ready_margin));
}

bool route_has_extras(const PlanView& v, int r) {
  return std::any_of(v.stops.begin(), v.stops.end(),
                     [&](const StopRow& st) { return st.route == r && !st.extra.empty(); });
}

std::string who_cell(const StopRow& st) {
  if (st.name.empty()) return "<td class=\"who\"><b>" + html_escape(st.user) + "</b></td>";
  // The id under the name, small: a driver reads the name, the office the id.
  return "<td class=\"who\"><b>" + html_escape(st.name) + "</b><div class=\"small\">" + html_escape(st.user) +
         "</div></td>";
}

std::string contact_cell(const StopRow& st) {
  std::string s = "<td class=\"contact\">";
  for (const auto& [key, value] : extras_for_driver(st.extra))
    s += "<div class=\"" + extra_class(key) + "\">" + html_escape(key) + ": " + html_escape(value) + "</div>";
  return s + "</td>";
}

std::string wheelchair_cell(const StopRow& st) {
  const std::string seats = st.seats > 1 ? fmt::format("{} seats", st.seats) : "";
  if (st.wheelchair) return "<td class=\"wheelchair\">yes" + (seats.empty() ? "" : " (" + seats + ")") + "</td>";
  return "<td>" + (seats.empty() ? "" : "(" + seats + ")") + "</td>";
}

std::string window_text(const StopRow& st) { return clock(st.window_open) + "–" + clock(st.window_close); }

// The time the user asked for. A user given only a window asked for no time (Instance::requested is its
// middle, which nobody said): the sheet says so, and the window is in the pickup's cell.
std::string requested_cell(const StopRow& st) {
  if (!st.requested_given) return "<td class=\"requested\"><small>window only</small></td>";
  return "<td class=\"requested\">" + clock(st.requested) + "</td>";
}

// The promised time, bold; under it the window it must keep and the minutes on board.
std::string promised_cell(const StopRow& st) {
  return fmt::format(
      "<td class=\"promised\"><b>{}</b><div class=\"small\">{}</div><div class=\"small\">ride {:.0f} min</div></td>",
      clock(st.pickup), window_text(st), st.ride);
}

std::string tick_cell(const char* what) {
  return std::string("<td class=\"tick\"><span class=\"box\" title=\"") + what + "\"></span></td>";
}

std::string stop_row(const PlanView& v, const StopRow& st, bool contacts, const SheetOptions& options) {
  std::string s =
      fmt::format("<tr class=\"user\" data-user=\"{}\"><td class=\"order\">{}</td>", html_escape(st.user), st.order);
  s += who_cell(st) + (contacts ? contact_cell(st) : "") + wheelchair_cell(st) + requested_cell(st) + promised_cell(st);
  if (!v.dropoff) s += "<td class=\"ready\"><b>" + clock(be_ready_at(st, options.ready_margin)) + "</b></td>";
  s += "<td class=\"notes\">" + html_escape(st.notes) + "</td>";
  s += v.dropoff ? tick_cell("home") : tick_cell("picked up") + tick_cell("absent");
  return s + "</tr>\n";
}

// The table's columns and their shares of the width. The layout is fixed (not sized by the content) so that a
// sheet fits A4's width whatever the names and addresses: the address gets the most room, the boxes enough for
// a pen, the times enough for HH:MM-HH:MM.
struct Column {
  const char* header;
  double weight;
};
std::vector<Column> sheet_columns(const PlanView& v, bool contacts) {
  std::vector<Column> c = {{"#", 4}, {"user", 11}};
  if (contacts) c.push_back({"address · phone", 20});
  c.insert(c.end(), {{"wheel&shy;chair", 7}, {"re&shy;quested", 8}});  // (may break: they hold a word at most)
  if (v.dropoff)
    c.insert(c.end(), {{"home at <small>(window, ride)</small>", 12}, {"notes", 14}, {"home", 8}});
  else
    c.insert(c.end(), {{"pickup <small>(window, ride)</small>", 12},
                       {"be ready at", 9},
                       {"notes", 11},
                       {"picked up", 8},
                       {"absent", 8}});
  return c;
}
constexpr size_t kTimeColumn = 4;  // the promised time's column, without the contact column (# user wc requested)

std::string table_head(const std::vector<Column>& columns) {
  double total = 0;
  for (const Column& c : columns) total += c.weight;
  std::string cols = "<colgroup>", heads = "<thead><tr>";
  for (const Column& c : columns) {
    cols += fmt::format("<col style=\"width:{:.1f}%\">", 100 * c.weight / total);
    heads += std::string("<th>") + c.header + "</th>";
  }
  return cols + "</colgroup>\n" + heads + "</tr></thead>\n";
}

// The last row: back at the facility, the time in the column of the stop times.
std::string arrival_row(const PlanView& v, const RouteRow& route, size_t columns, bool contacts) {
  const size_t time_column = kTimeColumn + (contacts ? 1 : 0);
  return fmt::format(
      "<tr class=\"arrival\"><td></td><td colspan=\"{}\">{}</td><td><b>{}</b></td><td colspan=\"{}\"></td></tr>\n",
      time_column - 1, v.dropoff ? "back at the facility" : "arrive at the facility", clock(route.returns),
      columns - time_column - 1);
}

std::string stops_table(const PlanView& v, const RouteRow& route, int r, const SheetOptions& options) {
  const bool contacts = route_has_extras(v, r);
  const std::vector<Column> columns = sheet_columns(v, contacts);
  std::string s = "<table class=\"stops\">\n" + table_head(columns) + "<tbody>\n";
  for (const StopRow& st : v.stops)
    if (st.route == r) s += stop_row(v, st, contacts, options);
  return s + arrival_row(v, route, columns.size(), contacts) + "</tbody>\n</table>\n";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> extras_for_driver(const std::map<std::string, std::string>& extra) {
  std::vector<std::pair<std::string, std::string>> ordered(extra.begin(), extra.end());  // by name
  const auto rank = [](const std::string& name) { return is_address_column(name) ? 0 : is_phone_column(name) ? 1 : 2; };
  std::stable_sort(ordered.begin(), ordered.end(),
                   [&](const auto& x, const auto& y) { return rank(x.first) < rank(y.first); });
  return ordered;
}

std::string driver_sheets(const PlanView& v, const SheetOptions& options) {
  std::string s;
  for (size_t i = 0; i < v.routes.size(); ++i) {
    const int r = static_cast<int>(i);
    const RouteRow& route = v.routes[i];
    s += fmt::format("<section class=\"sheet\" data-route=\"{}\">\n", r);
    s += sheet_heading(v, route, r);
    s += "<div class=\"sheet-top\">\n<div class=\"sheet-times\">\n" + route_times(v, route) + reading_note(v, options) +
         "</div>\n" + route_map_svg(v, r) + "</div>\n";
    s += stops_table(v, route, r, options);
    s += "</section>\n";
  }
  return s;
}

}  // namespace nctd::report
