#include "report/svg_map.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/clock.h"
#include "report/html.h"

namespace nctd::report {

namespace {

using Pixel = std::pair<double, double>;

// Homes and the facility projected into a width x height box with a margin, the aspect ratio kept. Lat/lng
// days are drawn equirectangular about the facility, which keeps distances true to a few per mille over a town;
// x/y days as given (y up).
class Frame {
 public:
  Frame(const PlanView& v, const std::vector<Point>& points, double width, double height, double margin)
      : latlng_(v.coords == CoordKind::LatLng),
        x_scale_(latlng_ ? std::cos(v.facility->a * M_PI / 180) : 1),  // Point is (lat, lng) for LatLng
        margin_(margin) {
    double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
    min_x_ = min_y_ = std::numeric_limits<double>::infinity();
    for (const Point& p : points) {
      const auto [x, y] = plane(p);
      min_x_ = std::min(min_x_, x), max_x = std::max(max_x, x);
      min_y_ = std::min(min_y_, y), max_y = std::max(max_y, y);
    }
    // A route of one home due north of the facility has no width: a floor on each side keeps the scale finite.
    const double span = std::max({max_x - min_x_, max_y - min_y_, 1e-9});
    scale_ = std::min((width - 2 * margin) / std::max(max_x - min_x_, span * 1e-3),
                      (height - 2 * margin) / std::max(max_y - min_y_, span * 1e-3));
  }
  Pixel operator()(const Point& p) const {
    const auto [x, y] = plane(p);
    return {margin_ + (x - min_x_) * scale_, margin_ + (y - min_y_) * scale_};
  }

 private:
  Pixel plane(const Point& p) const { return latlng_ ? Pixel{p.b * x_scale_, -p.a} : Pixel{p.a, -p.b}; }
  bool latlng_;
  double x_scale_, margin_, min_x_ = 0, min_y_ = 0, scale_ = 1;
};

// The route as a closed line: facility, its homes in order, facility.
std::string route_polyline(const PlanView& v, int route, const Frame& px) {
  const auto [fx, fy] = px(*v.facility);
  std::string points = fmt::format("{:.1f},{:.1f}", fx, fy);
  for (const StopRow& st : v.stops)
    if (st.route == route && st.location) {
      const auto [x, y] = px(*st.location);
      points += fmt::format(" {:.1f},{:.1f}", x, y);
    }
  points += fmt::format(" {:.1f},{:.1f}", fx, fy);
  return fmt::format(
      "<polyline class=\"route\" data-route=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.5\" "
      "stroke-opacity=\"0.85\"><title>{}</title></polyline>\n",
      route, points, route_colour(route), html_escape(vehicle_label(v.routes[static_cast<size_t>(route)])));
}

std::string facility_marker(const Frame& px, const PlanView& v, double size) {
  const auto [fx, fy] = px(*v.facility);
  return fmt::format(
      "<g class=\"facility\"><polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#c00\" "
      "stroke=\"#fff\"/><title>facility</title></g>\n",
      fx, fy - size, fx - size * 0.9, fy + size * 0.7, fx + size * 0.9, fy + size * 0.7);
}

std::string stop_title(const PlanView& v, const StopRow& st) {
  return fmt::format("{} · {} · {}{}", html_escape(user_label(st)), format_clock(st.pickup),
                     html_escape(vehicle_label(v.routes[static_cast<size_t>(st.route)])),
                     st.wheelchair ? " · wheelchair" : "");
}

// The day's map: a small marker per home with its pickup order beside it (a wheelchair user's a square with a
// white centre, visible in greyscale print too), the users left out as hollow red rings with a cross.
std::string day_stop_marker(const PlanView& v, const StopRow& st, const Frame& px) {
  const auto [x, y] = px(*st.location);
  const std::string colour = route_colour(st.route), title = stop_title(v, st);
  std::string s =
      st.wheelchair
          ? fmt::format(
                "<g class=\"stop wheelchair\" data-user=\"{}\" data-route=\"{}\"><rect x=\"{:.1f}\" y=\"{:.1f}\" "
                "width=\"11\" height=\"11\" fill=\"{}\"/><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"5\" height=\"5\" "
                "fill=\"#fff\"/><title>{}</title></g>\n",
                html_escape(st.user), st.route, x - 5.5, y - 5.5, colour, x - 2.5, y - 2.5, title)
          : fmt::format(
                "<g class=\"stop\" data-user=\"{}\" data-route=\"{}\"><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" "
                "fill=\"{}\"/><title>{}</title></g>\n",
                html_escape(st.user), st.route, x, y, colour, title);
  return s + fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"#333\">{}</text>\n", x + 7, y - 5,
                         st.order);
}

std::string left_out_marker(const std::string& id, const Point& home, const Frame& px) {
  const auto [x, y] = px(home);
  return fmt::format(
      "<g class=\"stop unassigned\" data-user=\"{0}\"><circle cx=\"{1:.1f}\" cy=\"{2:.1f}\" r=\"6\" fill=\"#fff\" "
      "stroke=\"#c00\" stroke-width=\"2\"/><line x1=\"{3:.1f}\" y1=\"{4:.1f}\" x2=\"{5:.1f}\" y2=\"{6:.1f}\" "
      "stroke=\"#c00\" stroke-width=\"1.5\"/><title>{0}: not served</title></g>\n<text x=\"{7:.1f}\" y=\"{8:.1f}\" "
      "font-size=\"10\" fill=\"#c00\">{0}</text>\n",
      html_escape(id), x, y, x - 3.5, y - 3.5, x + 3.5, y + 3.5, x + 8, y - 6);
}

// A driver's sheet map: the pickup order inside a larger marker, white on the route's colour, so the numbers
// read at arm's length in a car; a square for a wheelchair user, as on the day's map.
std::string numbered_stop_marker(const PlanView& v, const StopRow& st, const Frame& px) {
  const auto [x, y] = px(*st.location);
  const std::string colour = route_colour(st.route), title = stop_title(v, st);
  const std::string shape =
      st.wheelchair
          ? fmt::format(
                "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"18\" height=\"18\" fill=\"{}\" "
                "stroke=\"#fff\"/>",
                x - 9, y - 9, colour)
          : fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9.5\" fill=\"{}\" stroke=\"#fff\"/>", x, y, colour);
  return fmt::format(
      "<g class=\"stop{}\" data-user=\"{}\">{}<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" font-weight=\"bold\" "
      "fill=\"#fff\" text-anchor=\"middle\">{}</text><title>{}</title></g>\n",
      st.wheelchair ? " wheelchair" : "", html_escape(st.user), shape, x, y + 4, st.order, title);
}

}  // namespace

