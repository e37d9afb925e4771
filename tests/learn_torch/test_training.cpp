// nctd train's work (learn/torch/training.h) and the model method
// (learn/torch/inference.h) on tiny label sets: the run's files, a resumed
// run continuing exactly the curve and the weights of an uninterrupted one,
// a run with other settings refused by name, and Algorithm 1 through the
// engine's one solve() giving plans the evaluator accepts.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "learn/labelling.h"
#include "learn/model_method.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/inference.h"
#include "learn/torch/model_checksum.h"
#include "learn/torch/training.h"
#include "training_fixtures.h"

namespace nctd {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

// A tiny finished label set: uniform days of `users` users, search labels at a fixed budget.
std::string make_labels(const TempDir& dir, const std::string& name, int users, int count, uint64_t first_seed) {
  learn::LabellingRequest req;
  req.source.kind = learn::LabelSource::Kind::Generated;
  req.source.family = "uniform";
  req.source.users = users;
  req.source.count = count;
  req.source.first_seed = first_seed;
  req.source.side_km = 12;
  req.options.set("max-iterations", int64_t{200});
  req.output = dir / name;
  learn::run_labelling(req);
  return req.output;
}

learn::TrainRequest tiny_request(const std::string& labels, const std::string& valid, const std::string& dir) {
  learn::TrainRequest r;
  r.label_sets = {labels};
  r.valid_sets = {valid};
  r.directory = dir;
  testing::make_tiny(r);
  r.batch = 3;
  return r;
}

class Training : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("training-labels");
    train_ = make_labels(*dir_, "train.jsonl", 6, 7, 11);
    valid_ = make_labels(*dir_, "valid.jsonl", 6, 3, 901);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
  static std::string train_, valid_;
};
TempDir* Training::dir_ = nullptr;
std::string Training::train_, Training::valid_;

TEST_F(Training, WritesTheRunsFilesWithOneCurveRowPerEpoch) {
  TempDir run("training-files");
  const learn::TrainSummary s = learn::train(tiny_request(train_, valid_, run / "r"));
  ASSERT_EQ(s.history.size(), 3u);
  EXPECT_FALSE(s.interrupted);
  EXPECT_EQ(s.device, "cpu");
  EXPECT_GE(s.best_epoch, 1);
  EXPECT_EQ(s.history.back().steps, 3 * 3);  // 7 days in batches of 3: 3 batches an epoch
  // The validation loss is the mean cross-entropy over every step of every validation day: a positive number
  // of the training loss's scale (it once stayed 0: its step count was never summed).
  for (const learn::EpochFigures& f : s.history) {
    EXPECT_GT(f.valid_loss, 0.01) << "epoch " << f.epoch;
    EXPECT_LT(f.valid_loss, 3 * f.train_loss + 1) << "epoch " << f.epoch;
  }
  testing::expect_run_files(run / "r", {"last.pt", "best.pt", "curve.csv", "config.json"}, 3);
  // best.pt is a model the method can load, with the training sizes recorded.
  const learn::LoadedModel m = learn::load_model(run / "r/best.pt");
  EXPECT_EQ(m.policy->config().d_h, 16);
  EXPECT_EQ(m.policy->config().inc_width, 6);
  EXPECT_EQ(m.meta["trained_users"], nlohmann::json::array({6}));
}

TEST_F(Training, AResumedRunContinuesExactlyTheUninterruptedCurve) {
  TempDir run("training-resume");
  testing::expect_resumed_run_continues_exactly(
      &learn::train, [&](const std::string& dir) { return tiny_request(train_, valid_, dir); }, run,
      {"last.pt", "best.pt"});
}

