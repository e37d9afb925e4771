#include "learn/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/errors.h"

namespace nctd::learn {

RunLock::RunLock(const std::string& directory) {
  const std::string path = directory + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("--dir", "cannot create " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw InputError("--dir", directory + " is in use by another nctd train");
  }
}

RunLock::~RunLock() { ::close(fd_); }

void make_run_directory(const std::string& directory) {
  std::error_code ec;
  if (std::filesystem::exists(directory, ec) && !std::filesystem::is_directory(directory, ec))
    throw InputError("--dir", directory + " exists and is not a directory");
  std::filesystem::create_directories(directory, ec);
  if (ec) throw InputError("--dir", "cannot create " + directory + ": " + ec.message());
}

void remove_run_files(const std::string& directory, const std::vector<std::string>& run_files) {
  std::error_code ec;
  for (const std::string& f : run_files) std::filesystem::remove(directory + "/" + f, ec);
}

void refuse_other_settings(const nlohmann::json& had, const nlohmann::json& now, const std::string& directory) {
  for (auto it = now.begin(); it != now.end(); ++it)
    if (!had.contains(it.key()) || had[it.key()] != it.value())
      throw InputError(directory, "holds a run made with other " + it.key() + " (" +
                                      (had.contains(it.key()) ? had[it.key()].dump() : "absent") + ", now " +
                                      it.value().dump() + "); use another --dir, or --force to start afresh");
}

int run_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string thread_change_warning(const nlohmann::json& saved_meta, int threads_now) {
  const int before = saved_meta.value("threads", 0);
  if (before == threads_now) return "";
  return "train: warning: the run used " + std::to_string(before) + " LibTorch threads, this session " +
         std::to_string(threads_now) +
         ": the curve continues, but not bit for bit as one session with one thread count would draw it";
}

}  // namespace nctd::learn
