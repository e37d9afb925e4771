#include "apps/weights_option.h"

namespace nctd::cli {

Objective objective_for(const Instance& inst, const std::string& weights) {
  const Weights day = Objective::weights_of(inst.params());
  return Objective(weights.empty() ? day : parse_weights(weights, day));
}

}  // namespace nctd::cli
