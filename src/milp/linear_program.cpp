#include "milp/linear_program.h"

#include <algorithm>
#include <cmath>

namespace nctd::milp {

int LinearProgram::add_col(std::string name, double lb, double ub, double cost, bool is_integer) {
  col_names.push_back(std::move(name));
  col_lb.push_back(lb);
  col_ub.push_back(ub);
  obj.push_back(cost);
  integer.push_back(is_integer);
  return num_cols() - 1;
}

void LinearProgram::add_row(std::string name, std::vector<Term> terms, double lb, double ub) {
  // Merge repeated columns so every row is a proper sparse vector.
  std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) { return a.col < b.col; });
  std::vector<Term> merged;
  for (const Term& t : terms) {
    if (!merged.empty() && merged.back().col == t.col)
      merged.back().coef += t.coef;
    else
      merged.push_back(t);
  }
  std::erase_if(merged, [](const Term& t) { return t.coef == 0.0; });
  rows.push_back({std::move(name), std::move(merged), lb, ub});
}

double LinearProgram::objective_value(const std::vector<double>& x) const {
  double v = 0;
  for (int c = 0; c < num_cols(); ++c) v += obj[c] * x[c];
  return v;
}

double LinearProgram::max_violation(const std::vector<double>& x, std::string* where) const {
  double worst = 0;
  auto note = [&](double v, const std::string& name) {
    if (v > worst) {
      worst = v;
      if (where) *where = name;
    }
  };
  for (int c = 0; c < num_cols(); ++c) {
    note(col_lb[c] - x[c], col_names[c]);
    note(x[c] - col_ub[c], col_names[c]);
    if (integer[c]) note(std::fabs(x[c] - std::round(x[c])), col_names[c]);
  }
  for (const Row& r : rows) {
    double a = 0;
    for (const Term& t : r.terms) a += t.coef * x[t.col];
    note(r.lb - a, r.name);
    note(a - r.ub, r.name);
  }
  return worst;
}

}  // namespace nctd::milp
