#pragma once
// Loading a LinearProgram into an Osi solver and writing it as MPS / LP.
// The only place besides cbc_solve.cpp that sees COIN headers.
#include <string>

#include "milp/linear_program.h"

class OsiSolverInterface;

namespace nctd::milp {

// Columns, rows, bounds, objective, integrality and names.
void load_problem(const LinearProgram& lp, OsiSolverInterface& solver);

// Full-precision MPS ("extra accuracy") and LP (12 decimals) with our names;
// throw InputError (naming the path) when the file cannot be written.
void write_mps(const LinearProgram& lp, const std::string& path);
void write_lp(const LinearProgram& lp, const std::string& path);

}  // namespace nctd::milp
