#pragma once
// When a method must stop (docs/ARCHITECTURE.md, after PyVRP's pyvrp/stop): one
// token per run that a time limit, an iteration limit, a no-improvement limit,
// a programmatic request and a user's interrupt (SIGINT/SIGTERM, through an
// atomic flag the signal handler sets) all trip. Methods poll it often
// (stop_requested) and count their iterations through it (after_iteration);
// the first reason that tripped is kept. Thread-safe: CBC's threads poll it.
#include <atomic>
#include <chrono>
#include <limits>

namespace nctd {

enum class StopReason { None, TimeLimit, IterationLimit, NoImprovement, Interrupted };
const char* to_string(StopReason reason);

struct StopLimits {
  double time_limit_s = std::numeric_limits<double>::infinity();  // wall clock from the token's creation
  long max_iterations = -1;                                       // < 0: no limit
  long max_no_improvement = -1;                                   // iterations without a new best; < 0: no limit
};

class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  // The clock starts now. interrupt (may be null) is read on every poll.
  explicit StopToken(const StopLimits& limits = {}, const std::atomic<bool>* interrupt = nullptr);

  const StopLimits& limits() const { return limits_; }
  // The interrupt flag it reads (null: none), for a nested run that must
  // stop on the same signal (e.g. the model method's polish).
  const std::atomic<bool>* interrupt() const { return interrupt_; }

  // True once any limit or request has tripped (time and interrupt are checked
  // on every call; iteration limits by after_iteration).
  bool stop_requested();
  // Counts one iteration (improved: it found a new best); true when a limit trips.
  bool after_iteration(bool improved);
  // Stops the run at the next poll (e.g. a service's cancel).
  void request_stop() { trip(StopReason::Interrupted); }

  StopReason reason() const { return static_cast<StopReason>(reason_.load()); }
  long iterations() const { return iterations_.load(); }
  double elapsed_s() const;
  // Seconds left before the time limit (+inf without one; never negative).
  double remaining_s() const;
  // Share of the budget used, in [0, 1]: iterations of max_iterations when
  // that is set, else elapsed of the time limit, else 0. Drives schedules
  // such as the search's acceptance threshold.
  double fraction_used() const;

 private:
  void trip(StopReason reason);

  StopLimits limits_;
  const std::atomic<bool>* interrupt_;
  Clock::time_point start_;
  Clock::time_point deadline_;
  bool has_deadline_;
  std::atomic<int> reason_{0};
  std::atomic<long> iterations_{0};
  std::atomic<long> last_improvement_{0};
};

}  // namespace nctd
