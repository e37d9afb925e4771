#include "report/html.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/clock.h"
#include "core/fmt_detail.h"
#include "io/travel_providers.h"
#include "report/driver_sheet.h"
#include "report/plan_view.h"
#include "report/svg_map.h"

namespace nctd::report {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string route_colour(int k) {
  // Twelve hues a printer and a colour-blind reader can still tell apart in pairs (Okabe-Ito first).
  static const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
                                         "#000000", "#8C564B", "#7F7F7F", "#BCBD22", "#17BECF", "#9467BD"};
  return kColours[static_cast<size_t>(k) % (sizeof kColours / sizeof kColours[0])];
}

namespace {

std::string clock(double minutes) { return format_clock(minutes); }

// The day's extra texts (address, phone, ...: docs/PROBLEM.md §7) as "key: value · key: value", escaped, in the
// order a driver reads them (address, phone, the rest).
std::string extra_text(const std::map<std::string, std::string>& extra) {
  std::string s;
  for (const auto& [key, value] : extras_for_driver(extra))
    s += (s.empty() ? "" : " · ") + html_escape(key) + ": " + html_escape(value);
  return s;
}

// One row per route: the bar from leaving to returning, a tick per pickup, the latest allowed return dashed.
std::string timeline_svg(const PlanView& v) {
  if (v.routes.empty()) return "";
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const RouteRow& r : v.routes) {
    first = std::min(first, r.leaves);
    last = std::max({last, r.returns, r.due});
  }
  const double start = std::floor(first / 30) * 30, end = std::ceil(last / 30) * 30;
  const double left = 110, width = 640, row_height = 34;
  const double height = 30 + row_height * static_cast<double>(v.routes.size());
  auto x = [&](double t) { return left + (t - start) / std::max(end - start, 1.0) * width; };
  std::string s = fmt::format(
      "<svg id=\"timeline\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\" aria-label=\"timeline "
      "per vehicle\">\n",
      left + width + 20, height, left + width + 20, height);
  for (double t = start; t <= end + 1e-9; t += 30) {
    s += fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"18\" y2=\"{1}\" stroke=\"#ddd\"/>\n", x(t), height);
    s += fmt::format("<text x=\"{:.1f}\" y=\"12\" font-size=\"10\" text-anchor=\"middle\">{}</text>\n", x(t), clock(t));
  }
  for (size_t r = 0; r < v.routes.size(); ++r) {
    const RouteRow& route = v.routes[r];
    const double y = 24 + row_height * static_cast<double>(r);
    const std::string colour = route_colour(static_cast<int>(r));
    s += fmt::format("<text x=\"4\" y=\"{:.1f}\" font-size=\"12\">{}</text>\n", y + 14,
                     html_escape(vehicle_label(route)));
    s += fmt::format(
        "<rect class=\"bar\" data-route=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"18\" "
        "fill=\"{}\" fill-opacity=\"0.25\" stroke=\"{}\"><title>{}: leaves {}, returns {}, OT {:.1f} "
        "min</title></rect>\n",
        r, x(route.leaves), y, std::max(x(route.returns) - x(route.leaves), 1.0), colour, colour,
        html_escape(vehicle_label(route)), clock(route.leaves), clock(route.returns), route.ot);
    s += fmt::format(
        "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"#c00\" "
        "stroke-dasharray=\"3,2\"><title>latest return {3}</title></line>\n",
        x(route.due), y - 2, y + 20, clock(route.due));
    for (const StopRow& st : v.stops)
      if (st.route == static_cast<int>(r))
        s += fmt::format(
            "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" stroke-width=\"2\">"
            "<title>{4} {5}</title></line>\n",
            x(st.pickup), y, y + 18, colour, clock(st.pickup), html_escape(user_label(st)));
  }
  return s + "</svg>\n";
}

// Whether every violation is a user left out (a partial plan: the routes themselves keep every rule).
bool only_left_out(const Evaluation& ev) {
  return !ev.violations.empty() && std::all_of(ev.violations.begin(), ev.violations.end(),
                                               [](const Violation& x) { return x.kind == ViolationKind::Uncovered; });
}

