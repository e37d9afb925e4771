#include "core/assignment.h"

#include <limits>

namespace nctd {

std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost) {
  const int rows = static_cast<int>(cost.size());
  if (rows == 0) return {};
  const int cols = static_cast<int>(cost.front().size());
  if (rows > cols) return {};
  // A forbidden pair costs more than any assignment of allowed pairs can, so the optimum avoids it whenever it can.
  double allowed_total = 1;
  for (const auto& row : cost)
    for (double c : row)
      if (c < kForbidden) allowed_total += c < 0 ? -c : c;
  const double big = 4 * allowed_total;
  auto at = [&](int r, int c) { return cost[r][c] < kForbidden ? cost[r][c] : big; };
  // 1-based potentials u (rows), v (columns); way / owner as in the classic formulation.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0), v(cols + 1, 0);
  std::vector<int> owner(cols + 1, 0), way(cols + 1, 0);
  for (int r = 1; r <= rows; ++r) {
    owner[0] = r;
    int c0 = 0;
    std::vector<double> least(cols + 1, inf);
    std::vector<char> used(cols + 1, 0);
    do {
      used[c0] = 1;
      const int r0 = owner[c0];
      double delta = inf;
      int c1 = 0;
      for (int c = 1; c <= cols; ++c) {
        if (used[c]) continue;
        const double reduced = at(r0 - 1, c - 1) - u[r0] - v[c];
        if (reduced < least[c]) {
          least[c] = reduced;
          way[c] = c0;
        }
        if (least[c] < delta) {
          delta = least[c];
          c1 = c;
        }
      }
      for (int c = 0; c <= cols; ++c) {
        if (used[c]) {
          u[owner[c]] += delta;
          v[c] -= delta;
        } else {
          least[c] -= delta;
        }
      }
      c0 = c1;
    } while (owner[c0] != 0);
    do {
      const int c1 = way[c0];
      owner[c0] = owner[c1];
      c0 = c1;
    } while (c0 != 0);
  }
  std::vector<int> column_of(rows, -1);
  for (int c = 1; c <= cols; ++c)
    if (owner[c] != 0) column_of[owner[c] - 1] = c - 1;
  for (int r = 0; r < rows; ++r)
    if (cost[r][column_of[r]] >= kForbidden) return {};
  return column_of;
}

}  // namespace nctd
