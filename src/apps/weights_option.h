#pragma once
// The --weights option of the commands that solve or score a plan (solve, evaluate, report, import-solution): the
// day's objective, or the given weights over the day's (core/objective.h parse_weights). Its help lists every
// weight from the one field table (core/param_fields.h).
#include <CLI/CLI.hpp>
#include <string>

#include "core/instance.h"
#include "core/objective.h"

namespace nctd::cli {

// Registers --weights on cmd, filling `into`; `purpose` starts the help, the table's weights end it.
void add_weights_option(CLI::App& cmd, std::string& into, const std::string& purpose);

// InputError("--weights", ...) for a bad key or value.
Objective objective_for(const Instance& inst, const std::string& weights);

}  // namespace nctd::cli