// Straight-line kilometres of a route (facility, homes, facility): what the coordinates say, not the roads.
double route_km(const PlanView& v, int route) {
  if (!v.facility || v.coords == CoordKind::None) return -1;
  double km = 0;
  Point at = *v.facility;
  for (const StopRow& st : v.stops) {
    if (st.route != route) continue;
    if (!st.location) return -1;
    km += io::point_distance_km(v.coords, at, *st.location);
    at = *st.location;
  }
  return km + io::point_distance_km(v.coords, at, *v.facility);
}

std::string kpis(const Instance& inst, const Solution& sol, const Evaluation& ev, const PlanView& v) {
  const int served = inst.num_users() - static_cast<int>(v.unassigned.size());
  std::string s = "<table class=\"kpi\">\n";
  auto row = [&](const std::string& name, const std::string& value) {
    s += "<tr><th>" + name + "</th><td>" + value + "</td></tr>\n";
  };
  const bool partial = only_left_out(ev) || (sol.status && *sol.status == Status::Partial);
  if (ev.feasible)
    row("plan", "<span class=\"ok\">feasible</span>");
  else if (partial && only_left_out(ev))
    row("plan", fmt::format("<span class=\"warn\">PARTIAL</span>: {} user{} not served (below, with what would "
                            "admit them); every route keeps its rules",
                            v.unassigned.size(), v.unassigned.size() == 1 ? "" : "s"));
  else
    row("plan", fmt::format("<span class=\"bad\">INFEASIBLE</span> ({} violation{})", ev.violations.size(),
                            ev.violations.size() == 1 ? "" : "s"));
  row("users served", fmt::format("{} of {}", served, inst.num_users()));
  row("vehicles used", fmt::format("{} of {}", ev.vehicles_used, inst.num_vehicles()));
  // Plain figures first: what a dispatcher reads off a day.
  double driven = 0, km = 0;
  bool km_known = !v.routes.empty();
  for (size_t r = 0; r < v.routes.size(); ++r) {
    driven += v.routes[r].travel;
    const double k = route_km(v, static_cast<int>(r));
    km_known = km_known && k >= 0;
    km += std::max(k, 0.0);
  }
  row("minutes driven", fmt::format("{:.0f} min in all", driven));
  if (km_known) row("kilometres", fmt::format("{:.1f} km in all (straight lines between stops; roads are longer)", km));
  if (!v.stops.empty()) {
    double longest_ride = 0, rides = 0;
    int on_time = 0;
    for (const StopRow& st : v.stops) {
      longest_ride = std::max(longest_ride, st.ride);
      rides += st.ride;
      on_time += st.pickup >= st.window_open - 1e-6 && st.pickup <= st.window_close + 1e-6;
    }
    row("ride times", fmt::format("{:.0f} min on average, {:.0f} min the longest",
                                  rides / static_cast<double>(v.stops.size()), longest_ride));
    row(v.dropoff ? "on time (within the drop-off window)" : "on time (picked up within the window)",
        fmt::format("{} of {}", on_time, v.stops.size()));
  }
  row("OT: MeanOT / MaxOT / OT", fmt::format("{:.2f} / {:.2f} / {:.2f}", ev.mean_ot, ev.max_ot, ev.ot));
  if (!sol.method.empty()) row("method", html_escape(sol.method));
  if (sol.status) row("status", to_string(*sol.status));
  s += "</table>\n";
  s += fmt::format(
      "<p class=\"note\">OT (operating time) is the research score the plans are compared by, not a clock time: "
      "per vehicle{}, {} &times; minutes driven + {} &times; minutes at stops (tasks and waiting); MeanOT averages "
      "it over all {} vehicles, MaxOT is the largest, OT = MeanOT + MaxOT. Lower is better.</p>\n",
      inst.multi_trip() ? " (its trips added up)" : "", detail::fmtnum(ev.weights.travel),
      detail::fmtnum(ev.weights.stay), inst.num_vehicles());
  return s;
}

