#pragma once
// SIGINT / SIGTERM for the commands that run long (solve, label): while a
// StopSignals lives, the first signal sets interrupt_flag() so that the work
// stops cleanly (solve hands back its best plan, label keeps its finished
// labels); a second one terminates the process at once, the way the signal
// would have. The signals are blocked in every thread (CBC's and label's
// workers included, which inherit the mask: create them inside the scope)
// and taken by sigtimedwait in a thread of our own: Clp installs its own
// SIGINT handler around each LP solve and puts the previous one back with
// signal(), so a handler of ours would lose signals (and SA_RESETHAND) there.
#include <signal.h>

#include <atomic>
#include <thread>

namespace nctd::cli {

// Set by the first signal while a StopSignals lives; cleared when one is made.
const std::atomic<bool>* interrupt_flag();

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void wait();

  sigset_t set_{}, old_mask_{};
  std::atomic<bool> done_{false};
  std::thread waiter_;
};

}  // namespace nctd::cli
