#include "milp/lp_session.h"

#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <OsiClpSolverInterface.hpp>

#include "milp/clp_stop.h"
#include "milp/osi_problem.h"

namespace nctd::milp {

struct LpSession::Impl {
  OsiClpSolverInterface solver;
  bool solved_once = false;
  bool rows_added = false;  // since the last solve
};

LpSession::LpSession(const LinearProgram& lp) : impl_(std::make_unique<Impl>()) {
  OsiClpSolverInterface& s = impl_->solver;
  s.messageHandler()->setLogLevel(0);
  s.getModelPtr()->messageHandler()->setLogLevel(0);
  load_problem(lp, s);
  for (int j = 0; j < s.getNumCols(); ++j) s.setContinuous(j);
  // The dual simplex for the first solve: Clp's automatic choice for LPs with
  // many more columns than rows ("sprint") prints to stdout unasked (see
  // cbc_solve.cpp). Later solves start from the last basis, which stays
  // primal feasible when columns are added: the primal simplex.
  ClpSolve options;
  options.setSolveType(ClpSolve::useDual);
  s.setSolveOptions(options);
}

LpSession::~LpSession() = default;

Status LpSession::solve(StopToken& stop) {
  OsiClpSolverInterface& s = impl_->solver;
  ClpStopHandler::Flags flags;
  {
    ClpStopHandler handler(&stop, &flags);
    s.getModelPtr()->passInEventHandler(&handler);  // Clp keeps a clone
  }
  if (impl_->solved_once) {
    // Added columns keep the basis primal feasible: the primal simplex; added rows keep it dual feasible.
    s.setHintParam(OsiDoDualInResolve, impl_->rows_added, OsiHintDo);
    s.resolve();
  } else {
    s.initialSolve();
  }
  impl_->solved_once = true;
  impl_->rows_added = false;
  if (flags.fired.load()) return Status::Interrupted;
  if (s.isProvenOptimal()) return Status::Optimal;
  if (s.isProvenPrimalInfeasible()) return Status::Infeasible;
  return Status::NoSolution;
}

double LpSession::objective() const { return impl_->solver.getObjValue(); }

std::vector<double> LpSession::row_duals() const {
  const OsiClpSolverInterface& s = impl_->solver;
  return {s.getRowPrice(), s.getRowPrice() + s.getNumRows()};
}

std::vector<double> LpSession::reduced_costs() const {
  const OsiClpSolverInterface& s = impl_->solver;
  return {s.getReducedCost(), s.getReducedCost() + s.getNumCols()};
}

std::vector<double> LpSession::values() const {
  const OsiClpSolverInterface& s = impl_->solver;
  return {s.getColSolution(), s.getColSolution() + s.getNumCols()};
}

int LpSession::add_column(double lb, double ub, double cost, const std::vector<Term>& terms) {
  std::vector<int> rows;
  std::vector<double> coefs;
  for (const Term& t : terms) {
    rows.push_back(t.col);  // a column's terms name rows
    coefs.push_back(t.coef);
  }
  OsiClpSolverInterface& s = impl_->solver;
  s.addCol(static_cast<int>(rows.size()), rows.data(), coefs.data(), lb, ub == kInf ? s.getInfinity() : ub, cost);
  return s.getNumCols() - 1;
}

int LpSession::add_row(double lb, double ub, const std::vector<Term>& terms) {
  std::vector<int> cols;
  std::vector<double> coefs;
  for (const Term& t : terms) {
    cols.push_back(t.col);
    coefs.push_back(t.coef);
  }
  OsiClpSolverInterface& s = impl_->solver;
  const double inf = s.getInfinity();
  s.addRow(static_cast<int>(cols.size()), cols.data(), coefs.data(), lb == -kInf ? -inf : lb, ub == kInf ? inf : ub);
  impl_->rows_added = true;
  return s.getNumRows() - 1;
}

int LpSession::num_cols() const { return impl_->solver.getNumCols(); }
int LpSession::num_rows() const { return impl_->solver.getNumRows(); }

}  // namespace nctd::milp
