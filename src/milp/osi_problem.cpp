#include "milp/osi_problem.h"

#include <CoinMpsIO.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/errors.h"

namespace nctd::milp {

namespace {

// Osi's infinity for our +-inf bounds.
double osi_bound(const OsiSolverInterface& s, double v) {
  if (std::isinf(v)) return v > 0 ? s.getInfinity() : -s.getInfinity();
  return v;
}

// Coin's writers report an unwritable path only on stderr; check first.
void require_writable(const std::string& path, const char* what) {
  std::ofstream probe(path);
  if (!probe) throw InputError(path, std::string("cannot write the ") + what + " file: " + std::strerror(errno));
}

// Row names (objective last) and column names as writeLpNative wants them.
struct Names {
  std::vector<const char*> rows, cols;
  explicit Names(const LinearProgram& lp) {
    for (const Row& r : lp.rows) rows.push_back(r.name.c_str());
    rows.push_back("obj");  // writeLpNative takes the objective's name last
    for (const std::string& c : lp.col_names) cols.push_back(c.c_str());
  }
};

}  // namespace

void load_problem(const LinearProgram& lp, OsiSolverInterface& solver) {
  // One matrix from all triplets at once: appending rows one by one
  // reallocates the matrix each time (quadratic; 28 s for a 50-user day).
  std::vector<int> row_idx, col_idx;
  std::vector<double> val;
  std::vector<double> rlb, rub;
  rlb.reserve(lp.rows.size());
  rub.reserve(lp.rows.size());
  for (size_t r = 0; r < lp.rows.size(); ++r) {
    for (const Term& t : lp.rows[r].terms) {
      row_idx.push_back(static_cast<int>(r));
      col_idx.push_back(t.col);
      val.push_back(t.coef);
    }
    rlb.push_back(osi_bound(solver, lp.rows[r].lb));
    rub.push_back(osi_bound(solver, lp.rows[r].ub));
  }
  CoinPackedMatrix m(/*colordered=*/false, row_idx.data(), col_idx.data(), val.data(),
                     static_cast<CoinBigIndex>(val.size()));
  m.setDimensions(lp.num_rows(), lp.num_cols());
  std::vector<double> clb(lp.col_lb), cub(lp.col_ub);
  for (double& v : clb) v = osi_bound(solver, v);
  for (double& v : cub) v = osi_bound(solver, v);
  solver.loadProblem(m, clb.data(), cub.data(), lp.obj.data(), rlb.data(), rub.data());
  for (int c = 0; c < lp.num_cols(); ++c) {
    if (lp.integer[c]) solver.setInteger(c);
    solver.setColName(c, lp.col_names[c]);
  }
  for (int r = 0; r < lp.num_rows(); ++r) solver.setRowName(r, lp.rows[r].name);
  solver.setObjSense(1.0);  // minimise
}

void write_mps(const LinearProgram& lp, const std::string& path) {
  require_writable(path, "MPS");
  OsiClpSolverInterface s;
  load_problem(lp, s);
  // CoinMpsIO directly: Osi's writeMpsNative always gzips (and renames) the file.
  std::vector<char> integrality(lp.integer.begin(), lp.integer.end());
  std::vector<std::string> rows;
  for (const Row& r : lp.rows) rows.push_back(r.name);
  CoinMpsIO writer;
  writer.setMpsData(*s.getMatrixByCol(), s.getInfinity(), s.getColLower(), s.getColUpper(), s.getObjCoefficients(),
                    integrality.data(), s.getRowLower(), s.getRowUpper(), lp.col_names, rows);
  writer.setProblemName("nctd");
  writer.setObjectiveName("obj");
  writer.messageHandler()->setLogLevel(0);
  if (writer.writeMps(path.c_str(), /*compression=*/0, /*formatType=*/1 /* extra accuracy */, /*numberAcross=*/1) != 0)
    throw InputError(path, "cannot write the MPS file");
}

void write_lp(const LinearProgram& lp, const std::string& path) {
  require_writable(path, "LP");
  OsiClpSolverInterface s;
  load_problem(lp, s);
  Names names(lp);
  if (s.writeLpNative(path.c_str(), names.rows.data(), names.cols.data(), /*epsilon=*/1e-12, /*numberAcross=*/10,
                      /*decimals=*/12) != 0)
    throw InputError(path, "cannot write the LP file");
}

}  // namespace nctd::milp
