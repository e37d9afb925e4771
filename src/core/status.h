#pragma once
// How a solve ended (SPEC §8), one enum for every method.
#include <optional>
#include <string_view>

namespace nctd {

enum class Status {
  Optimal,      // proven optimal
  Feasible,     // a feasible plan, not proven optimal
  Interrupted,  // a stop request or signal ended the run; the plan is the best feasible one found
  Partial,      // some users are unassigned (--allow-unassigned)
  Infeasible,   // proven: no plan satisfies every constraint
  NoSolution,   // the method found no feasible plan (nothing proven)
};

const char* to_string(Status status);
std::optional<Status> parse_status(std::string_view text);

}  // namespace nctd
