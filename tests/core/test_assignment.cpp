// The minimum-cost assignment (core/assignment.h): hand cases, forbidden
// pairs, no assignment, and the optimum of every permutation on random
// rectangular matrices.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/assignment.h"
#include "core/rng.h"

namespace nctd {
namespace {

double total(const std::vector<std::vector<double>>& cost, const std::vector<int>& column) {
  double t = 0;
  for (size_t r = 0; r < column.size(); ++r) t += cost[r][column[r]];
  return t;
}

TEST(Assignment, HandCase) {
  const std::vector<std::vector<double>> cost = {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
  // Optimum: row 0 -> 1 (1), row 1 -> 0 (2), row 2 -> 2 (2): 5 (every other permutation costs 6 or more).
  EXPECT_EQ(min_cost_assignment(cost), (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, AvoidsForbiddenPairsAndSaysWhenItCannot) {
  const std::vector<std::vector<double>> cost = {{kForbidden, 5}, {0, kForbidden}};
  EXPECT_EQ(min_cost_assignment(cost), (std::vector<int>{1, 0}));
  EXPECT_TRUE(min_cost_assignment({{kForbidden, kForbidden}, {0, 1}}).empty());
  EXPECT_TRUE(min_cost_assignment({{1}, {2}}).empty());  // more rows than columns
  EXPECT_TRUE(min_cost_assignment({}).empty());
  // Negative costs are costs like any other.
  EXPECT_EQ(min_cost_assignment({{-3, -1, 0}, {-2, -5, 0}}), (std::vector<int>{0, 1}));
}

TEST(AssignmentProperty, EqualsTheBestOfEveryAssignmentOnRandomMatrices) {
  Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + rng.uniform_int(0, 4), cols = rows + rng.uniform_int(0, 2);
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    for (auto& row : cost)
      for (double& c : row) c = rng.uniform_real(0, 1) < 0.2 ? kForbidden : rng.uniform_int(-5, 9);
    // Brute force: every injective map of rows into columns.
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = kForbidden;
    do {
      const std::vector<int> column(perm.begin(), perm.begin() + rows);
      bool allowed = true;
      for (int r = 0; r < rows; ++r) allowed &= cost[r][column[r]] < kForbidden;
      if (allowed) best = std::min(best, total(cost, column));
    } while (std::next_permutation(perm.begin(), perm.end()));
    const std::vector<int> got = min_cost_assignment(cost);
    if (best >= kForbidden) {
      EXPECT_TRUE(got.empty()) << "trial " << trial;
      continue;
    }
    ASSERT_EQ(static_cast<int>(got.size()), rows) << "trial " << trial;
    std::vector<int> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "a column twice, trial " << trial;
    EXPECT_DOUBLE_EQ(total(cost, got), best) << "trial " << trial;
  }
}

}  // namespace
}  // namespace nctd
