#include "io/output_target.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/errors.h"

namespace nctd::io {

namespace fs = std::filesystem;

namespace {

// 0 when a file can be created in dir, else the errno. Tried for real, with
// a temporary file removed at once: access(W_OK) says yes to root on file
// systems that create nothing (/proc, /sys), and the write would fail only
// after the work.
int probe_writable(const fs::path& dir) {
  std::string name = (dir / ".nctd-probe-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return errno;
  ::close(fd);
  ::unlink(name.c_str());
  return 0;
}

constexpr int kMaxLinkHops = 40;  // the kernel's own limit (ELOOP)

std::string error_text(int err) { return std::strerror(err); }

bool under_proc(const fs::path& p) { return p.string().rfind("/proc/", 0) == 0; }

// The directory a path's last component lives in, made absolute with every
// link in it resolved (so /dev/fd/1 shows as /proc/<pid>/fd/1).
fs::path canonical_directory(const std::string& option, const std::string& given, const fs::path& p) {
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  fs::path dir = fs::canonical(parent, ec);
  if (ec) throw InputError(option, given + ": the directory " + parent.string() + " cannot be used: " + ec.message());
  return dir;
}

// Follows symbolic links from `given` to the file they end at, which need not
// exist yet (a dangling link is written through, creating its target).
fs::path resolve_links(const std::string& option, const std::string& given) {
  fs::path p = given;
  for (int hop = 0; hop <= kMaxLinkHops; ++hop) {
    p = canonical_directory(option, given, p) / p.filename();
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return p;  // a new file
      throw InputError(option, given + ": cannot inspect " + p.string() + ": " + error_text(errno));
    }
    if (!S_ISLNK(st.st_mode)) return p;
    // /proc/<pid>/fd/N (what /dev/stdout leads to) is a process's open
    // descriptor, not a name in a directory that a rename could replace.
    if (under_proc(p))
      throw InputError(option, given + " is a process's open file (" + p.string() +
                                   "), not a file nctd can replace; use '-' for stdout");
    std::error_code ec;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw InputError(option, given + ": cannot read the link " + p.string() + ": " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  throw InputError(option, given + ": too many levels of symbolic links");
}

bool same_inode(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

}  // namespace

OutputTarget::OutputTarget(std::string option, std::string path, std::vector<std::string> inputs, Stdout stdout_use)
    : option_(std::move(option)), path_(std::move(path)), inputs_(std::move(inputs)) {
  if (path_.empty())
    throw InputError(option_, std::string("expected a file name, got an empty string") +
                                  (stdout_use == Stdout::Allowed ? " ('-' writes to stdout)" : ""));
  if (path_ == "-") {
    if (stdout_use == Stdout::Refused)
      throw InputError(option_, "writes a file, not stdout; give a file name (a file called '-' is ./-)");
    to_stdout_ = true;
    return;
  }
  file_ = checked_file();
}

fs::path OutputTarget::checked_file() const {
  const fs::path file = resolve_links(option_, path_);
  const std::string shown = path_ == file.string() ? path_ : path_ + " (" + file.string() + ")";
  struct stat st {};
  if (::stat(file.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw InputError(option_, shown + " is " + file_type_words(st.st_mode) +
                                    "; nctd writes regular files only ('-' writes to stdout)");
    for (const std::string& input : inputs_) {
      struct stat in {};
      if (!input.empty() && ::stat(input.c_str(), &in) == 0 && same_inode(st, in))
        throw InputError(option_,
                         shown + " is the same file as the input " + input + "; nctd never overwrites its input");
    }
  }
  const fs::path dir = file.parent_path();
  if (const int err = probe_writable(dir))
    throw InputError(option_, shown + ": the directory " + dir.string() + " is not writable: " + error_text(err));
  return file;
}

void OutputTarget::write(const std::string& text) const {
  if (to_stdout_) {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
      throw InputError(option_, "cannot write to stdout: " + error_text(errno));
    return;
  }
  const fs::path file = checked_file();
  try {
    write_text_file_atomic(file.string(), text);
  } catch (const InputError& e) {
    throw InputError(option_, e.what());
  }
}

StagedFile OutputTarget::stage() const {
  if (to_stdout_) throw InternalError(option_ + ": a staged file cannot go to stdout");
  const fs::path file = checked_file();
  try {
    return StagedFile(file.string());
  } catch (const InputError& e) {
    throw InputError(option_, e.what());
  }
}

bool OutputTarget::same_file_as(const OutputTarget& other) const {
  if (to_stdout_ || other.to_stdout_) return false;
  if (file_ == other.file_) return true;
  struct stat a {
  }, b{};
  return ::stat(file_.c_str(), &a) == 0 && ::stat(other.file_.c_str(), &b) == 0 && same_inode(a, b);
}

void require_distinct(const std::vector<const OutputTarget*>& targets) {
  for (size_t i = 0; i < targets.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (targets[i]->same_file_as(*targets[j]))
        throw InputError(targets[i]->option(), targets[i]->path() + " is the same file as " + targets[j]->option() +
                                                   " " + targets[j]->path() + "; give each output its own file");
}

void prepare_output_directory(const std::string& option, const std::string& dir) {
  if (dir.empty()) throw InputError(option, "expected a directory name, got an empty string");
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError(option, dir + ": cannot create the directory: " + ec.message());
    if (::stat(dir.c_str(), &st) != 0) throw InputError(option, dir + ": " + error_text(errno));
  }
  if (!S_ISDIR(st.st_mode)) throw InputError(option, dir + " is " + file_type_words(st.st_mode) + ", not a directory");
  if (const int err = probe_writable(dir))
    throw InputError(option, dir + ": the directory is not writable: " + error_text(err));
}

}  // namespace nctd::io
