#include "core/status.h"

#include <array>
#include <utility>

namespace nctd {

namespace {
constexpr std::array<std::pair<Status, const char*>, 6> kNames{{{Status::Optimal, "optimal"},
                                                                {Status::Feasible, "feasible"},
                                                                {Status::Interrupted, "interrupted"},
                                                                {Status::Partial, "partial"},
                                                                {Status::Infeasible, "infeasible"},
                                                                {Status::NoSolution, "no_solution"}}};
}

const char* to_string(Status status) {
  for (const auto& [s, name] : kNames)
    if (s == status) return name;
  return "unknown";
}

std::optional<Status> parse_status(std::string_view text) {
  for (const auto& [s, name] : kNames)
    if (text == name) return s;
  return std::nullopt;
}

}  // namespace nctd
