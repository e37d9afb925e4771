#pragma once
// Another solver's answer to the MILP nctd exported (`solve --method milp
// --export model.mps`), back to a plan (`nctd import-solution`, issue 16,
// docs/VRPTW.md "Exchange"). The solution file may come from
//   CBC     `cbc model.mps solve solu FILE`: a status line ("Optimal -
//           objective value 31.93"), then "index name value reduced-cost"
//           rows of the nonzero columns;
//   HiGHS   `highs --solution_file FILE` (write_solution_file): "Model
//           status", "# Primal solution values", "Objective v",
//           "# Columns n" and n "name value" rows;
//   Gurobi  `ResultFile=FILE.sol`: "# Objective value = v" and "name value"
//           rows;
//   SCIP    `write solution FILE`: "solution status: ...", "objective
//           value: v", and "name value (obj:c)" rows.
// Columns a file leaves out are 0 (CBC and SCIP write only the nonzero ones). CBC's layout is tested against
// the cbc program (Debian coinor-cbc); the others follow their solvers' documented layouts (no HiGHS, Gurobi
// or SCIP program is in Debian 12).
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/objective.h"
#include "core/solution.h"
#include "milp/model.h"

namespace nctd::milp {

struct SolverSolution {
  std::string solver;  // "CBC", "HiGHS", "Gurobi", "SCIP"
  std::string status;  // as the file says it ("Optimal", "Stopped on time", ...); empty when it says none
  std::optional<double> objective;
  struct Value {
    std::string name;
    double value = 0;
    int line = 0;  // in the file, 1-based
  };
  std::vector<Value> values;  // in file order
};

// InputError naming the file (and line) when it is none of these layouts,
// says the solver found no solution (CBC "Infeasible" or "no integer solution", HiGHS "None" or an infeasible
// primal solution, SCIP "no solution available"), or repeats a column.
SolverSolution read_solver_solution(const std::string& path);
SolverSolution parse_solver_solution(const std::string& text, const std::string& where);

struct ImportedSolution {
  Solution plan;  // routes read from x, method "milp-import"; the evaluator scores it
  SolverSolution file;
};

// The plan in `solution` of the MILP in `mps_path`, checked to be this day's
// MILP under `objective`: the same columns in the same order, the same
// objective coefficients and the same column bounds (else InputError naming
// the first difference: a file of another day, or other weights). Rows are
// not compared (big-M and --strengthen change them). A value for a column the
// model does not have, a value outside its column's bounds, a binary that is
// not 0 or 1, or arcs that do not form routes from the facility covering
// every user once are InputErrors naming the file and line.
ImportedSolution import_solver_solution(const Instance& inst, const Objective& objective, const std::string& mps_path,
                                        const std::string& solution_path);

}  // namespace nctd::milp
