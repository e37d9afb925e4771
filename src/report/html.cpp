#include "report/html.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/clock.h"
#include "core/fmt_detail.h"
#include "io/travel_providers.h"
#include "report/plan_view.h"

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

std::string route_name(const RouteRow& r) { return r.vehicle.empty() ? "(no vehicle)" : r.vehicle; }

std::string who(const StopRow& s) { return s.name.empty() ? s.user : s.name + " (" + s.user + ")"; }

// The day's extra texts (address, phone, ...: docs/PROBLEM.md §7) as "key: value · key: value", escaped.
std::string extra_text(const std::map<std::string, std::string>& extra) {
  std::string s;
  for (const auto& [key, value] : extra) s += (s.empty() ? "" : " · ") + html_escape(key) + ": " + html_escape(value);
  return s;
}

// The map: homes and the facility projected to the page (lat/lng: equirectangular about the facility,
// which keeps distances true to a few per mille over a town), routes as closed polylines.
std::string map_svg(const PlanView& v) {
  std::vector<Point> points;
  if (v.facility) points.push_back(*v.facility);
  for (const StopRow& s : v.stops)
    if (s.location) points.push_back(*s.location);
  for (const auto& home : v.unassigned_locations)
    if (home) points.push_back(*home);
  if (v.coords == CoordKind::None || !v.facility || points.size() < 2)
    return "<p class=\"note\">No map: the day gives travel minutes, not coordinates.</p>\n";
  const bool latlng = v.coords == CoordKind::LatLng;
  const double x_scale = latlng ? std::cos(v.facility->a * M_PI / 180) : 1;  // Point is (lat, lng) for LatLng
  auto project = [&](const Point& p) {
    return latlng ? std::make_pair(p.b * x_scale, -p.a) : std::make_pair(p.a, -p.b);
  };
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x, max_y = -min_x;
  for (const Point& p : points) {
    const auto [x, y] = project(p);
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  }
  const double width = 760, height = 560, margin = 20;
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-9});
  const double scale = std::min((width - 2 * margin) / std::max(max_x - min_x, span * 1e-3),
                                (height - 2 * margin) / std::max(max_y - min_y, span * 1e-3));
  auto px = [&](const Point& p) {
    const auto [x, y] = project(p);
    return std::make_pair(margin + (x - min_x) * scale, margin + (y - min_y) * scale);
  };
  std::string s = fmt::format(
      "<svg id=\"map\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\" aria-label=\"map of the "
      "routes\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fbfbf8\"/>\n",
      width, height, width, height);
  const auto [fx, fy] = px(*v.facility);
  for (size_t r = 0; r < v.routes.size(); ++r) {
    std::string path = fmt::format("{:.1f},{:.1f}", fx, fy);
    for (const StopRow& st : v.stops)
      if (st.route == static_cast<int>(r) && st.location) {
        const auto [x, y] = px(*st.location);
        path += fmt::format(" {:.1f},{:.1f}", x, y);
      }
    path += fmt::format(" {:.1f},{:.1f}", fx, fy);
    s += fmt::format(
        "<polyline class=\"route\" data-route=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.5\" "
        "stroke-opacity=\"0.85\"><title>{}</title></polyline>\n",
        r, path, route_colour(static_cast<int>(r)), html_escape(route_name(v.routes[r])));
  }
  for (const StopRow& st : v.stops) {
    if (!st.location) continue;
    const auto [x, y] = px(*st.location);
    const std::string title = fmt::format("{} · {} · {}{}", html_escape(who(st)), clock(st.pickup),
                                          html_escape(route_name(v.routes[static_cast<size_t>(st.route)])),
                                          st.wheelchair ? " · wheelchair" : "");
    const std::string colour = route_colour(st.route);
    if (st.wheelchair)  // a square with a white centre: visible in greyscale print too
      s += fmt::format(
          "<g class=\"stop wheelchair\" data-user=\"{}\" data-route=\"{}\"><rect x=\"{:.1f}\" y=\"{:.1f}\" "
          "width=\"11\" height=\"11\" fill=\"{}\"/><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"5\" height=\"5\" "
          "fill=\"#fff\"/><title>{}</title></g>\n",
          html_escape(st.user), st.route, x - 5.5, y - 5.5, colour, x - 2.5, y - 2.5, title);
    else
      s += fmt::format(
          "<g class=\"stop\" data-user=\"{}\" data-route=\"{}\"><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" "
          "fill=\"{}\"/><title>{}</title></g>\n",
          html_escape(st.user), st.route, x, y, colour, title);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"#333\">{}</text>\n", x + 7, y - 5,
                     st.order);
  }
  for (size_t i = 0; i < v.unassigned.size(); ++i) {  // left out: a hollow red ring with a cross, named
    if (!v.unassigned_locations[i]) continue;
    const auto [x, y] = px(*v.unassigned_locations[i]);
    const std::string& id = v.unassigned_ids[i];
    s += fmt::format(
        "<g class=\"stop unassigned\" data-user=\"{0}\"><circle cx=\"{1:.1f}\" cy=\"{2:.1f}\" r=\"6\" fill=\"#fff\" "
        "stroke=\"#c00\" stroke-width=\"2\"/><line x1=\"{3:.1f}\" y1=\"{4:.1f}\" x2=\"{5:.1f}\" y2=\"{6:.1f}\" "
        "stroke=\"#c00\" stroke-width=\"1.5\"/><title>{0}: not served</title></g>\n<text x=\"{7:.1f}\" y=\"{8:.1f}\" "
        "font-size=\"10\" fill=\"#c00\">{0}</text>\n",
        html_escape(id), x, y, x - 3.5, y - 3.5, x + 3.5, y + 3.5, x + 8, y - 6);
  }
  s += fmt::format(
      "<g class=\"facility\"><polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#c00\" "
      "stroke=\"#fff\"/><title>facility</title></g>\n</svg>\n",
      fx, fy - 9, fx - 8, fy + 6, fx + 8, fy + 6);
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
    s += fmt::format("<text x=\"4\" y=\"{:.1f}\" font-size=\"12\">{}</text>\n", y + 14, html_escape(route_name(route)));
    s += fmt::format(
        "<rect class=\"bar\" data-route=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"18\" "
        "fill=\"{}\" fill-opacity=\"0.25\" stroke=\"{}\"><title>{}: leaves {}, returns {}, OT {:.1f} "
        "min</title></rect>\n",
        r, x(route.leaves), y, std::max(x(route.returns) - x(route.leaves), 1.0), colour, colour,
        html_escape(route_name(route)), clock(route.leaves), clock(route.returns), route.ot);
    s += fmt::format(
        "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"#c00\" "
        "stroke-dasharray=\"3,2\"><title>latest return {3}</title></line>\n",
        x(route.due), y - 2, y + 20, clock(route.due));
    for (const StopRow& st : v.stops)
      if (st.route == static_cast<int>(r))
        s += fmt::format(
            "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" stroke-width=\"2\">"
            "<title>{4} {5}</title></line>\n",
            x(st.pickup), y, y + 18, colour, clock(st.pickup), html_escape(who(st)));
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
      "per vehicle, {} &times; minutes driven + {} &times; minutes at stops (tasks and waiting); MeanOT averages "
      "it over all {} vehicles, MaxOT is the largest, OT = MeanOT + MaxOT. Lower is better.</p>\n",
      detail::fmtnum(ev.weights.travel), detail::fmtnum(ev.weights.stay), inst.num_vehicles());
  return s;
}

