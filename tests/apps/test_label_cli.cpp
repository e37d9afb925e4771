// End-to-end tests of `nctd label`: a run that a signal stops keeps every
// finished label and the rerun completes it to the file an uninterrupted run
// writes; shards merged equal one run; refusals exit 2 naming the option.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "support/cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using CliResult = nctd::testing::CliRun;

CliResult nctd(const std::string& args) { return nctd::testing::run_nctd(args, 60); }

size_t lines_of(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

class LabelCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nctd-label-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string text(const std::string& name) const { return nctd::testing::read_file(path(name)); }
  fs::path dir_;
};

// Six maebashi-sim N=20 days at 3000 search iterations each (about 0.4 s a
// label here): deterministic labels, slow enough to interrupt mid-run.
const char* kSlowSet = "--family maebashi-sim -n 20 --count 6 --seed 3 --max-iterations 3000";

TEST_F(LabelCli, SigintKeepsEveryFinishedLabelAndTheRerunCompletesTheSameFile) {
  const std::string out = path("labels.jsonl");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(path("stderr.txt").c_str(), "w", stderr);
    execl(NCTD_BINARY, NCTD_BINARY, "label", "--family", "maebashi-sim", "-n", "20", "--count", "6", "--seed", "3",
          "--max-iterations", "3000", "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for two finished labels (header + 2 lines), then interrupt.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         (!fs::exists(out + ".partial") || lines_of(nctd::testing::read_file(out + ".partial")) < 3))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5);
  const std::string message = text("stderr.txt");
  EXPECT_NE(message.find("rerun the same command to continue"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
  const std::string journal = nctd::testing::read_file(out + ".partial");
  const size_t kept = lines_of(journal) - 1;
  EXPECT_GE(kept, 2u);
  EXPECT_LT(kept, 6u) << "the run finished before the signal: nothing was interrupted";
  EXPECT_EQ(journal.back(), '\n');  // only whole lines
  EXPECT_NE(message.find(std::to_string(kept) + " of 6 labels are kept"), std::string::npos) << message;

  const CliResult rerun = nctd(std::string("label ") + kSlowSet + " -o " + out);
  ASSERT_EQ(rerun.code, 0) << rerun.out;
  EXPECT_NE(rerun.out.find("(" + std::to_string(kept) + " kept from the journal)"), std::string::npos) << rerun.out;
  EXPECT_FALSE(fs::exists(out + ".partial"));
  const CliResult whole = nctd(std::string("label ") + kSlowSet + " -q -o " + path("whole.jsonl"));
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_TRUE(nctd::testing::without_runtimes(text("labels.jsonl")) ==
              nctd::testing::without_runtimes(text("whole.jsonl")));
  // The kept labels are in the final file as the journal had them.
  const std::string final_text = text("labels.jsonl");
  for (size_t at = journal.find('\n') + 1; at < journal.size();) {
    const size_t end = journal.find('\n', at);
    EXPECT_NE(final_text.find(journal.substr(at, end - at + 1)), std::string::npos);
    at = end + 1;
  }
}

TEST_F(LabelCli, ShardsMergedEqualOneRunAndTwoJobsEqualOne) {
  const std::string set = "--family uniform -n 8 --count 5 --seed 21 --max-iterations 200 -q";
  ASSERT_EQ(nctd("label " + set + " -o " + path("all.jsonl")).code, 0);
  ASSERT_EQ(nctd("label " + set + " --jobs 2 -o " + path("jobs2.jsonl")).code, 0);
  ASSERT_EQ(nctd("label " + set + " --shard 2/2 -o " + path("b.jsonl")).code, 0);
  ASSERT_EQ(nctd("label " + set + " --shard 1/2 -o " + path("a.jsonl")).code, 0);
  const CliResult merged = nctd("label --merge " + path("a.jsonl") + " " + path("b.jsonl") + " -o " + path("m.jsonl"));
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_NE(merged.out.find("5 records"), std::string::npos) << merged.out;
  EXPECT_TRUE(nctd::testing::without_runtimes(text("m.jsonl")) == nctd::testing::without_runtimes(text("all.jsonl")));
  EXPECT_TRUE(nctd::testing::without_runtimes(text("jobs2.jsonl")) ==
              nctd::testing::without_runtimes(text("all.jsonl")));
  const CliResult missing = nctd("label --merge " + path("a.jsonl") + " -o " + path("m2.jsonl"));
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("index 1 (uniform-8-0022) is in no input"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(path("m2.jsonl")));
  const CliResult again = nctd("label " + set + " -o " + path("all.jsonl"));
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("exists; use --force"), std::string::npos) << again.out;
}

TEST_F(LabelCli, TheExactLabellerWritesProvenOptima) {
  const CliResult r = nctd("label --family maebashi-sim -n 12 --count 3 --seed 5 --method exact --search-time 0.2 -o " +
                           path("exact.jsonl"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string labels = text("exact.jsonl");
  EXPECT_EQ(lines_of(labels), 4u) << labels;  // the header and three labels
  size_t optimal = 0;
  for (size_t at = 0; (at = labels.find("\"status\":\"optimal\"", at)) != std::string::npos; ++at) ++optimal;
  EXPECT_EQ(optimal, 3u) << labels;
}

TEST_F(LabelCli, BadOptionsExitTwoNamingTheOption) {
  const std::string o = " -o " + path("x.jsonl");
  const std::pair<std::string, std::string> cases[] = {
      {"--count 3 --shard 3/2", "--shard: needs 1 <= k <= n"},
      {"--count 3 --jobs -1", "--jobs: must be 0"},
      {"--count 0", "--count: must be at least 1"},
      {"--count 3 --family atlantis", "--family: unknown family"},
      {"--count 3 --method insertion", "--method: insertion is not a labeller"},
      {"--count 3 --method milp --jobs 2", "--jobs: the milp labeller runs one CBC solve at a time"},
      {"--count 3 --method exact --jobs 2", "--jobs: the exact labeller runs one CBC solve at a time"},
      {"--count 3 --threads 2", "--threads: applies to --method hgs or milp"},
      {"--count 3 --solver-seed -1", "--solver-seed: expected an integer"},
      {"-n 5", "--count: required"},
      {"--merge --count 3 " + path("a.jsonl"), "--count: does not apply to --merge"},
  };
  for (const auto& [args, words] : cases) {
    const CliResult r = nctd("label " + args + o);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(words), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(path("x.jsonl.partial")));
  const CliResult help = nctd("label --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("docs/LABELS.md"), std::string::npos);
  EXPECT_NE(help.out.find("--shard"), std::string::npos);
}

}  // namespace
