#include "core/stop.h"

#include <algorithm>
#include <cmath>

namespace nctd {

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::None:
      return "none";
    case StopReason::TimeLimit:
      return "time_limit";
    case StopReason::IterationLimit:
      return "iteration_limit";
    case StopReason::NoImprovement:
      return "no_improvement";
    case StopReason::Interrupted:
      return "interrupted";
  }
  return "unknown";
}

StopToken::StopToken(const StopLimits& limits, const std::atomic<bool>* interrupt)
    : limits_(limits), interrupt_(interrupt), start_(Clock::now()) {
  // A limit beyond any real run (or +inf) means none: no overflow in the
  // time_point arithmetic.
  constexpr double kNoDeadline = 1e9;  // about 31 years
  has_deadline_ = std::isfinite(limits.time_limit_s) && limits.time_limit_s < kNoDeadline;
  deadline_ = start_;
  if (has_deadline_)
    deadline_ +=
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, limits.time_limit_s)));
}

void StopToken::trip(StopReason reason) {
  int none = static_cast<int>(StopReason::None);
  reason_.compare_exchange_strong(none, static_cast<int>(reason));
}

bool StopToken::stop_requested() {
  if (reason_.load() != static_cast<int>(StopReason::None)) return true;
  if (interrupt_ && interrupt_->load())
    trip(StopReason::Interrupted);
  else if (limits_.max_iterations >= 0 && iterations_.load() >= limits_.max_iterations)
    trip(StopReason::IterationLimit);
  else if (has_deadline_ && Clock::now() >= deadline_)
    trip(StopReason::TimeLimit);
  return reason_.load() != static_cast<int>(StopReason::None);
}

bool StopToken::after_iteration(bool improved) {
  const long it = ++iterations_;
  if (improved) last_improvement_ = it;
  if (limits_.max_iterations >= 0 && it >= limits_.max_iterations) trip(StopReason::IterationLimit);
  if (limits_.max_no_improvement >= 0 && it - last_improvement_.load() >= limits_.max_no_improvement)
    trip(StopReason::NoImprovement);
  return stop_requested();
}

double StopToken::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

double StopToken::remaining_s() const {
  if (!has_deadline_) return std::numeric_limits<double>::infinity();
  return std::max(0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

double StopToken::fraction_used() const {
  if (limits_.max_iterations > 0) return std::min(1.0, double(iterations_.load()) / double(limits_.max_iterations));
  if (has_deadline_) return std::min(1.0, elapsed_s() / std::max(limits_.time_limit_s, 1e-9));
  return 0;
}

}  // namespace nctd
