// nctd import-solution's library half (milp/solution_file.h): the MILP nctd exported, solved by the cbc program
// as a user would, read back as a plan that the evaluator scores equal to CBC's objective.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "milp/milp.h"
#include "milp/solution_file.h"
#include "milp_fixtures.h"
#include "support/temp_dir.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

namespace fs = std::filesystem;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The cbc program (Debian coinor-cbc, scripts/install-deps.sh) on an MPS file: its solution file.
std::string solve_with_cbc_program(const std::string& mps, const std::string& sol) {
  const std::string cmd = "cbc " + mps + " solve solu " + sol + " > " + sol + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << ": is coinor-cbc installed? (scripts/install-deps.sh)";
  return testing::read_file(sol);
}

// The first line of a CBC solution file: "Optimal - objective value 31.93333333".
double cbc_objective(const std::string& text) {
  const size_t at = text.find("objective value");
  return std::stod(text.substr(at + 15));
}

void expect_scored_as_cbc(const Instance& inst, const std::string& tag, const testing::TempDir& dir) {
  const std::string mps = (dir / tag + ".mps"), sol = (dir / tag + ".sol");
  export_milp(inst, testing::exact_options(), mps, "");
  const std::string text = solve_with_cbc_program(mps, sol);
  ASSERT_EQ(text.rfind("Optimal", 0), 0u) << tag << ":\n" << text.substr(0, 200);
  const ImportedSolution imported = import_solver_solution(inst, Objective::of(inst), mps, sol);
  EXPECT_EQ(imported.file.solver, "CBC");
  EXPECT_EQ(imported.file.status, "Optimal");
  ASSERT_TRUE(imported.file.objective);
  EXPECT_NEAR(*imported.file.objective, cbc_objective(text), 1e-12);
  const Evaluation ev = evaluate(inst, imported.plan, Objective::of(inst));
  EXPECT_TRUE(ev.feasible) << tag;
  // CBC prints 8 decimals.
  EXPECT_NEAR(ev.objective, cbc_objective(text), 1e-6) << tag;
  // And nctd's own MILP agrees on the optimum.
  const MilpResult own = testing::solve_milp_within(inst, testing::exact_options());
  ASSERT_EQ(own.status, Status::Optimal);
  EXPECT_NEAR(ev.objective, own.objective, 1e-6) << tag;
}

TEST(ImportSolution, TheWorkedExampleSolvedByTheCbcProgramScoresAsCbcSays) {
  testing::TempDir dir("solfile");
  expect_scored_as_cbc(testing::worked_example(), "worked", dir);
  const ImportedSolution imported = import_solver_solution(
      testing::worked_example(), Objective::of(testing::worked_example()), (dir / "worked.mps"), (dir / "worked.sol"));
  EXPECT_NEAR(evaluate(testing::worked_example(), imported.plan).objective, 31.933333, 1e-5);  // SPEC §3's optimum
  EXPECT_EQ(imported.plan.method, "milp-import");
}

TEST(ImportSolution, RandomDaysSolvedByTheCbcProgramScoreAsCbcSays) {
  testing::TempDir dir("solfile");
  int solved = 0;
  for (uint64_t seed = 410; seed < 418; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 5;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    if (testing::solve_milp_within(inst, testing::exact_options()).status != Status::Optimal) continue;
    expect_scored_as_cbc(inst, "random" + std::to_string(seed), dir);
    ++solved;
  }
  EXPECT_GE(solved, 4);
}

// The same values in the other solvers' layouts give the same plan.
TEST(ImportSolution, HighsGurobiAndScipFilesGiveTheSamePlan) {
  testing::TempDir dir("solfile");
  const Instance inst = testing::worked_example();
  const std::string mps = (dir / "w.mps"), sol = (dir / "w.sol");
  export_milp(inst, testing::exact_options(), mps, "");
  solve_with_cbc_program(mps, sol);
  const ImportedSolution cbc = import_solver_solution(inst, Objective::of(inst), mps, sol);
  const Model model(inst, ModelOptions{});
  std::ostringstream highs, gurobi, scip;
  for (std::ostringstream* o : {&highs, &gurobi, &scip}) *o << std::setprecision(17);
  highs << "Model status\nOptimal\n\n# Primal solution values\nFeasible\nObjective " << *cbc.file.objective
        << "\n# Columns " << model.lp().num_cols() << "\n";
  gurobi << "# Solution for model nctd\n# Objective value = " << *cbc.file.objective << "\n";
  scip << "solution status: optimal solution found\nobjective value:                    " << *cbc.file.objective
       << "\n";
  std::map<std::string, double> cbc_values;
  for (const SolverSolution::Value& v : cbc.file.values) cbc_values[v.name] = v.value;
  for (const std::string& name : model.lp().col_names) {
    const double v = cbc_values.count(name) ? cbc_values[name] : 0.0;
    highs << name << " " << v << "\n";
    gurobi << name << " " << v << "\n";
    if (v != 0) scip << name << "   " << v << " \t(obj:0)\n";
  }
  highs << "# Rows 0\n";
  for (const auto& [solver, text] : {std::pair{"HiGHS", highs.str()}, {"Gurobi", gurobi.str()}, {"SCIP", scip.str()}}) {
    write(sol, text);
    const ImportedSolution other = import_solver_solution(inst, Objective::of(inst), mps, sol);
    EXPECT_EQ(other.file.solver, solver);
    EXPECT_EQ(other.plan.routes, cbc.plan.routes) << solver;
    ASSERT_TRUE(other.file.objective) << solver;
    EXPECT_NEAR(*other.file.objective, *cbc.file.objective, 1e-9) << solver;
  }
}

