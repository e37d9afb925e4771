#pragma once
// A linear program kept in Clp between solves, for column generation
// (exact/column_generation.h): solve, read the duals, add columns, solve again
// from the last basis. No COIN header leaks here.
#include <memory>
#include <vector>

#include "core/status.h"
#include "core/stop.h"
#include "milp/linear_program.h"

namespace nctd::milp {

class LpSession {
 public:
  // Integrality is ignored: the LP relaxation of lp.
  explicit LpSession(const LinearProgram& lp);
  ~LpSession();
  LpSession(const LpSession&) = delete;
  LpSession& operator=(const LpSession&) = delete;

  // Optimal, Infeasible, Interrupted (the token tripped inside Clp) or
  // NoSolution (Clp gave up: unbounded, numerical trouble).
  Status solve(StopToken& stop);

  // After an Optimal solve. Duals follow the reduced-cost convention
  // d_j = c_j - sum_i a_ij dual_i (minimisation): >= 0 at an upper-bounded
  // row (<=) is impossible, so dual <= 0 there, >= 0 at a >= row.
  double objective() const;
  std::vector<double> row_duals() const;
  std::vector<double> reduced_costs() const;
  std::vector<double> values() const;

  // Appends a continuous column (terms name rows); returns its index.
  int add_column(double lb, double ub, double cost, const std::vector<Term>& terms);
  // Appends a row lb <= sum terms <= ub (terms name columns); returns its
  // index. The next solve starts from the last basis by the dual simplex
  // (the added rows make it primal infeasible, not dual).
  int add_row(double lb, double ub, const std::vector<Term>& terms);
  int num_cols() const;
  int num_rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nctd::milp