bool has_map(const PlanView& v) { return v.coords != CoordKind::None && v.facility.has_value(); }

std::string day_map_svg(const PlanView& v) {
  std::vector<Point> points;
  if (v.facility) points.push_back(*v.facility);
  for (const StopRow& s : v.stops)
    if (s.location) points.push_back(*s.location);
  for (const auto& home : v.unassigned_locations)
    if (home) points.push_back(*home);
  if (!has_map(v) || points.size() < 2)
    return "<p class=\"note\">No map: the day gives travel minutes, not coordinates.</p>\n";
  const double width = 760, height = 560;
  const Frame px(v, points, width, height, 20);
  std::string s = fmt::format(
      "<svg id=\"map\" viewBox=\"0 0 {0} {1}\" width=\"{0}\" height=\"{1}\" role=\"img\" aria-label=\"map of the "
      "routes\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fbfbf8\"/>\n",
      width, height);
  for (size_t r = 0; r < v.routes.size(); ++r) s += route_polyline(v, static_cast<int>(r), px);
  for (const StopRow& st : v.stops)
    if (st.location) s += day_stop_marker(v, st, px);
  for (size_t i = 0; i < v.unassigned.size(); ++i)
    if (v.unassigned_locations[i]) s += left_out_marker(v.unassigned_ids[i], *v.unassigned_locations[i], px);
  return s + facility_marker(px, v, 9) + "</svg>\n";
}

std::string route_map_svg(const PlanView& v, int route) {
  if (!has_map(v)) return "";
  std::vector<Point> points = {*v.facility};
  for (const StopRow& st : v.stops)
    if (st.route == route && st.location) points.push_back(*st.location);
  if (points.size() < 2) return "";
  // Small enough to sit beside the sheet's times on A4 portrait, the margin wide enough for a whole marker.
  const double width = 320, height = 230;
  const Frame px(v, points, width, height, 16);
  std::string s = fmt::format(
      "<svg class=\"route-map\" data-route=\"{0}\" viewBox=\"0 0 {1} {2}\" width=\"{1}\" height=\"{2}\" "
      "role=\"img\" aria-label=\"map of the route of {3}\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fbfbf8\" "
      "stroke=\"#ccc\"/>\n",
      route, width, height, html_escape(vehicle_label(v.routes[static_cast<size_t>(route)])));
  s += route_polyline(v, route, px);
  for (const StopRow& st : v.stops)
    if (st.route == route && st.location) s += numbered_stop_marker(v, st, px);
  return s + facility_marker(px, v, 11) + "</svg>\n";
}

}  // namespace nctd::report
