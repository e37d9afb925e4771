// The output guarantees of io::OutputTarget (issue 8): empty names and
// non-regular targets refused, symbolic links written through, inputs never
// overwritten, the directory checked up front, and again at write time.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/errors.h"
#include "io/output_target.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

namespace fs = std::filesystem;
using Stdout = OutputTarget::Stdout;

void expect_refused(const std::function<void()>& make, const std::string& option, const std::string& rule) {
  try {
    make();
    ADD_FAILURE() << "accepted; expected " << option << ": ..." << rule;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), option) << e.what();
    EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
  }
}

class OutputTargetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nctd_output_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string make_file(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }
  std::string read(const std::string& name) const { return testing::read_file(file(name)); }
  size_t entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(OutputTargetTest, WritesANewFileAndReplacesAnOldOne) {
  OutputTarget("-o", file("plan.json")).write("first");
  EXPECT_EQ(read("plan.json"), "first");
  OutputTarget("-o", file("plan.json")).write("second");
  EXPECT_EQ(read("plan.json"), "second");
  EXPECT_EQ(entries(), 1u) << "a temporary file was left behind";
}

TEST_F(OutputTargetTest, AnEmptyNameIsRefusedAndDashIsStdoutOnlyWhereAllowed) {
  expect_refused([] { OutputTarget("-o", ""); }, "-o",
                 "expected a file name, got an empty string ('-' writes to stdout)");
  EXPECT_TRUE(OutputTarget("-o", "-").is_stdout());
  EXPECT_TRUE(OutputTarget("-o", "-").file().empty());
  expect_refused([] { OutputTarget("--export", "-", {}, Stdout::Refused); }, "--export", "writes a file, not stdout");
  // A file really called "-" is still reachable.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  OutputTarget("--export", "./-", {}, Stdout::Refused).write("model");
  fs::current_path(cwd);
  EXPECT_EQ(read("-"), "model");
}

TEST_F(OutputTargetTest, NonRegularTargetsAreRefused) {
  fs::create_directories(dir_ / "a-directory");
  expect_refused([&] { OutputTarget("-o", file("a-directory")); }, "-o",
                 "is a directory; nctd writes regular files only");
  ASSERT_EQ(::mkfifo(file("fifo").c_str(), 0600), 0);
  expect_refused([&] { OutputTarget("-o", file("fifo")); }, "-o", "is a FIFO (named pipe)");
  // Construction only: were the check broken, nothing would be written over the device.
  expect_refused([] { OutputTarget("-o", "/dev/zero"); }, "-o", "/dev/zero is a character device");
  expect_refused([] { OutputTarget("-o", "/dev/stdout"); }, "-o", "/dev/stdout is a process's open file (/proc/");
  expect_refused([] { OutputTarget("-o", "/dev/fd/2"); }, "-o", "is a process's open file (/proc/");
  // A link to a non-regular file is refused like the file itself.
  fs::create_symlink(file("fifo"), file("to-fifo"));
  expect_refused([&] { OutputTarget("-o", file("to-fifo")); }, "-o", "is a FIFO");
  EXPECT_TRUE(fs::is_fifo(file("fifo")));
}

TEST_F(OutputTargetTest, AMissingDirectoryFailsWhenTheTargetIsMade) {
  expect_refused([&] { OutputTarget("-o", file("no/such/dir/plan.json")); }, "-o",
                 "the directory " + file("no/such/dir") + " cannot be used: No such file or directory");
  make_file("a-file", "x");
  expect_refused([&] { OutputTarget("-o", file("a-file/plan.json")); }, "-o", "Not a directory");
}

TEST_F(OutputTargetTest, ASymbolicLinkIsWrittenThrough) {
  fs::create_directories(dir_ / "real");
  make_file("real/plan.json", "old");
  fs::create_symlink("real/plan.json", file("link.json"));  // relative to the link's directory
  fs::create_symlink("link.json", file("link-to-link.json"));
  const OutputTarget target("-o", file("link-to-link.json"));
  EXPECT_EQ(target.file(), fs::canonical(file("real/plan.json")));
  target.write("new");
  EXPECT_TRUE(fs::is_symlink(file("link.json")));
  EXPECT_TRUE(fs::is_symlink(file("link-to-link.json")));
  EXPECT_EQ(read("real/plan.json"), "new");
  EXPECT_EQ(static_cast<size_t>(std::distance(fs::directory_iterator(dir_ / "real"), fs::directory_iterator())), 1u);
  // A dangling link creates the file it points to.
  fs::create_symlink("real/fresh.json", file("dangling.json"));
  OutputTarget("-o", file("dangling.json")).write("fresh");
  EXPECT_TRUE(fs::is_symlink(file("dangling.json")));
  EXPECT_EQ(read("real/fresh.json"), "fresh");
  // A loop of links is an error, not a hang.
  fs::create_symlink("loop-b", file("loop-a"));
  fs::create_symlink("loop-a", file("loop-b"));
  expect_refused([&] { OutputTarget("-o", file("loop-a")); }, "-o", "too many levels of symbolic links");
}

