// Golden runs (docs/ARCHITECTURE.md point 10, after HGS-CVRP's TestExecutable):
// fixed days (committed files, so a generator change cannot move them), a
// fixed seed and iteration budget, through solve() and the method registry,
// and the plan each run produced when it was recorded. A change to the search
// or the objective that alters any plan fails here, and must be explained
// plan by plan (docs/results/search.md, docs/results/hgs.md) before the expected plans are re-recorded
// with tests/data/golden/record.sh.
#include <gtest/gtest.h>

#include <string>

#include "core/evaluator.h"
#include "engine/solve.h"
#include "io/instance_json.h"
#include "io/solution_json.h"

namespace nctd {
namespace {

using namespace nctd::engine;  // the engine layer: solve(), the registry, options

const std::string kDir = std::string(NCTD_TEST_DATA) + "/golden/";

struct Golden {
  const char* day;
  const char* method;  // "search", "hgs" or "insertion"
  uint64_t seed;
};

class GoldenRun : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenRun, ReproducesRecordedPlan) {
  const Golden g = GetParam();
  const bool search = std::string(g.method) != "insertion";  // a seeded search with an iteration budget
  const Instance inst = io::load_instance(kDir + g.day + ".json");
  const std::string plan_file =
      kDir + g.day + "." + g.method + (search ? "-seed" + std::to_string(g.seed) : "") + ".plan.json";
  const Solution expected = io::load_solution(plan_file, inst);
  SolveRequest request;
  request.method = g.method;
  if (search) {
    request.options.set("seed", uint64_t{g.seed});
    request.options.set("max-iterations", int64_t{400});  // no time limit: the budget decides
  }
  const SolveReport report = solve(inst, request);
  ASSERT_TRUE(report.solution);
  if (search) {
    EXPECT_EQ(report.iterations, 400);
  }
  const Evaluation ev_expected = evaluate(inst, expected);
  EXPECT_TRUE(report.evaluation->feasible);
  EXPECT_NEAR(report.evaluation->objective, ev_expected.objective, 1e-9) << plan_file;
  // The recorded plan carries the evaluator's pickup times (read as given, they score as computed).
  ASSERT_EQ(report.solution->routes.size(), expected.routes.size()) << plan_file;
  for (size_t r = 0; r < expected.routes.size(); ++r) {
    EXPECT_EQ(report.solution->routes[r].vehicle, expected.routes[r].vehicle) << plan_file;
    EXPECT_EQ(report.solution->routes[r].users, expected.routes[r].users) << plan_file;
    EXPECT_EQ(report.evaluation->routes[r].schedule.pickups, expected.routes[r].pickups) << plan_file;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Days, GoldenRun,
    ::testing::Values(Golden{"maebashi-sim-20-0007", "search", 1}, Golden{"maebashi-sim-20-0007", "search", 2},
                      Golden{"maebashi-sim-20-0007", "insertion", 0}, Golden{"sakai-sim-30-0003", "search", 1},
                      Golden{"sakai-sim-30-0003", "search", 2}, Golden{"sakai-sim-30-0003", "insertion", 0},
                      Golden{"uniform-50-0005", "search", 1}, Golden{"uniform-50-0005", "search", 2},
                      Golden{"uniform-50-0005", "insertion", 0}, Golden{"maebashi-sim-20-0007", "hgs", 1},
                      Golden{"maebashi-sim-20-0007", "hgs", 2}, Golden{"sakai-sim-30-0003", "hgs", 1},
                      Golden{"sakai-sim-30-0003", "hgs", 2}, Golden{"uniform-50-0005", "hgs", 1},
                      Golden{"uniform-50-0005", "hgs", 2}),
    [](const auto& info) {
      std::string s = std::string(info.param.day) + "_" + info.param.method + std::to_string(info.param.seed);
      for (char& c : s)
        if (c == '-') c = '_';
      return s;
    });

}  // namespace
}  // namespace nctd