// Issue 31, item 21: last.pt resumes a run with Adam's state, which the weights' checksum does not cover. Its
// CRC-32 (meta.optimizer_crc32) refuses bytes flipped inside Adam's moments, naming the file, also when train
// resumes; a checkpoint from before has none, resumes unchecked, and `nctd model-checksum` gives it both.
TEST_F(Training, DamagedOptimiserStateInLastPtIsRefusedAndAnOldCheckpointGetsItsChecksums) {
  TempDir run("training-optimizer-crc");
  learn::TrainRequest r = tiny_request(train_, valid_, run / "r");
  r.epochs = 1;
  learn::train(r);
  const std::string last = run / "r/last.pt";
  learn::LoadedModel m = learn::load_model(last);
  ASSERT_TRUE(m.meta.contains("optimizer_crc32"));
  torch::optim::Adam adam(m.policy->parameters());
  learn::load_optimizer(last, adam);
  // The largest first moment's bytes, found in the (uncompressed) archive by its first 64 bytes, xor 0x5A.
  torch::Tensor largest;
  for (const auto& [key, state] : adam.state()) {
    const torch::Tensor t = static_cast<const torch::optim::AdamParamState&>(*state).exp_avg().contiguous();
    if (!largest.defined() || t.nbytes() > largest.nbytes()) largest = t;
  }
  ASSERT_TRUE(largest.defined());
  ASSERT_GE(largest.nbytes(), 64u);
  std::string bytes = testing::read_file(last);
  const size_t at = bytes.find(std::string(static_cast<const char*>(largest.data_ptr()), 64));
  ASSERT_NE(at, std::string::npos);
  for (size_t i = at; i < at + std::min<size_t>(4096, largest.nbytes()); ++i)
    bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  std::ofstream(last, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_NO_THROW(learn::load_model(last));  // the weights are intact
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      if (attempt == 0) {
        torch::optim::Adam other(m.policy->parameters());
        learn::load_optimizer(last, other);
      } else {
        r.epochs = 2;  // resuming the run reads the same state
        learn::train(r);
      }
      FAIL() << "damaged optimiser state accepted (" << attempt << ")";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(last), std::string::npos) << what;
      EXPECT_NE(what.find("optimiser state"), std::string::npos) << what;
      EXPECT_NE(what.find("checksum"), std::string::npos) << what;
    }
  }
  // A checkpoint as save_model wrote it before the checksums: no CRC in its meta.
  const std::string old = run / "old.pt";
  {
    nlohmann::json meta = m.meta;
    meta.erase(learn::kWeightsChecksumKey);
    meta.erase("optimizer_crc32");
    torch::serialize::OutputArchive archive, weights, state;
    archive.write("format", c10::IValue(std::string(learn::kModelFormat)));
    archive.write("meta", c10::IValue(meta.dump()));
    m.policy->save(weights);
    archive.write("policy", weights);
    adam.save(state);
    archive.write("optimizer", state);
    archive.save_to(old);
  }
  torch::optim::Adam unchecked(m.policy->parameters());
  EXPECT_NO_THROW(learn::load_optimizer(old, unchecked));
  const std::string said = learn::add_model_checksum(old);
  EXPECT_NE(said.find("checksum added"), std::string::npos) << said;
  EXPECT_NE(said.find("optimiser state"), std::string::npos) << said;
  const learn::LoadedModel sealed = learn::load_model(old);
  EXPECT_TRUE(sealed.meta.contains(learn::kWeightsChecksumKey));
  EXPECT_TRUE(sealed.meta.contains("optimizer_crc32"));
  testing::expect_same_weights(old, last);
  torch::optim::Adam resealed(sealed.policy->parameters());
  learn::load_optimizer(old, resealed);
  EXPECT_NE(learn::add_model_checksum(old).find("checksum verified"), std::string::npos);
}

TEST_F(Training, ARunWithOtherSettingsIsRefusedByName) {
  TempDir run("training-settings");
  testing::expect_other_settings_refused(
      &learn::train, tiny_request(train_, valid_, run / "r"), [](learn::TrainRequest& r) { r.learning_rate = 5e-4; },
      "learning_rate");
}

TEST_F(Training, ForceStartsAfreshAndLeavesNothingOfTheOldRun) {
  TempDir run("training-force");
  learn::TrainRequest r = tiny_request(train_, valid_, run / "r");
  learn::train(r);  // 3 epochs: best.pt, curve with 3 rows
  r.force = true;
  r.d_h = 8;
  r.heads = 2;
  r.stop_after_steps = 1;  // stopped in epoch 1: no epoch finished, so no best.pt of its own
  const learn::TrainSummary s = learn::train(r);
  EXPECT_TRUE(s.interrupted);
  EXPECT_FALSE(fs::exists(run / "r/best.pt"));  // the old run's best would have been mistaken for this one's
  EXPECT_TRUE(fs::exists(run / "r/last.pt"));
  EXPECT_EQ(learn::load_model(run / "r/last.pt").policy->config().d_h, 8);
}

TEST_F(Training, ResumesWhateverPathNamesTheSameLabels) {
  TempDir run("training-paths");
  learn::TrainRequest r = tiny_request(train_, valid_, run / "r");
  r.stop_after_steps = 2;
  learn::train(r);
  fs::copy_file(train_, run / "same-labels.jsonl");
  r.label_sets = {run / "same-labels.jsonl"};  // the same bytes under another name
  r.stop_after_steps = -1;
  EXPECT_TRUE(learn::train(r).resumed);
}

TEST_F(Training, RefusesValidationDaysThatAreTrainingDays) {
  TempDir run("training-overlap");
  testing::expect_refused(&learn::train, tiny_request(train_, train_, run / "r"), "also training days");
}

TEST_F(Training, RefusesAFileThatIsNotAModel) {
  TempDir run("training-notamodel");
  std::ofstream(run / "x.pt") << "not a model";
  EXPECT_THROW(learn::load_model(run / "x.pt"), InputError);
  EXPECT_THROW(learn::load_model(run / "missing.pt"), InputError);
}

