#pragma once
// A training run's directory, shared by every `nctd train --algo`
// (learn/train_request.h, learn/rl_train_request.h): made once and locked
// for the run, emptied of an old run's files with --force, and a resumed
// run refused when it was made with other settings.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace nctd::learn {

// One training run per directory at a time: two would overwrite each
// other's last.pt. An advisory lock on DIR/.lock, held for the object's
// life and dropped by the kernel if the process dies.
class RunLock {
 public:
  // InputError("--dir", ...) when the lock file cannot be made or another run holds it.
  explicit RunLock(const std::string& directory);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// Creates the directory; InputError("--dir", ...) when it is a file or cannot be made.
void make_run_directory(const std::string& directory);
// --force: removes an old run's files (under the lock), so that none is mistaken for the new run's.
void remove_run_files(const std::string& directory, const std::vector<std::string>& run_files);

// InputError naming the first setting of `now` that `had` (a saved run's)
// lacks or holds with another value.
void refuse_other_settings(const nlohmann::json& had, const nlohmann::json& now, const std::string& directory);

// LibTorch's intra-op threads for a run: `threads`, or one per core when 0.
int run_threads(int threads);
// The warning a resumed run prints when its saved meta records another thread count than now ("" when the same).
std::string thread_change_warning(const nlohmann::json& saved_meta, int threads_now);

}  // namespace nctd::learn