TEST_F(OutputTargetTest, AnInputIsNeverOverwritten) {
  const std::string day = make_file("day.json", "the day");
  fs::create_symlink("day.json", file("link.json"));
  fs::create_hard_link(day, file("hard.json"));
  fs::create_directories(dir_ / "sub");
  for (const std::string& out : {day, file("link.json"), file("hard.json"), file("sub/../day.json")})
    expect_refused(
        [&] {
          OutputTarget("-o", out, {"unrelated.json", "", day});
        },
        "-o", "is the same file as the input " + day + "; nctd never overwrites its input");
  // Through a relative path from another working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_ / "sub");
  expect_refused([&] { OutputTarget("-o", "../day.json", {day}); }, "-o", "is the same file as the input");
  fs::current_path(cwd);
  EXPECT_EQ(read("day.json"), "the day");
  EXPECT_NO_THROW(OutputTarget("-o", file("other.json"), {day}));
}

TEST_F(OutputTargetTest, TheRulesAreCheckedAgainWhenWriting) {
  const OutputTarget target("-o", file("plan.json"));
  ASSERT_EQ(::mkfifo(file("plan.json").c_str(), 0600), 0);  // appeared during the "solve"
  expect_refused([&] { target.write("x"); }, "-o", "is a FIFO");
  EXPECT_TRUE(fs::is_fifo(file("plan.json")));
}

TEST_F(OutputTargetTest, ReplacingAFileKeepsItsPermissions) {
  make_file("plan.json", "old");
  fs::permissions(file("plan.json"), fs::perms::owner_read | fs::perms::owner_write);
  OutputTarget("-o", file("plan.json")).write("new");
  EXPECT_EQ(fs::status(file("plan.json")).permissions(), fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(OutputTargetTest, AStagedFileIsPutInPlaceOnCommitOrRemoved) {
  const OutputTarget target("--export", file("model.mps"), {}, Stdout::Refused);
  {
    StagedFile staged = target.stage();
    EXPECT_EQ(fs::path(staged.temp_path()).parent_path(), dir_);
    std::ofstream(staged.temp_path()) << "NAME nctd";  // a writer that wants a file name
    EXPECT_FALSE(fs::exists(file("model.mps")));
    staged.commit();
  }
  EXPECT_EQ(read("model.mps"), "NAME nctd");
  {
    StagedFile abandoned = target.stage();
    std::ofstream(abandoned.temp_path()) << "half";
  }  // an error before commit: the temporary file goes, the old file stays
  EXPECT_EQ(read("model.mps"), "NAME nctd");
  EXPECT_EQ(entries(), 1u);
  EXPECT_THROW(OutputTarget("-o", "-").stage(), InternalError);
}

TEST_F(OutputTargetTest, TwoOutputsMayNotShareAFile) {
  fs::create_symlink("plan.json", file("alias.json"));
  const OutputTarget a("-o", file("plan.json")), b("--export", file("alias.json")), c("--export-lp", file("m.lp"));
  const OutputTarget out1("-o", "-"), out2("-o", "-");
  EXPECT_NO_THROW(require_distinct({&a, &c, &out1, &out2}));
  expect_refused(
      [&] {
        require_distinct({&a, &c, &b});
      },
      "--export", "is the same file as -o " + file("plan.json") + "; give each output its own file");
}

TEST_F(OutputTargetTest, AnOutputDirectoryIsCreatedOrMustBeADirectory) {
  prepare_output_directory("--dir", file("set/nested"));
  EXPECT_TRUE(fs::is_directory(file("set/nested")));
  prepare_output_directory("--dir", file("set/nested"));  // existing is fine
  make_file("a-file", "x");
  expect_refused([&] { prepare_output_directory("--dir", file("a-file")); }, "--dir",
                 "a-file is a regular file, not a directory");
  expect_refused([] { prepare_output_directory("--dir", ""); }, "--dir", "expected a directory name");
}

}  // namespace
}  // namespace nctd::io
