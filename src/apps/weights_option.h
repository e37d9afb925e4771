#pragma once
// The --weights option of the commands that score a plan (evaluate, report, export, import-solution): the
// day's objective, or the given weights over the day's (core/objective.h parse_weights).
#include <string>

#include "core/instance.h"
#include "core/objective.h"

namespace nctd::cli {

// InputError("--weights", ...) for a bad key or value.
Objective objective_for(const Instance& inst, const std::string& weights);

}  // namespace nctd::cli
