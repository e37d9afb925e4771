#include "io/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace nctd::io {

namespace fs = std::filesystem;

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw InputError(path, "cannot read: I/O error");
  return os.str();
}

namespace {

// A name no other writer (thread or process) uses at the same moment.
fs::path temp_name_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path dir = target.parent_path();
  std::string name = "." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(counter.fetch_add(1));
  return dir.empty() ? fs::path(name) : dir / name;
}

bool write_all(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

void write_text_file_atomic(const std::string& path, const std::string& text) {
  if (path.empty()) throw InputError("", "cannot write: empty file name");
  const fs::path temp = temp_name_beside(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0)
    throw InputError(path, std::string("cannot write (directory not writable?): ") + std::strerror(errno));
  const bool written = write_all(fd, text) && ::fsync(fd) == 0;
  const int saved = errno;
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    ::unlink(temp.c_str());
    throw InputError(path, std::string("cannot write: ") + std::strerror(written ? errno : saved));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw InputError(path, std::string("cannot write: ") + std::strerror(err));
  }
}

InputError in_file(const InputError& error, const std::string& file) {
  const std::string& path = error.path();
  std::string rule = error.what();
  if (!path.empty()) rule = rule.substr(path.size() + 2);  // drop "path: "
  if (path.empty()) return InputError(file, rule);
  return InputError(path, rule + " (in " + file + ")");
}

}  // namespace nctd::io