std::string sheets(const PlanView& v) {
  std::string s;
  for (size_t r = 0; r < v.routes.size(); ++r) {
    const RouteRow& route = v.routes[r];
    // The driver's name and the vehicle's own extra texts (the fleet file's), then the day's date, if given.
    std::string more;
    if (!route.driver.empty()) more += " · driver: <span class=\"driver\">" + html_escape(route.driver) + "</span>";
    if (!route.extra.empty()) more += " · " + extra_text(route.extra);
    if (!v.date.empty()) more += " · " + html_escape(v.date);
    s += fmt::format(
        "<section class=\"sheet\" data-route=\"{}\">\n<h2><span class=\"swatch\" style=\"background:{}\"></span>"
        "Driver sheet: {} <small>({} seats){}</small></h2>\n<p>Leave the facility at <b>{}</b>; back by <b>{}</b> "
        "({}). {} user{}.</p>\n",
        r, route_colour(static_cast<int>(r)), html_escape(route_name(route)), route.seats, more, clock(route.leaves),
        clock(route.returns),
        v.dropoff ? "not before " + clock(route.due)
                  : fmt::format("latest {}: the earliest arrival due on board is {}, less {} min to get everyone in",
                                clock(route.due), clock(route.due + v.beta), detail::fmtnum(v.beta)),
        route.users, route.users == 1 ? "" : "s");
    s += v.dropoff ? "<table class=\"stops\">\n<tr><th>#</th><th>home at</th><th>user</th><th>wheelchair</th>"
                     "<th>from</th><th>window</th><th>ride</th><th>notes</th></tr>\n"
                   : "<table class=\"stops\">\n<tr><th>#</th><th>time</th><th>user</th><th>wheelchair</th>"
                     "<th>ready by</th><th>window</th><th>ride</th><th>notes</th></tr>\n";
    for (const StopRow& st : v.stops) {
      if (st.route != static_cast<int>(r)) continue;
      s += fmt::format(
          "<tr class=\"user\" data-user=\"{}\"><td>{}</td><td><b>{}</b></td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}-{}</td><td>{:.0f} min</td><td>{}</td></tr>\n",
          html_escape(st.user), st.order, clock(st.pickup),
          html_escape(who(st)) + (st.extra.empty() ? "" : "<div class=\"extra\">" + extra_text(st.extra) + "</div>"),
          st.wheelchair ? (st.seats > 1 ? fmt::format("yes ({} seats)", st.seats) : std::string("yes"))
                        : (st.seats > 1 ? fmt::format("({} seats)", st.seats) : std::string()),
          clock(st.window_open), clock(st.window_open), clock(st.window_close), st.ride, html_escape(st.notes));
    }
    s += fmt::format("<tr><td></td><td><b>{}</b></td><td colspan=\"6\">arrive at the facility</td></tr>\n",
                     clock(route.returns));
    s += "</table>\n</section>\n";
  }
  return s;
}

