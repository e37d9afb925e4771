// End-to-end tests of `nctd train` and `nctd solve --method model` through
// the nctd binary, which loads its LibTorch plugin on demand: a tiny run
// writes its files and continues when rerun, the model plans a day, and bad
// input exits 2 naming the option or file; commands that need no torch do not
// load it (they start fast).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "support/cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using CliResult = nctd::testing::CliRun;

CliResult nctd(const std::string& args) { return nctd::testing::run_nctd(args, 120); }

class TrainCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("nctd-train-cli-" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const CliResult l =
        nctd("label --family uniform -n 6 --count 8 --seed 21 --max-iterations 200 -q -o " + path("labels.jsonl"));
    ASSERT_EQ(l.code, 0) << l.out;
    const CliResult g = nctd("generate --family uniform -n 6 --seed 300 -o " + path("day.json"));
    ASSERT_EQ(g.code, 0) << g.out;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string tiny(const std::string& run, int epochs) {
    return "train " + path("labels.jsonl") + " --dir " + path(run) +
           " --d-h 16 --heads 2 --layers 1 --ff-hidden 32 --batch 4 --lr 1e-3 --threads 1 --epochs " +
           std::to_string(epochs);
  }
  static fs::path* dir_;
};
fs::path* TrainCli::dir_ = nullptr;

