#pragma once
// The report's figures as self-contained SVG (written here: a few lines of
// text per element; no plotting library in Debian that a C++ build can take
// without a Python stack):
//   anytime_svg  one set: per method, the mean over its cells of (best
//                objective so far / best known objective of the instance)
//                against wall-clock seconds (log axis), from the stored
//                progress curves; a cell counts from its first plan on.
//   viol_svg     Viol.% per method, one group of bars per set.
#include <string>
#include <vector>

#include "experiment/report.h"
#include "experiment/store.h"

namespace nctd::experiment {

std::string anytime_svg(const std::vector<CellRow>& cells, const std::string& set);
std::string viol_svg(const std::vector<ReportRow>& rows);

// The curve the anytime plot draws for one method of one set: at each time
// of `grid`, the mean ratio over the cells that have a plan by then (0 where none has).
std::vector<double> anytime_curve(const std::vector<CellRow>& cells, const std::string& set, const std::string& method,
                                  const std::vector<double>& grid);

}  // namespace nctd::experiment