// The page's style. Fonts: the system's own first, then the CJK families of Linux (Noto, IPA), macOS
// (Hiragino) and Windows (Yu Gothic, Meiryo), so that Japanese names and addresses draw with whichever is
// installed instead of as boxes; the page ships no font (it stays one small offline file).
// Print (A4): the KPIs, then the map and the timeline on a page of their own, then one page per vehicle;
// colours are printed as they are (the swatches are backgrounds, which browsers drop by default).
const char* const kStyle = R"(body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"Noto Sans CJK JP",
"Noto Sans JP","IPAGothic","IPAexGothic","Hiragino Sans","Hiragino Kaku Gothic ProN","Yu Gothic","Meiryo",
sans-serif;margin:1.5em;color:#222}
h1{margin:0 0 .3em}table{border-collapse:collapse;margin:.5em 0}
th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}
.kpi th{background:#f3f3f3}.ok{color:#080;font-weight:bold}.bad{color:#c00;font-weight:bold}
.warn{color:#b60;font-weight:bold}.reason,.hints{font-size:.9em;color:#444}.set-hint{background:#fff6e0;padding:.4em}.calls .sub{font-size:.85em;color:#555}
.swatch{display:inline-block;width:.9em;height:.9em;margin-right:.4em;vertical-align:middle}
.legend span{cursor:pointer;margin-right:1em;white-space:nowrap}.note{color:#666}
.dim{opacity:.15}svg{max-width:100%;height:auto}.extra{font-size:.85em;color:#444}
.sheet{margin-top:2em}.sheet h2{margin-bottom:.2em}.sheet-facts{margin:.2em 0;font-size:1.05em}
.sheet-top{display:flex;gap:1em;align-items:flex-start}.sheet-times{flex:1}.sheet-times p{margin:.3em 0}
.route-map{flex:none}.stops{width:100%;table-layout:fixed}.stops thead{display:table-header-group}.stops th{background:#f3f3f3}
.stops .order{font-weight:bold;text-align:right}.stops .small{font-size:.8em;color:#555}
.stops td,.stops th{padding:3px 5px}.stops th{font-size:.8em}.stops .contact,.stops .notes{overflow-wrap:anywhere}
.stops .extra{font-size:.9em;color:#222}.stops .promised{white-space:nowrap}
.stops .ready b,.stops .promised b{font-size:1.1em}.tick{text-align:center;vertical-align:middle}
.box{display:inline-block;width:1.3em;height:1.3em;border:1.5px solid #222;background:#fff}
@page{size:A4;margin:12mm}
@media print{body{margin:0;font-size:10pt}.screen-only{display:none}.dim{opacity:1}
.overview{break-before:page}.overview svg{break-inside:avoid}.sheet{break-before:page;margin-top:0}
.stops tr{break-inside:avoid}.swatch,.box{-webkit-print-color-adjust:exact;print-color-adjust:exact}}
)";

// Clicking a vehicle in the legend highlights its route everywhere; the page marks itself ready for the test.
const char* const kScript = R"(document.querySelectorAll('.legend span').forEach(function (item) {
  item.addEventListener('click', function () {
    var r = item.getAttribute('data-route');
    var on = item.classList.toggle('picked');
    document.querySelectorAll('[data-route]').forEach(function (e) {
      if (e.closest('.legend')) return;
      e.classList.toggle('dim', on && e.getAttribute('data-route') !== r);
    });
  });
});
document.body.setAttribute('data-ready', '1');
)";

}  // namespace

std::string html_report(const Instance& inst, const Solution& sol, const Evaluation& ev, const ReportNotes& notes,
                        const SheetOptions& options) {
  const PlanView v = plan_view(inst, ev);
  std::string title = "Transport plan: " + (v.day.empty() ? std::string("(unnamed day)") : v.day);
  if (!v.date.empty() && v.day.find(v.date) == std::string::npos) title += " (" + v.date + ")";
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  html_escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  s += "<h1>" + html_escape(title) + "</h1>\n";
  s += kpis(inst, sol, ev, v);
  if (!ev.violations.empty()) {
    s += "<h2>Violations</h2>\n<ul class=\"violations\">\n";
    for (const Violation& viol : ev.violations)
      s += "<li><b>" + std::string(to_string(viol.kind)) + "</b>: " + html_escape(viol.detail) + "</li>\n";
    s += "</ul>\n";
  }
  if (!v.unassigned.empty()) {
    s += "<h2>Users not served</h2>\n<ul class=\"unassigned\">\n";
    for (int node : v.unassigned) {
      const UserSpec& spec = inst.user(node);
      const std::string& id = spec.id;
      const auto note =
          std::find_if(notes.left_out.begin(), notes.left_out.end(), [&](const LeftOut& l) { return l.user == id; });
      std::string why;
      if (note != notes.left_out.end()) {
        why = "<div class=\"reason\">why: " + html_escape(note->reason) + "</div>";
        if (!note->hints.empty()) {
          why += "<div class=\"hints\">what would admit them (one change):<ul>";
          for (const std::string& h : note->hints) why += "<li>" + html_escape(h) + "</li>";
          why += "</ul></div>";
        }
      }
      s +=
          fmt::format("<li class=\"user\" data-user=\"{}\">{}{}{}{}{}</li>\n", html_escape(id),
                      html_escape(spec.name.empty() ? id : spec.name + " (" + id + ")"),
                      spec.wheelchair ? " · wheelchair" : "", spec.notes.empty() ? "" : " · " + html_escape(spec.notes),
                      spec.extra.empty() ? "" : " · " + extra_text(spec.extra), why);
    }
    s += "</ul>\n";
    if (!notes.set_hint.empty())
      s += "<p class=\"set-hint\"><b>One change for them all:</b> " + html_escape(notes.set_hint) + "</p>\n";
  }
  if (!notes.calls.empty()) {  // nctd replan's call list: whom to phone, with what changed for them
    s += "<h2>Calls to make</h2>\n<p class=\"note\">What the replan changed; a box for each user to phone (moved, "
         "added, or retimed by the call threshold); the other changes are on the drivers' sheets.</p>\n"
         "<table class=\"calls\"><tr><th>user</th><th>change</th><th>was</th><th>now</th><th>called</th></tr>\n";
    const auto when = [](const std::string& vehicle, double t) {
      return t < 0 ? std::string("-") : html_escape(vehicle) + " " + clock(t);
    };
    for (const Call& c : notes.calls) {
      const std::optional<int> node = inst.find_user(c.user);
      const UserSpec* spec = node ? &inst.user(*node) : nullptr;
      const std::string who = spec && !spec->name.empty() ? spec->name + " (" + c.user + ")" : c.user;
      const std::string phone = spec ? extra_text(spec->extra) : "";
      s += fmt::format("<tr><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", html_escape(who),
                       phone.empty() ? "" : "<div class=\"sub\">" + phone + "</div>", html_escape(c.kind),
                       when(c.was_vehicle, c.was_time), when(c.now_vehicle, c.now_time),
                       c.call ? "<span class=\"box\"></span>" : "no call");
    }
    s += "</table>\n";
  }
  // The map and the timeline print too (on a page of their own): a dispatcher's PDF is the whole plan.
  s += "<section class=\"overview\">\n<h2>Map</h2>\n<p class=\"legend\">";
  for (size_t r = 0; r < v.routes.size(); ++r)
    s += fmt::format("<span data-route=\"{}\"><span class=\"swatch\" style=\"background:{}\"></span>{}</span>", r,
                     route_colour(static_cast<int>(r)), html_escape(vehicle_label(v.routes[r])));
  s += "</p>\n<p class=\"note\">Circles: users; squares with a white centre: wheelchair users; triangle: the "
       "facility; numbers: the order of pickup.<span class=\"screen-only\"> Click a vehicle to pick out its "
       "route.</span></p>\n";
  s += day_map_svg(v);
  s += "<h2>Timeline</h2>\n" + timeline_svg(v) + "</section>\n";
  s += driver_sheets(v, options);
  if (!v.unused_vehicles.empty()) {
    std::string names;
    for (const std::string& id : v.unused_vehicles) names += (names.empty() ? "" : ", ") + html_escape(id);
    s += "<p class=\"note\">Unused vehicles: " + names + "</p>\n";
  }
  s += "<script>\n" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return s;
}

}  // namespace nctd::report
