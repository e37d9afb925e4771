#include "io/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/limits.h"

namespace nctd::io {

namespace fs = std::filesystem;

namespace {

std::string error_text(int err) { return std::strerror(err); }

// Closes a descriptor on every way out of a scope.
class FdCloser {
 public:
  explicit FdCloser(int fd) : fd_(fd) {}
  ~FdCloser() { ::close(fd_); }
  FdCloser(const FdCloser&) = delete;
  FdCloser& operator=(const FdCloser&) = delete;

 private:
  int fd_;
};

std::string size_limit_text(uint64_t limit) {
  std::string s = "the input limit of " + std::to_string(limit) + " bytes";
  if (limit % (1 << 20) == 0) s += " (" + std::to_string(limit >> 20) + " MiB)";
  return s + "; the environment variable " + limits::kMaxInputBytesVariable + " sets another";
}

}  // namespace

uint64_t max_input_bytes() {
  const char* text = std::getenv(limits::kMaxInputBytesVariable);
  if (!text) return limits::kDefaultMaxInputBytes;
  const std::string_view s(text);
  uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v == 0)
    throw InputError(limits::kMaxInputBytesVariable,
                     "must be a positive whole number of bytes, got \"" + std::string(s) + "\"");
  return v;
}

std::string file_type_words(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "an unknown kind of file";
}

std::string read_text_file(const std::string& path) {
  const uint64_t limit = max_input_bytes();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw InputError(path, "cannot read: " + error_text(errno));
  FdCloser closer(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, "cannot read: " + error_text(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "cannot read: is " + file_type_words(st.st_mode) + "; nctd reads regular files only");
  if (static_cast<uint64_t>(st.st_size) > limit)
    throw InputError(path, "cannot read: the file has " + std::to_string(st.st_size) + " bytes, more than " +
                               size_limit_text(limit));
  std::string text;
  text.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {  // bounded again while reading: the file may grow meanwhile
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, "cannot read: " + error_text(errno));
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > limit) throw InputError(path, "cannot read: the file grew past " + size_limit_text(limit));
  }
  return text;
}

namespace {

// A name no other writer (thread or process) uses at the same moment. It keeps the target's extension, so a
// writer that chooses its format by the name (--front x.json) sees the target's.
fs::path temp_name_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path dir = target.parent_path();
  std::string name = "." + target.stem().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(counter.fetch_add(1)) + target.extension().string();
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

StagedFile::StagedFile(std::string target) : target_(std::move(target)) {
  if (target_.empty()) throw InputError("", "cannot write: empty file name");
  temp_ = temp_name_beside(target_).string();
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) throw InputError(target_, "cannot write (directory not writable?): " + error_text(errno));
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode))  // replacing a file keeps its permissions
    ::fchmod(fd_, st.st_mode & 07777);
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : target_(std::move(other.target_)), temp_(std::move(other.temp_)), fd_(other.fd_), done_(other.done_) {
  other.fd_ = -1;
  other.done_ = true;
}

StagedFile::~StagedFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_) ::unlink(temp_.c_str());
}

void StagedFile::write(const std::string& text) {
  if (!write_all(fd_, text)) throw InputError(target_, "cannot write: " + error_text(errno));
}

void StagedFile::commit() {
  // fsync through our descriptor also flushes what another writer put in the
  // same file by its name.
  const bool synced = ::fsync(fd_) == 0;
  const int sync_error = errno;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!synced || !closed) throw InputError(target_, "cannot write: " + error_text(synced ? errno : sync_error));
  if (::rename(temp_.c_str(), target_.c_str()) != 0) throw InputError(target_, "cannot write: " + error_text(errno));
  done_ = true;
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  StagedFile file(path);
  file.write(text);
  file.commit();
}

InputError in_file(const InputError& error, const std::string& file) {
  const std::string& path = error.path();
  std::string rule = error.what();
  if (!path.empty()) rule = rule.substr(path.size() + 2);  // drop "path: "
  if (path.empty()) return InputError(file, rule);
  return InputError(path, rule + " (in " + file + ")");
}

}  // namespace nctd::io
