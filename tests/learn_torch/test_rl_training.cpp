// nctd train --algo am|pomo|amdkd (learn/torch/rl_training.h) and the RL
// methods (learn/torch/rl_inference.h) on tiny generated days: the run's
// files, the warm-up then rollout baseline, a resumed run continuing exactly
// the uninterrupted curve and weights (all three algorithms), refusals by
// name, and the methods through the engine's one solve().
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdio>

#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "learn/model_method.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/inference.h"
#include "learn/torch/reinforce.h"
#include "learn/torch/rl_inference.h"
#include "learn/torch/rl_training.h"
#include "training_fixtures.h"

namespace nctd {
namespace {

using testing::TempDir;

learn::RlTrainRequest tiny(const std::string& algo, const std::string& dir) {
  learn::RlTrainRequest r;
  r.algo = algo;
  r.family = "uniform";
  r.users = 6;
  r.directory = dir;
  testing::make_tiny(r);
  r.steps_per_epoch = 3;
  r.batch = algo == "pomo" ? 2 : 4;
  r.eval_days = 6;
  r.valid_days = 4;
  return r;
}

void expect_refused(const learn::RlTrainRequest& r, const std::string& words) {
  testing::expect_refused(&learn::train_rl, r, words);
}

// Two tiny AM teachers (uniform, clustered) shared by the AMDKD tests.
class RlTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("rl-teachers");
    for (const char* family : {"uniform", "clustered"}) {
      learn::RlTrainRequest r = tiny("am", *dir_ / family);
      r.family = family;
      r.epochs = 2;
      learn::train_rl(r);
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static learn::RlTrainRequest student(const std::string& dir) {
    learn::RlTrainRequest r = tiny("amdkd", dir);
    r.d_h = 8;
    r.teachers = {*dir_ / "uniform/best.pt", *dir_ / "clustered/best.pt"};
    return r;
  }
  static TempDir* dir_;
};
TempDir* RlTraining::dir_ = nullptr;

TEST_F(RlTraining, AmWarmsUpThenTestsItsRolloutBaselineEachEpoch) {
  TempDir run("rl-am-files");
  const learn::RlTrainSummary s = learn::train_rl(tiny("am", run / "r"));
  ASSERT_EQ(s.history.size(), 3u);
  testing::expect_run_files(run / "r", {"last.pt", "best.pt", "baseline.pt", "curve.csv", "config.json"}, 3);
  EXPECT_EQ(s.history[0].t_test_p, 1);  // the warm-up epoch has no rollout baseline to test
  for (size_t e = 1; e < 3; ++e) {
    EXPECT_GE(s.history[e].t_test_p, 0);
    EXPECT_LE(s.history[e].t_test_p, 1);
  }
  EXPECT_EQ(s.history.back().steps, 9);
  const learn::LoadedModel m = learn::load_model(run / "r/best.pt");
  EXPECT_EQ(m.meta["algo"], "am");
  EXPECT_EQ(m.meta["settings"]["family"], "uniform");
  EXPECT_EQ(m.policy->config().inc_width, 6);
}

TEST_F(RlTraining, AResumedRunContinuesExactlyForEachAlgorithm) {
  for (const char* algo : {"am", "pomo", "amdkd"}) {
    SCOPED_TRACE(algo);
    TempDir run(std::string("rl-resume-") + algo);
    auto request = [&](const std::string& dir) {
      return std::string(algo) == "amdkd" ? student(dir) : tiny(algo, dir);
    };
    const bool keeps_baseline = std::string(algo) != "pomo";
    testing::expect_resumed_run_continues_exactly(
        &learn::train_rl, request, run,
        keeps_baseline ? std::vector<std::string>{"last.pt", "baseline.pt"} : std::vector<std::string>{"last.pt"});
  }
}

TEST_F(RlTraining, AmdkdDrawsItsTeachersAndRecordsTheMix) {
  TempDir run("rl-amdkd");
  const learn::RlTrainSummary s = learn::train_rl(student(run / "s"));
  ASSERT_EQ(s.history.size(), 3u);
  for (const learn::RlEpochFigures& f : s.history) {
    // "uniform:a clustered:b" with a + b = the epoch's steps
    int a = -1, b = -1;
    ASSERT_EQ(std::sscanf(f.teacher_mix.c_str(), "uniform:%d clustered:%d", &a, &b), 2) << f.teacher_mix;
    EXPECT_EQ(a + b, 3);
  }
  EXPECT_EQ(learn::load_model(run / "s/best.pt").policy->config().d_h, 8);
}

TEST_F(RlTraining, RefusesBadRequestsByName) {
  TempDir run("rl-refusals");
  learn::RlTrainRequest r = tiny("am", run / "r");
  r.algo = "ppo";
  expect_refused(r, "--algo");
  r = tiny("am", run / "r");
  r.family = "gunma";
  expect_refused(r, "unknown family");
  r = tiny("am", run / "r");
  r.teachers = {*dir_ / "uniform/best.pt"};
  expect_refused(r, "only amdkd");
  r = tiny("amdkd", run / "r");
  expect_refused(r, "teacher");
  r = student(run / "r");
  r.teachers = {*dir_ / "uniform/best.pt", *dir_ / "uniform/last.pt"};
  expect_refused(r, "one per family");
  r = tiny("am", run / "r");
  r.eval_days = 1;
  expect_refused(r, "--eval-days");
  // A POMO run is no teacher.
  learn::RlTrainRequest p = tiny("pomo", run / "pomo");
  p.epochs = 1;
  learn::train_rl(p);
  r = student(run / "r2");
  r.teachers = {run / "pomo/best.pt"};
  expect_refused(r, "not a teacher");
  // A run with other settings is refused by the setting's name.
  testing::expect_other_settings_refused(
      &learn::train_rl, tiny("am", run / "a"), [](learn::RlTrainRequest& q) { q.vehicle_penalty = 5; },
      "vehicle_penalty");
}

Instance day_of(gen::Family family, int users, uint64_t seed) {
  gen::GenerateOptions g;
  g.family = family;
  g.users = users;
  g.seed = seed;
  return io::build_instance(gen::generate(g));
}

TEST_F(RlTraining, DecodingCountsAndTheBestIsTheEvaluatorsBest) {
  learn::LoadedModel m = learn::load_model(*dir_ / "uniform/best.pt");
  m.policy->eval();
  const Instance day = day_of(gen::Family::Uniform, 6, 31);
  const Objective objective(Objective::weights_of(day.params()));
  learn::RlDecodeOptions o;
  o.algo = "pomo";
  o.repair = true;
  const learn::RlDecodeResult pomo = learn::rl_decode(m.policy, day, objective, o);
  EXPECT_EQ(pomo.decodings, static_cast<int>(learn::possible_starts(day).size()) * 8);
  // The chosen plan is the best of the candidates, by the evaluator.
  const std::vector<Solution> all = learn::multi_start_greedy(m.policy, day, 8);
  ASSERT_EQ(static_cast<int>(all.size()), pomo.decodings);
  ASSERT_TRUE(pomo.plan);  // 48 repaired candidates on a six-user day
  EXPECT_TRUE(evaluate(day, *pomo.plan, objective).feasible);
  EXPECT_EQ(pomo.plan->routes, pomo.best_plan.routes);
  o.augmentations = 1;
  const learn::RlDecodeResult one = learn::rl_decode(m.policy, day, objective, o);
  ASSERT_TRUE(one.plan);
  EXPECT_LE(pomo.best.objective, one.best.objective + 1e-9);  // more candidates: never worse
  o.algo = "am";
  o.samples = 5;
  EXPECT_EQ(learn::rl_decode(m.policy, day, objective, o).decodings, 5);
  o.samples = 0;
  EXPECT_EQ(learn::rl_decode(m.policy, day, objective, o).decodings, 1);
}

// am, pomo and amdkd in the engine's registry, once a process.
void register_rl_methods() {
  static bool registered = false;
  if (!registered)
    for (const char* algo : {"am", "pomo", "amdkd"})
      engine::register_method(learn::rl_method(algo, &learn::run_rl_model));
  registered = true;
}

TEST_F(RlTraining, MethodsRunThroughSolveAndPomoRefusesSamples) {
  register_rl_methods();
  const Instance day = day_of(gen::Family::Uniform, 6, 77);
  for (const char* algo : {"am", "pomo", "amdkd"}) {
    SCOPED_TRACE(algo);
    engine::SolveRequest req;
    req.method = algo;
    req.options.set("model", *dir_ / "uniform");  // a run directory: its best.pt
    req.options.set("repair", true);
    if (std::string(algo) != "pomo") {
      req.options.set("samples", int64_t{16});
      req.options.set("runs", int64_t{2});
    }
    const engine::SolveReport r = engine::solve(day, req);
    ASSERT_TRUE(r.solution);
    EXPECT_TRUE(evaluate(day, *r.solution).feasible);
    EXPECT_EQ(r.solution->method, algo);
  }
  engine::SolveRequest bad;
  bad.method = "pomo";
  bad.options.set("model", *dir_ / "uniform");
  bad.options.set("samples", int64_t{4});
  EXPECT_THROW(engine::solve(day, bad), InputError);
  engine::SolveRequest none;
  none.method = "am";
  EXPECT_THROW(engine::solve(day, none), InputError);
}

}  // namespace
}  // namespace nctd

