#include "experiment/plots.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace nctd::experiment {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWidth = 640, kHeight = 400, kLeft = 60, kRight = 170, kTop = 30, kBottom = 50;
const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::map<std::string, double> best_known_objective(const std::vector<CellRow>& cells) {
  std::map<std::string, double> best;
  for (const CellRow& c : cells)
    if (c.feasible) {
      auto [it, fresh] = best.try_emplace(c.instance, c.objective);
      if (!fresh) it->second = std::min(it->second, c.objective);
    }
  return best;
}

std::vector<std::string> methods_of(const std::vector<CellRow>& cells, const std::string& set) {
  std::vector<std::string> out;
  for (const CellRow& c : cells)
    if ((set.empty() || c.set == set) && std::find(out.begin(), out.end(), c.method) == out.end())
      out.push_back(c.method);
  return out;
}

// The legend's entry of the m-th of n methods: its marker and its name (closer together when many).
std::string legend_entry(size_t m, size_t n, const std::string& method) {
  const double step = std::min(18.0, (kHeight - kTop - 12) / static_cast<double>(std::max<size_t>(n, 1)));
  const double y = kTop + step * static_cast<double>(m);
  return marker_svg(series_style(m), kWidth - kRight + 16, y + 6, std::min(10.0, step - 2)) +
         fmt::format("<text x=\"{}\" y=\"{:.1f}\">{}</text>\n", kWidth - kRight + 28, y + 10, escape(method));
}

std::string header(const std::string& title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"18\" font-size=\"14\">{}</text>\n",
      kWidth, kHeight, kWidth, kHeight, kLeft, escape(title));
}

}  // namespace

SeriesStyle series_style(size_t index) {
  return {kColours[index % std::size(kColours)], static_cast<Marker>(index % kMarkers)};
}

std::string marker_svg(const SeriesStyle& style, double x, double y, double size) {
  const double r = size / 2;
  const std::string& c = style.colour;
  auto polygon = [&](const std::vector<std::pair<double, double>>& points) {
    std::string p;
    for (const auto& [dx, dy] : points) p += fmt::format("{:.1f},{:.1f} ", x + dx * r, y + dy * r);
    p.pop_back();
    return fmt::format("<polygon points=\"{}\" fill=\"{}\" stroke=\"{}\"/>\n", p, c, c);
  };
  auto strokes = [&](double x0, double y0, double x1, double y1, double x2, double y2, double x3, double y3) {
    return fmt::format(
        "<path d=\"M{:.1f},{:.1f}L{:.1f},{:.1f}M{:.1f},{:.1f}L{:.1f},{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"2\" fill=\"none\"/>\n",
        x0, y0, x1, y1, x2, y2, x3, y3, c);
  };
  const double d = r * 0.8;  // the cross's half-width
  switch (style.marker) {
    case Marker::Circle:
      return fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"{}\"/>\n", x, y, r, c);
    case Marker::Square:
      return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n", x - r,
                         y - r, size, size, c);
    case Marker::TriangleUp:
      return polygon({{0, -1}, {1, 1}, {-1, 1}});
    case Marker::Diamond:
      return polygon({{0, -1}, {1, 0}, {0, 1}, {-1, 0}});
    case Marker::Cross:
      return strokes(x - d, y - d, x + d, y + d, x - d, y + d, x + d, y - d);
    case Marker::Plus:
      return strokes(x - r, y, x + r, y, x, y - r, x, y + r);
    case Marker::TriangleDown:
      return polygon({{-1, -1}, {1, -1}, {0, 1}});
    case Marker::Star:
      break;
  }
  std::vector<std::pair<double, double>> star;  // five points, outer radius 1, inner 0.45
  for (int k = 0; k < 10; ++k) {
    const double a = -kPi / 2 + k * kPi / 5, q = k % 2 == 0 ? 1 : 0.45;
    star.push_back({q * std::cos(a), q * std::sin(a)});
  }
  return polygon(star);
}

std::vector<double> anytime_curve(const std::vector<CellRow>& cells, const std::string& set, const std::string& method,
                                  const std::vector<double>& grid) {
  const std::map<std::string, double> best = best_known_objective(cells);
  std::vector<double> sum(grid.size(), 0);
  std::vector<int> count(grid.size(), 0);
  for (const CellRow& c : cells) {
    if (c.set != set || c.method != method || !best.count(c.instance) || !(best.at(c.instance) > 0)) continue;
    for (size_t g = 0; g < grid.size(); ++g) {
      double so_far = std::numeric_limits<double>::infinity();
      for (const CurvePoint& p : c.curve)
        if (p.seconds <= grid[g] && std::isfinite(p.objective)) so_far = std::min(so_far, p.objective);
      // The final plan counts from the cell's end (a method may report no event with it).
      if (c.feasible && c.seconds <= grid[g]) so_far = std::min(so_far, c.objective);
      if (!std::isfinite(so_far)) continue;
      sum[g] += so_far / best.at(c.instance);
      ++count[g];
    }
  }
  std::vector<double> out(grid.size(), 0);
  for (size_t g = 0; g < grid.size(); ++g) out[g] = count[g] > 0 ? sum[g] / count[g] : 0;
  return out;
}