TEST_F(TrainCli, TrainsContinuesWhenRerunAndTheModelPlansADay) {
  CliResult r = nctd(tiny("run", 2));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("validating on the training days"), std::string::npos) << r.out;  // 8 days, no --valid
  EXPECT_NE(r.out.find("best epoch"), std::string::npos) << r.out;
  for (const char* f : {"last.pt", "best.pt", "curve.csv", "config.json"})
    EXPECT_TRUE(fs::exists(path("run/" + std::string(f)))) << f;
  r = nctd(tiny("run", 3));  // one more epoch
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resuming"), std::string::npos) << r.out;
  const std::string curve = nctd::testing::read_file(path("run/curve.csv"));
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 4) << curve;  // the header and epochs 1..3
  EXPECT_NE(curve.find("\n3,"), std::string::npos) << curve;

  r = nctd("solve " + path("day.json") + " --method model --model " + path("run") + " -o " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("model: feasible"), std::string::npos) << r.out;
  const std::string plan = nctd::testing::read_file(path("plan.json"));
  EXPECT_NE(plan.find("\"method\": \"model\""), std::string::npos) << plan;
  r = nctd("evaluate " + path("day.json") + " " + path("plan.json"));  // the shared evaluator agrees
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(TrainCli, BadInputExitsTwoNamingTheOptionOrFile) {
  CliResult r = nctd("solve " + path("day.json") + " --method model");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--model"), std::string::npos) << r.out;
  r = nctd("solve " + path("day.json") + " --method model --model " + path("missing.pt"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing.pt"), std::string::npos) << r.out;
  r = nctd("solve " + path("day.json") + " --method model --model " + path("labels.jsonl"));  // not a model
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a model file"), std::string::npos) << r.out;
  r = nctd("solve " + path("day.json") + " --method search --polish 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--polish"), std::string::npos) << r.out;
  r = nctd("train " + path("missing.jsonl") + " --dir " + path("bad"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing.jsonl"), std::string::npos) << r.out;
  r = nctd(tiny("bad3", 1) + " --valid " + path("labels.jsonl"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("are also training days"), std::string::npos) << r.out;
  std::FILE* f = std::fopen(path("a-file").c_str(), "w");
  std::fclose(f);
  r = nctd(tiny("a-file", 1));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a directory"), std::string::npos) << r.out;
  r = nctd("solve " + path("day.json") + " --method model --model " + path("run") + " --max-iterations 0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--max-iterations"), std::string::npos) << r.out;
  r = nctd(tiny("bad2", 1) + " --batch 0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--batch"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("bad2/last.pt")));
}

// The RL baselines end to end: train on generated days, rerun continues, the
// methods plan a day the evaluator accepts (with --repair), bad flags exit 2.
TEST_F(TrainCli, RlAlgorithmsTrainAndTheirMethodsPlan) {
  const std::string rl =
      " --family uniform -n 6 --steps 2 --batch 2 --eval-days 4 --valid-days 3 --d-h 16 "
      "--heads 2 --layers 1 --ff-hidden 32 --threads 1 --dir ";
  for (const char* algo : {"am", "pomo"}) {
    SCOPED_TRACE(algo);
    const std::string run = path(std::string("rl-") + algo);
    CliResult r = nctd("train --algo " + std::string(algo) + rl + run + " --epochs 2");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("best epoch"), std::string::npos) << r.out;
    r = nctd("train --algo " + std::string(algo) + rl + run + " --epochs 3");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("resuming"), std::string::npos) << r.out;
    const std::string curve = nctd::testing::read_file(run + "/curve.csv");
    EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 4) << curve;
    r = nctd("solve " + path("day.json") + " --method " + algo + " --model " + run + " --repair -o " +
             path(std::string("plan-") + algo + ".json"));
    ASSERT_EQ(r.code, 0) << r.out;
    r = nctd("evaluate " + path("day.json") + " " + path(std::string("plan-") + algo + ".json"));
    EXPECT_EQ(r.code, 0) << r.out;
  }
  CliResult r = nctd("train --algo am " + path("labels.jsonl") + rl + path("rl-bad"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("reads no label sets"), std::string::npos) << r.out;
  r = nctd(tiny("bad-rl", 1) + " --steps 3");  // supervised with an RL flag
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--steps"), std::string::npos) << r.out;
  r = nctd("train --algo amdkd" + rl + path("rl-bad2"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--teacher"), std::string::npos) << r.out;
  r = nctd("solve " + path("day.json") + " --method pomo --model " + path("rl-pomo") + " --samples 3");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--samples"), std::string::npos) << r.out;
}

// The largest tensor record (".../data/N") of a model file, a zip archive whose records LibTorch stores
// uncompressed (with sizes in data descriptors): {offset, size} of its bytes in the file, from the central
// directory's entries and the local headers they point to.
std::pair<size_t, size_t> largest_tensor_record(const std::string& zip) {
  auto u16 = [&](size_t at) { return size_t(uint8_t(zip[at])) | size_t(uint8_t(zip[at + 1])) << 8; };
  auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
  std::pair<size_t, size_t> best{0, 0};
  for (size_t at = zip.find("PK\x01\x02"); at != std::string::npos && at + 46 <= zip.size();
       at = zip.find("PK\x01\x02", at + 46)) {
    const size_t method = u16(at + 10), size = u32(at + 20), name_length = u16(at + 28), local = u32(at + 42);
    const std::string name = zip.substr(at + 46, name_length);
    if (method != 0 || name.find("/data/") == std::string::npos || size <= best.second) continue;
    if (local + 30 > zip.size() || zip.compare(local, 4, "PK\x03\x04") != 0) continue;
    best = {local + 30 + u16(local + 26) + u16(local + 28), size};
  }
  return best;
}

// Issue 31, item 21: the shipped models were written before model files carried a CRC-32 of their tensors, and
// loaded unchecked. They now carry it (`nctd model-checksum`, which says "verified" for a file that has one), and
// a copy with 4 KB flipped inside its largest tensor is refused by its method, exit 2 naming the file, nothing
// written.
TEST_F(TrainCli, EveryShippedModelCarriesAChecksumAndAFlippedTensorIsRefused) {
  const std::string models = std::string(NCTD_SOURCE_DIR) + "/models/";
  const std::string day = std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json";
  std::string copies;
  for (const char* name :
       {"maebashi-sim-20-d128", "am-maebashi-sim-20", "pomo-maebashi-sim-20", "amdkd-maebashi-sim-20"}) {
    fs::copy_file(models + name + "/best.pt", path(std::string(name) + ".pt"), fs::copy_options::overwrite_existing);
    copies += " " + path(std::string(name) + ".pt");
  }
  CliResult r = nctd("model-checksum" + copies);  // one plugin start for the four
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4) << r.out;
  for (size_t at = 0; (at = r.out.find(".pt: ", at)) != std::string::npos; ++at)
    EXPECT_EQ(r.out.compare(at + 5, 17, "checksum verified"), 0) << "a shipped model carries no checksum: " << r.out;
  // The learned dispatcher and an RL baseline (two loaders of one model file), each with 4 KB flipped in its
  // largest tensor.
  for (const auto& [name, method] :
       {std::pair<std::string, std::string>{"maebashi-sim-20-d128", "model"}, {"am-maebashi-sim-20", "am"}}) {
    const std::string copy = path(name + ".pt");
    std::string bytes = nctd::testing::read_file(copy);
    const auto [at, size] = largest_tensor_record(bytes);
    ASSERT_GE(size, 4096u) << name;
    for (size_t i = at + size / 2 - 2048; i < at + size / 2 + 2048; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
    std::ofstream(copy, std::ios::binary | std::ios::trunc) << bytes;
    r = nctd("solve " + day + " --method " + method + " --model " + copy + " -o " + path(name + ".json"));
    EXPECT_EQ(r.code, 2) << name << ": " << r.out;
    EXPECT_NE(r.out.find(copy + ": the weights do not match their checksum"), std::string::npos)
        << name << ": " << r.out;
    EXPECT_FALSE(fs::exists(path(name + ".json"))) << name;
  }
  r = nctd("model-checksum " + path("am-maebashi-sim-20.pt"));  // never sealed over the damage
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("do not match their checksum"), std::string::npos) << r.out;
}

// Issue 31, item 13 for the RL methods: on a 100-user day with the shipped model, pomo (100 starts x 8) decoded
// one batch, unpolled: 39 s at --time-limit 0.01. Now in chunks, stopped between them: the best of the first
// chunk (exit 0 with a plan, 4 without), a note saying where it stopped.
TEST_F(TrainCli, RlMethodsOnALargerDayStopWithinTheirTimeLimit) {
  const std::string models = std::string(NCTD_SOURCE_DIR) + "/models/";
  CliResult r = nctd("generate --family uniform -n 100 --seed 1 -o " + path("d100.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  // (am --samples 1000, 94 s before, decodes in the same chunks: DecodeStop.PomoAndSamplesDecodeInChunks...)
  for (const std::string& method : {std::string("pomo --model ") + models + "pomo-maebashi-sim-20"}) {
    const auto t = std::chrono::steady_clock::now();
    r = nctd("solve " + path("d100.json") + " --method " + method + " --repair --time-limit 0.05 -o " +
             path("p100.json"));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    EXPECT_TRUE(r.code == 0 || r.code == 4) << method << ": " << r.out;
    EXPECT_NE(r.out.find("stopped during run 1"), std::string::npos) << method << ": " << r.out;
    EXPECT_LT(s, 10.0) << method;  // the plugin's start (about 1 s) and one chunk
  }
}

TEST_F(TrainCli, OnlyTheCommandsThatNeedTorchLoadIt) {
  // LibTorch's start-up alone takes ~0.8 s here; the dynamic loader's log says what a run loaded.
  const std::string check = "LD_DEBUG=files " + std::string(NCTD_BINARY) + " check " + path("day.json");
  CliResult r = nctd("--version");  // the binary runs
  ASSERT_EQ(r.code, 0) << r.out;
  std::FILE* p = popen((check + " 2>&1").c_str(), "r");
  std::string log;
  std::array<char, 4096> buf;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) log.append(buf.data(), n);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 0) << log;
  EXPECT_NE(log.find("libc.so"), std::string::npos) << "no loader log: " << log.substr(0, 400);
  EXPECT_EQ(log.find("libtorch"), std::string::npos) << "nctd check loaded LibTorch";
  p = popen(("LD_DEBUG=files " + std::string(NCTD_BINARY) + " solve " + path("day.json") + " --method model --model " +
             path("run-load") + " 2>&1")
                .c_str(),
            "r");
  log.clear();
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) log.append(buf.data(), n);
  pclose(p);
  EXPECT_NE(log.find("libnctd_torch.so"), std::string::npos) << "the model method did not load the plugin";
}

}  // namespace
