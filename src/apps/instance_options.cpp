#include "apps/instance_options.h"

#include <limits>
#include <variant>

#include "core/errors.h"
#include "engine/options.h"
#include "engine/registry.h"

namespace nctd::cli {

uint64_t parse_first_seed(const std::string& text, int count) {
  const uint64_t seed = std::get<uint64_t>(engine::parse_option(*engine::find_option("seed"), text));
  if (count > 1 && seed > std::numeric_limits<uint64_t>::max() - static_cast<uint64_t>(count - 1))
    throw InputError("--seed", "seed + count - 1 passes 2^64-1 (instance i uses seed + i)");
  return seed;
}

void check_vehicles_option(int vehicles, int users) {
  if (vehicles < 1 || vehicles > users)
    throw InputError("--vehicles", "must be in [1, " + std::to_string(users) +
                                       "] (at most one vehicle per user), got " + std::to_string(vehicles));
}

}  // namespace nctd::cli
