#pragma once
// The one progress event every method reports (search, MILP, and the methods
// to come), so the CLI, the benchmarks and the service print or stream them
// the same way.
#include <functional>
#include <limits>

namespace nctd {

struct ProgressEvent {
  double seconds = 0;  // since the run started
  long iteration = 0;  // the method's own count (search iterations, branch-and-bound nodes)
  // Objective of the best plan so far; +inf before the first. With
  // unassigned > 0 it is a partial plan's (its routes only).
  double objective = std::numeric_limits<double>::infinity();
  int unassigned = 0;
  double bound = -std::numeric_limits<double>::infinity();  // best bound (exact methods); -inf: none
  bool improved = false;                                    // a new best since the method's previous event
};

using ProgressFn = std::function<void(const ProgressEvent&)>;

}  // namespace nctd
