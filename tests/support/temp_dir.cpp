#include "support/temp_dir.h"

#include <unistd.h>

#include <fstream>

namespace nctd::testing {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& name)
    : path(fs::temp_directory_path() / ("nctd-" + name + "-" + std::to_string(::getpid()))) {
  fs::remove_all(path);
  fs::create_directories(path);
}

std::string TempDir::write(const std::string& file, const std::string& text) const {
  std::ofstream(path / file, std::ios::binary) << text;
  return (path / file).string();
}

TempDir::~TempDir() {
  std::error_code ec;  // a destructor must not throw
  fs::remove_all(path, ec);
}

}  // namespace nctd::testing
