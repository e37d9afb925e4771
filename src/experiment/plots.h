#pragma once
// The report's figures as self-contained SVG (written here: a few lines of
// text per element; no plotting library in Debian that a C++ build can take
// without a Python stack):
//   anytime_svg  one set: per method, the mean over its cells of (best
//                objective so far / best known objective of the instance)
//                against wall-clock seconds (log axis), from the stored
//                progress curves; a cell counts from its first plan on.
//   viol_svg     Viol.% per method, one group of bars per set.
// Each method has its own colour and marker shape (series_style: by the
// method's place in the order the cells first name them), drawn on its curve
// or above its bars and in the legend, so that 13 and more methods stay
// apart (40 distinct pairs: 10 colours x 8 shapes).
#include <string>
#include <utility>
#include <vector>

#include "experiment/report.h"
#include "experiment/store.h"

namespace nctd::experiment {

enum class Marker { Circle, Square, TriangleUp, Diamond, Cross, Plus, TriangleDown, Star };
inline constexpr size_t kMarkers = 8;
struct SeriesStyle {
  std::string colour;  // "#rrggbb"
  Marker marker = Marker::Circle;
  bool operator<(const SeriesStyle& o) const {
    return std::make_pair(colour, marker) < std::make_pair(o.colour, o.marker);
  }
};
// The style of the index-th method: colour index % 10, marker index % 8 (distinct for 40 methods in a row).
SeriesStyle series_style(size_t index);
// One marker as an SVG element centred at (x, y), about `size` across.
std::string marker_svg(const SeriesStyle& style, double x, double y, double size = 8);

std::string anytime_svg(const std::vector<CellRow>& cells, const std::string& set);
std::string viol_svg(const std::vector<ReportRow>& rows);

// The curve the anytime plot draws for one method of one set: at each time
// of `grid`, the mean ratio over the cells that have a plan by then (0 where none has).
std::vector<double> anytime_curve(const std::vector<CellRow>& cells, const std::string& set, const std::string& method,
                                  const std::vector<double>& grid);

}  // namespace nctd::experiment
