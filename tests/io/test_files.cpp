// Whole-file reads and atomic writes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "core/errors.h"
#include "io/files.h"

namespace nctd::io {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nctd_io_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  size_t entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(FilesTest, WriteThenRead) {
  const std::string text = "line 1\nline 2 \xE2\x9C\x93\n";
  write_text_file_atomic(file("a.json"), text);
  EXPECT_EQ(read_text_file(file("a.json")), text);
  write_text_file_atomic(file("a.json"), "replaced");  // overwrites in one step
  EXPECT_EQ(read_text_file(file("a.json")), "replaced");
  EXPECT_EQ(entries(), 1u) << "a temporary file was left behind";
}

TEST_F(FilesTest, ReadMissingFileNamesIt) {
  try {
    read_text_file(file("missing.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), file("missing.json"));
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

void expect_unreadable(const std::string& path, const std::string& rule) {
  try {
    read_text_file(path);
    ADD_FAILURE() << path << " was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
  }
}

TEST_F(FilesTest, ReadDirectoryIsAnError) {
  expect_unreadable(dir_.string(), "cannot read: is a directory; nctd reads regular files only");
}

// Such "files" never end (/dev/zero) or wait for a writer (a FIFO): refused
// at once instead of read forever.
TEST_F(FilesTest, ReadRefusesFifosAndDevices) {
  ASSERT_EQ(::mkfifo(file("fifo").c_str(), 0600), 0);
  expect_unreadable(file("fifo"), "cannot read: is a FIFO (named pipe); nctd reads regular files only");
  expect_unreadable("/dev/zero", "cannot read: is a character device");
}

// Sets NCTD_MAX_INPUT_BYTES for one test and restores it.
class InputLimit {
 public:
  explicit InputLimit(const char* value) {
    if (const char* old = std::getenv("NCTD_MAX_INPUT_BYTES")) old_ = old;
    if (value)
      ::setenv("NCTD_MAX_INPUT_BYTES", value, 1);
    else
      ::unsetenv("NCTD_MAX_INPUT_BYTES");
  }
  ~InputLimit() {
    if (old_.empty())
      ::unsetenv("NCTD_MAX_INPUT_BYTES");
    else
      ::setenv("NCTD_MAX_INPUT_BYTES", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

TEST_F(FilesTest, ReadIsCappedByTheInputLimit) {
  write_text_file_atomic(file("ten.json"), "0123456789");
  {
    const InputLimit unset(nullptr);
    EXPECT_EQ(max_input_bytes(), uint64_t{256} << 20);
  }
  {
    const InputLimit ten("10");
    EXPECT_EQ(read_text_file(file("ten.json")), "0123456789");
  }
  {
    const InputLimit nine("9");
    expect_unreadable(file("ten.json"),
                      "the file has 10 bytes, more than the input limit of 9 bytes; the environment "
                      "variable NCTD_MAX_INPUT_BYTES sets another");
  }
  for (const char* bad : {"", "0", "-1", "10k", "1e6", "99999999999999999999999"}) {
    const InputLimit malformed(bad);
    try {
      read_text_file(file("ten.json"));
      ADD_FAILURE() << "NCTD_MAX_INPUT_BYTES=" << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "NCTD_MAX_INPUT_BYTES") << e.what();
    }
  }
}

TEST_F(FilesTest, UnwritableDirectoryLeavesOldFileIntact) {
  write_text_file_atomic(file("keep.json"), "old");
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(dir_.c_str(), W_OK) == 0) GTEST_SKIP() << "running as a user who can write anywhere (root)";
  try {
    write_text_file_atomic(file("keep.json"), "new");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), file("keep.json"));
  }
  EXPECT_EQ(read_text_file(file("keep.json")), "old");
  EXPECT_EQ(entries(), 1u);
}

// Works as root too: the final rename fails because the target is a directory.
TEST_F(FilesTest, FailedRenameLeavesNoTemporaryFile) {
  fs::create_directories(dir_ / "target" / "inside");
  EXPECT_THROW(write_text_file_atomic(file("target"), "x"), InputError);
  EXPECT_EQ(entries(), 1u) << "a temporary file was left behind";
  EXPECT_TRUE(fs::is_directory(dir_ / "target" / "inside"));
}

TEST_F(FilesTest, MissingDirectoryIsAnInputError) {
  EXPECT_THROW(write_text_file_atomic(file("no/such/dir/x.json"), "x"), InputError);
}

TEST(InFile, AddsTheFileKeepingThePath) {
  const InputError e = in_file(InputError("users[3].pickup", "\"8:7\" is not HH:MM"), "day.json");
  EXPECT_EQ(e.path(), "users[3].pickup");
  EXPECT_EQ(std::string(e.what()), "users[3].pickup: \"8:7\" is not HH:MM (in day.json)");
  const InputError f = in_file(InputError("", "malformed JSON at line 1, column 1: x"), "day.json");
  EXPECT_EQ(f.path(), "day.json");
  EXPECT_EQ(std::string(f.what()), "day.json: malformed JSON at line 1, column 1: x");
}

}  // namespace
}  // namespace nctd::io
