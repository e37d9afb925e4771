#pragma once
// A solver-neutral mixed-integer linear program: named columns with bounds,
// objective and integrality, named rows lb <= a.x <= ub. The model builder
// fills one; the CBC backend and the MPS/LP export read it. Keeping it free
// of COIN headers lets the formulation be tested without a solver.
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace nctd::milp {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Term {
  int col;
  double coef;
};

struct Row {
  std::string name;
  std::vector<Term> terms;
  double lb = -kInf;
  double ub = kInf;
};

struct LinearProgram {
  std::vector<std::string> col_names;
  std::vector<double> col_lb, col_ub, obj;
  std::vector<bool> integer;
  std::vector<Row> rows;

  int num_cols() const { return static_cast<int>(col_names.size()); }
  int num_rows() const { return static_cast<int>(rows.size()); }

  int add_col(std::string name, double lb, double ub, double cost, bool is_integer);
  void add_row(std::string name, std::vector<Term> terms, double lb, double ub);

  // c^T x.
  double objective_value(const std::vector<double>& x) const;
  // Largest violation of a bound, a row or integrality by x (0 when feasible).
  // Used to check a warm start before handing it to a solver.
  double max_violation(const std::vector<double>& x, std::string* where = nullptr) const;
};

}  // namespace nctd::milp
