#pragma once
// One training run per directory at a time (`nctd train`, every --algo): two
// would overwrite each other's last.pt. An advisory lock on DIR/.lock, held
// for the object's life and dropped by the kernel if the process dies.
#include <string>

namespace nctd::learn {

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

}  // namespace nctd::learn
