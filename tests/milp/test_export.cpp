// MPS / LP export: the written model, re-read by CBC, has the same optimum.
#include <gtest/gtest.h>

#include <CbcModel.hpp>
#include <OsiClpSolverInterface.hpp>
#include <filesystem>

#include "core/errors.h"
#include "io/build_instance.h"
#include "milp/milp.h"
#include "milp_fixtures.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::milp;  // the layer under test

namespace fs = std::filesystem;

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("nctd_milp_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Solves a model file with plain CBC, as a user of the file would.
double solve_file(const fs::path& file, bool lp_format) {
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  const int errors = lp_format ? solver.readLp(file.c_str()) : solver.readMps(file.c_str(), "");
  EXPECT_EQ(errors, 0) << file;
  CbcModel model(solver);
  model.setLogLevel(0);
  model.setDblParam(CbcModel::CbcCutoffIncrement, 1e-9);
  model.setAllowableGap(1e-9);
  model.branchAndBound();
  EXPECT_TRUE(model.isProvenOptimal()) << file;
  return model.getObjValue();
}

void expect_round_trip(const Instance& inst, const std::string& tag) {
  const fs::path dir = temp_dir();
  MilpOptions o = testing::exact_options();
  o.export_mps = (dir / (tag + ".mps")).string();
  o.export_lp = (dir / (tag + ".lp")).string();
  const MilpResult r = testing::solve_milp_within(inst, o);
  ASSERT_EQ(r.status, Status::Optimal);
  ASSERT_TRUE(fs::exists(o.export_mps) && fs::exists(o.export_lp));
  EXPECT_NEAR(solve_file(o.export_mps, false), r.objective, 1e-6) << tag << " (MPS)";
  EXPECT_NEAR(solve_file(o.export_lp, true), r.objective, 1e-6) << tag << " (LP)";
  // export_milp writes the same model without solving.
  const fs::path again = dir / (tag + "_again.mps");
  export_milp(inst, o, again.string(), "");
  EXPECT_EQ(testing::read_file(again.string()), testing::read_file(o.export_mps));
  fs::remove_all(dir);
}

TEST(MilpExport, WorkedExampleRoundTrip) { expect_round_trip(testing::worked_example(), "worked"); }

TEST(MilpExport, RandomInstancesRoundTrip) {
  for (uint64_t seed = 400; seed < 406; ++seed) {
    testing::RandomInstanceOptions ro;
    ro.users = 5;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, ro));
    MilpOptions o = testing::exact_options();
    if (testing::solve_milp_within(inst, o).status != Status::Optimal) continue;
    expect_round_trip(inst, "random" + std::to_string(seed));
  }
}

TEST(MilpExport, NamesTheVariablesLikeThePaper) {
  const fs::path dir = temp_dir();
  const std::string lp = (dir / "names.lp").string();
  export_milp(testing::worked_example(), testing::exact_options(), "", lp);
  const std::string text = testing::read_file(lp);
  for (const char* name : {"x_k0_0_1", "t_1", "t0_k2", "sp_2_k0", "sm_3_k1", "z", "maxot_k0", "time_1_2"})
    EXPECT_NE(text.find(name), std::string::npos) << name;
  fs::remove_all(dir);
}

TEST(MilpExport, UnwritablePathThrows) {
  EXPECT_THROW(export_milp(testing::worked_example(), {}, "/nonexistent-dir/x.mps", ""), InputError);
}

}  // namespace
}  // namespace nctd