std::string error_of(const Instance& inst, const Objective& objective, const std::string& mps, const std::string& sol) {
  try {
    import_solver_solution(inst, objective, mps, sol);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void expect_error(const std::string& what, const std::string& part) {
  EXPECT_NE(what.find(part), std::string::npos) << what;
}

TEST(ImportSolution, RefusesAnotherDaysModelOtherWeightsAndBrokenFiles) {
  testing::TempDir dir("solfile");
  const Instance inst = testing::worked_example();
  const Objective objective = Objective::of(inst);
  const std::string mps = (dir / "w.mps"), sol = (dir / "w.sol");
  export_milp(inst, testing::exact_options(), mps, "");
  const std::string good = solve_with_cbc_program(mps, sol);

  // Another day's model: other columns.
  testing::RandomInstanceOptions ro;
  ro.users = 4;
  const Instance other = io::build_instance(testing::random_instance_spec(3, ro));
  expect_error(error_of(other, Objective::of(other), mps, sol), "exported from another day");
  // Another version of the day: a window moved changes a time column's bounds.
  InstanceSpec moved = testing::worked_example_spec();
  moved.users[2].pickup = 486;
  const Instance moved_day = io::build_instance(moved);
  expect_error(error_of(moved_day, Objective::of(moved_day), mps, sol), "the bounds of t_3 are");
  // Other weights: the coefficient that differs is named, and so is --weights.
  Weights w = Objective::weights_of(inst.params());
  w.stay = 0.25;
  expect_error(error_of(inst, Objective(w), mps, sol), "--weights");
  // A fractional binary, a column the model lacks, a status without a solution, garbage.
  const size_t at = good.find("x_k");
  const size_t end = good.find('\n', at);
  std::string fractional = good.substr(0, at) + good.substr(at, good.find(' ', at) - at) + " 0.5 0" + good.substr(end);
  write(sol, fractional);
  expect_error(error_of(inst, objective, mps, sol), "not 0 or 1");
  write(sol, good + "     999 y_unknown 1 0\n");
  expect_error(error_of(inst, objective, mps, sol), "y_unknown is not in the MPS");
  write(sol, "Infeasible - objective value 0.00000000\n");
  expect_error(error_of(inst, objective, mps, sol), "CBC found no solution");
  // What cbc 2.10 writes when its time ran out before any integer solution: the LP relaxation's values.
  write(sol, "Stopped on time (no integer solution - continuous used) - objective value -78.79939045\n" +
                 good.substr(good.find('\n') + 1));
  expect_error(error_of(inst, objective, mps, sol), "CBC found no solution (\"Stopped on time (no integer solution");
  // A binary at 7: integral, but outside its bounds; the line is named.
  const size_t line2 = good.find('\n') + 1;
  std::string seven = good;
  const size_t value_at = seven.find(" 1 ", seven.find("x_k", line2));
  seven.replace(value_at, 3, " 7 ");
  write(sol, seven);
  expect_error(error_of(inst, objective, mps, sol), "w.sol:2: ");
  expect_error(error_of(inst, objective, mps, sol), "is 7, outside its bounds [0, 1]");
  write(sol, "Model status\nOptimal\n\n# Primal solution values\nInfeasible\nObjective 3\n# Columns 0\n");
  expect_error(error_of(inst, objective, mps, sol), "HiGHS's primal solution is infeasible");
  write(sol, "solution status: time limit reached\nno solution available\n");
  expect_error(error_of(inst, objective, mps, sol), "SCIP found no solution (\"time limit reached\")");
  write(sol, "Model status\nInfeasible\n\n# Primal solution values\nNone\n");
  expect_error(error_of(inst, objective, mps, sol), "HiGHS found no solution");
  write(sol, "hello\n");
  expect_error(error_of(inst, objective, mps, sol), "not a CBC, HiGHS, Gurobi or SCIP solution file");
  write(sol, good + good.substr(good.find('\n') + 1));  // every column twice
  expect_error(error_of(inst, objective, mps, sol), "appears twice");
  // Every arc 0: no routes cover the users.
  write(sol, "Optimal - objective value 0\n");
  expect_error(error_of(inst, objective, mps, sol), "do not form a plan");
  write((dir / "bad.mps"), "NAME x\nROWS\n garbage\n");
  expect_error(error_of(inst, objective, (dir / "bad.mps"), sol), "not a readable MPS file");
  expect_error(error_of(inst, objective, (dir / "missing.mps"), sol), "missing.mps");
}

}  // namespace
}  // namespace nctd
