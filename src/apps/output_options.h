#pragma once
// The output flags of every command (-o, and solve's --export/--export-lp)
// as io::OutputTargets: checked when the command starts, before any work.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/output_target.h"

namespace nctd::cli {

// The target `value` names when `flag` was given on the command line (also
// when it was given as an empty string, which the target refuses), nullopt
// when it was not. name is how messages call the flag ("-o").
std::optional<io::OutputTarget> given_output(const CLI::Option& flag, const std::string& name, const std::string& value,
                                             const std::vector<std::string>& inputs,
                                             io::OutputTarget::Stdout stdout_use = io::OutputTarget::Stdout::Allowed);

}  // namespace nctd::cli