class ModelMethod : public Training {
 protected:
  static void SetUpTestSuite() {
    Training::SetUpTestSuite();
    run_ = new TempDir("model-method");
    learn::TrainRequest r = tiny_request(train_, valid_, run_->path.string());
    r.epochs = 2;
    learn::train(r);
    static bool registered = false;
    if (!registered) engine::register_method(learn::model_method(&learn::run_model));
    registered = true;
  }
  static void TearDownTestSuite() {
    delete run_;
    Training::TearDownTestSuite();
  }
  static engine::SolveReport solve(const Instance& day, engine::OptionValues options) {
    engine::SolveRequest req;
    req.method = "model";
    options.set("model", run_->path.string());  // the run directory: its best.pt
    req.options = std::move(options);
    return engine::solve(day, req);
  }
  static TempDir* run_;
};
TempDir* ModelMethod::run_ = nullptr;

Instance uniform_day(int users, uint64_t seed) {
  gen::GenerateOptions g;
  g.family = gen::Family::Uniform;
  g.users = users;
  g.seed = seed;
  return io::build_instance(gen::generate(g));
}

TEST_F(ModelMethod, Algorithm1GivesPlansTheEvaluatorAcceptsAndCountsItsIterations) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Instance day = uniform_day(6, 500 + seed);
    const engine::SolveReport r = solve(day, {});
    ASSERT_TRUE(r.solution) << day.name();
    EXPECT_TRUE(evaluate(day, *r.solution).feasible);
    EXPECT_GE(r.iterations, 1);
    EXPECT_LE(r.iterations, learn::kDefaultModelIterations);
    EXPECT_EQ(r.solution->method, "model");
  }
}

TEST_F(ModelMethod, IsDeterministicBySeedAndHonoursTheIterationCap) {
  const Instance day = uniform_day(8, 77);
  engine::OptionValues one;
  one.set("max-iterations", int64_t{1});
  const engine::SolveReport r = solve(day, one);
  EXPECT_EQ(r.iterations, 1);
  engine::OptionValues seeded;
  seeded.set("seed", uint64_t{3});
  const engine::SolveReport a = solve(day, seeded), b = solve(day, seeded);
  ASSERT_EQ(a.solution.has_value(), b.solution.has_value());
  if (a.solution) {
    EXPECT_EQ(a.solution->routes, b.solution->routes);
  }
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST_F(ModelMethod, WarnsWhenTheDayHasAnotherSizeThanTheTraining) {
  const engine::SolveReport r = solve(uniform_day(9, 5), {});
  bool warned = false;
  for (const std::string& n : r.notes)
    warned = warned || (n.find("N = 6") != std::string::npos && n.find("N = 9") != std::string::npos);
  EXPECT_TRUE(warned);
}

TEST_F(ModelMethod, PolishNeverWorsensThePlan) {
  const Instance day = uniform_day(6, 42);
  engine::OptionValues plain, polished;
  plain.set("max-iterations", int64_t{100});
  polished.set("max-iterations", int64_t{100});
  polished.set("polish", 0.2);
  const engine::SolveReport a = solve(day, plain), b = solve(day, polished);
  ASSERT_TRUE(a.solution && b.solution);
  EXPECT_LE(b.evaluation->objective, a.evaluation->objective + 1e-9);
  EXPECT_EQ(b.solution->stats.at("model_objective"), a.evaluation->objective);
}

TEST_F(ModelMethod, NeedsAModel) {
  engine::SolveRequest req;
  req.method = "model";
  EXPECT_THROW(engine::solve(uniform_day(6, 1), req), InputError);
}

TEST(ShippedModel, PlansTheBundledExampleFeasibly) {
  // models/maebashi-sim-20-d128 (README there): it loads, knows its training size, and Algorithm 1 gives a
  // plan the evaluator accepts on the bundled N = 20 day.
  const std::string dir = std::string(NCTD_SOURCE_DIR) + "/models/maebashi-sim-20-d128";
  learn::LoadedModel m = learn::load_model(learn::model_file(dir));
  EXPECT_EQ(m.meta["trained_users"], nlohmann::json::array({20}));
  EXPECT_EQ(m.policy->config().d_h, 128);
  m.policy->eval();
  const Instance day = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  const Objective objective(Objective::weights_of(day.params()));
  StopToken stop;
  const learn::Algorithm1Result r = learn::algorithm1(m.policy, day, objective, 100, 1, stop);
  ASSERT_TRUE(r.plan);
  EXPECT_TRUE(evaluate(day, *r.plan, objective).feasible);
  EXPECT_GE(r.iterations, 1);
}

}  // namespace
}  // namespace nctd
