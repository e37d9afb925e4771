#pragma once
// Minimum-cost assignment of rows to distinct columns (rows <= columns), by
// the Hungarian method with potentials (Kuhn-Munkres, O(rows^2 columns)).
// Written here: Debian's C++ libraries offer no assignment solver short of
// an LP (CBC/Clp), which is heavier than the forty lines this takes; the
// sizes are a day's routes and vehicles (tens).
#include <vector>

namespace nctd {

// cost[r][c]; a pair that may not be chosen has cost kForbidden. Returns the
// column of each row, or an empty vector when no assignment avoids every
// forbidden pair (or there are more rows than columns).
inline constexpr double kForbidden = 1e18;
std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost);

}  // namespace nctd
