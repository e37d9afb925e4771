#include "apps/weights_option.h"

#include <fmt/format.h>

#include "core/param_fields.h"

namespace nctd::cli {

void add_weights_option(CLI::App& cmd, std::string& into, const std::string& purpose) {
  std::string help = purpose + ", as name=value pairs over the day's params. Weights (the paper's default):";
  const Weights paper;
  for (const WeightField& f : kWeightFields) help += fmt::format("\n  {} ({}; {})", f.name, f.meaning, paper.*f.member);
  help += fmt::format("\n  {}=mean-max|total (how route costs add up; mean-max)", kAggregateKey);
  cmd.add_option("--weights", into, help);
}

Objective objective_for(const Instance& inst, const std::string& weights) {
  const Weights day = Objective::weights_of(inst.params());
  return Objective(weights.empty() ? day : parse_weights(weights, day));
}

}  // namespace nctd::cli