namespace nctd {
namespace {

// The shipped RL baselines (models/*-maebashi-sim-20, READMEs there): each loads, says how it was trained,
// and plans the bundled N = 20 day feasibly the way docs/results/search.md measures it (AM: 64 samples + Algorithm
// 3; POMO: every start x 8 augmentations + Algorithm 3; AMDKD: as AM), the plan accepted by the evaluator.
TEST(ShippedRlModels, PlanTheBundledExampleFeasibly) {
  register_rl_methods();
  const Instance day = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  for (const char* algo : {"am", "pomo", "amdkd"}) {
    SCOPED_TRACE(algo);
    const std::string dir = std::string(NCTD_SOURCE_DIR) + "/models/" + algo + "-maebashi-sim-20";
    learn::LoadedModel m = learn::load_model(learn::model_file(dir));
    EXPECT_EQ(m.meta["algo"], algo);
    EXPECT_EQ(m.meta["trained_users"], nlohmann::json::array({20}));
    EXPECT_EQ(m.meta["settings"]["family"], "maebashi-sim");
    engine::SolveRequest req;
    req.method = algo;
    req.options.set("model", dir);
    req.options.set("repair", true);
    if (std::string(algo) != "pomo") req.options.set("samples", int64_t{64});
    const engine::SolveReport r = engine::solve(day, req);
    ASSERT_TRUE(r.solution) << "no feasible plan";
    EXPECT_TRUE(evaluate(day, *r.solution).feasible);
  }
}

}  // namespace
}  // namespace nctd