std::string anytime_svg(const std::vector<CellRow>& cells, const std::string& set) {
  double t_max = 0.01;
  for (const CellRow& c : cells)
    if (c.set == set) t_max = std::max(t_max, c.seconds);
  const double t_min = std::min(0.001, t_max / 10);
  std::vector<double> grid;
  for (int i = 0; i <= 60; ++i) grid.push_back(t_min * std::pow(t_max / t_min, i / 60.0));
  const std::vector<std::string> methods = methods_of(cells, set);
  std::vector<std::vector<double>> curves;
  double y_max = 1.01;
  for (const std::string& m : methods) {
    curves.push_back(anytime_curve(cells, set, m, grid));
    for (double v : curves.back()) y_max = std::max(y_max, v);
  }
  y_max = std::min(y_max, 2.0);  // beyond 2x the best known the curve leaves the plot
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  auto x_of = [&](double t) { return kLeft + pw * std::log(t / t_min) / std::log(t_max / t_min); };
  auto y_of = [&](double r) { return kTop + ph * (1 - (std::min(r, y_max) - 1) / (y_max - 1)); };
  std::string s = header("anytime: objective / best known, " + set);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", kLeft, kTop,
                   pw, ph);
  for (double t = std::pow(10, std::floor(std::log10(t_min))); t <= t_max * 1.0001; t *= 10)
    if (t >= t_min)
      s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", x_of(t), kTop + ph + 16,
                       fmt::format("{:g}", t));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">seconds (log)</text>\n", kLeft + pw / 2,
                   kTop + ph + 36);
  for (int k = 0; k <= 4; ++k) {
    const double r = 1 + (y_max - 1) * k / 4;
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3f}</text>\n", kLeft - 4, y_of(r) + 4, r);
  }
  for (size_t m = 0; m < methods.size(); ++m) {
    std::string points;
    for (size_t g = 0; g < grid.size(); ++g)
      if (curves[m][g] > 0) points += fmt::format("{:.1f},{:.1f} ", x_of(grid[g]), y_of(curves[m][g]));
    const SeriesStyle style = series_style(m);
    if (!points.empty())
      s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\" points=\"{}\"/>\n", style.colour,
                       points);
    // Markers every 12 grid points, shifted per method so that curves lying on each other still show theirs.
    for (size_t g = m % 12; g < grid.size(); g += 12)
      if (curves[m][g] > 0) s += marker_svg(style, x_of(grid[g]), y_of(curves[m][g]));
    s += legend_entry(m, methods.size(), methods[m]);
  }
  return s + "</svg>\n";
}

std::string viol_svg(const std::vector<ReportRow>& rows) {
  std::vector<std::string> sets, methods;
  for (const ReportRow& r : rows) {
    if (std::find(sets.begin(), sets.end(), r.set) == sets.end()) sets.push_back(r.set);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  const double group = pw / std::max<size_t>(sets.size(), 1), bar = group * 0.8 / std::max<size_t>(methods.size(), 1);
  std::string s = header("Viol.% (instances without a feasible plan)");
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", kLeft, kTop,
                   pw, ph);
  for (int k = 0; k <= 4; ++k)
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", kLeft - 4,
                     kTop + ph * (1 - k / 4.0) + 4, 25 * k);
  for (size_t g = 0; g < sets.size(); ++g) {
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", kLeft + group * (g + 0.5),
                     kTop + ph + 16, escape(sets[g]));
    for (const ReportRow& r : rows) {
      if (r.set != sets[g]) continue;
      const size_t m = static_cast<size_t>(std::find(methods.begin(), methods.end(), r.method) - methods.begin());
      const double h = ph * r.viol_pct / 100;
      const SeriesStyle style = series_style(m);
      const double x = kLeft + group * g + group * 0.1 + bar * m;
      s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n", x,
                       kTop + ph - h, bar * 0.9, h, style.colour);
      // The marker above the bar (at the axis for 0%), as wide as the bar allows.
      const double size = std::clamp(bar * 0.9, 3.0, 8.0);
      s += marker_svg(style, x + bar * 0.45, kTop + ph - h - size / 2 - 1, size);
    }
  }
  for (size_t m = 0; m < methods.size(); ++m) s += legend_entry(m, methods.size(), methods[m]);
  return s + "</svg>\n";
}

}  // namespace nctd::experiment
