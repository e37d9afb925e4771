#pragma once
// A fresh directory for a test's files: $TMPDIR/nctd-<name>-<pid>, emptied
// when made and removed with the object. The process id keeps ctest's
// parallel test processes apart.
#include <filesystem>
#include <string>

namespace nctd::testing {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  // The path of a file (or directory) inside it.
  std::string operator/(const std::string& file) const { return (path / file).string(); }
  // Writes text (bytes as given) to a file inside it; returns its path.
  std::string write(const std::string& file, const std::string& text) const;
};

}  // namespace nctd::testing