const char* const kStyle = R"(body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}
h1{margin:0 0 .3em}table{border-collapse:collapse;margin:.5em 0}
th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}
.kpi th{background:#f3f3f3}.ok{color:#080;font-weight:bold}.bad{color:#c00;font-weight:bold}
.warn{color:#b60;font-weight:bold}.reason,.hints{font-size:.9em;color:#444}.set-hint{background:#fff6e0;padding:.4em}
.swatch{display:inline-block;width:.9em;height:.9em;margin-right:.4em;vertical-align:middle}
.legend span{cursor:pointer;margin-right:1em;white-space:nowrap}.note{color:#666}
.dim{opacity:.15}svg{max-width:100%;height:auto}.sheet{margin-top:2em}.extra{font-size:.85em;color:#444}
@media print{.screen{display:none}.sheet{break-before:page}body{margin:0}}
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

std::string html_report(const Instance& inst, const Solution& sol, const Evaluation& ev, const ReportNotes& notes) {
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
  s += "<section class=\"screen\">\n<h2>Map</h2>\n<p class=\"legend\">";
  for (size_t r = 0; r < v.routes.size(); ++r)
    s += fmt::format("<span data-route=\"{}\"><span class=\"swatch\" style=\"background:{}\"></span>{}</span>", r,
                     route_colour(static_cast<int>(r)), html_escape(route_name(v.routes[r])));
  s += "</p>\n<p class=\"note\">Circles: users; squares with a white centre: wheelchair users; triangle: the "
       "facility; numbers: the order of pickup. Click a vehicle to pick out its route.</p>\n";
  s += map_svg(v);
  s += "<h2>Timeline</h2>\n" + timeline_svg(v) + "</section>\n";
  s += sheets(v);
  if (!v.unused_vehicles.empty()) {
    std::string names;
    for (const std::string& id : v.unused_vehicles) names += (names.empty() ? "" : ", ") + html_escape(id);
    s += "<p class=\"note\">Unused vehicles: " + names + "</p>\n";
  }
  s += "<script>\n" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return s;
}

}  // namespace nctd::report
