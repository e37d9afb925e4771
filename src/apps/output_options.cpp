#include "apps/output_options.h"

namespace nctd::cli {

std::optional<io::OutputTarget> given_output(const CLI::Option& flag, const std::string& name, const std::string& value,
                                             const std::vector<std::string>& inputs,
                                             io::OutputTarget::Stdout stdout_use) {
  if (flag.count() == 0) return std::nullopt;
  return io::OutputTarget(name, value, inputs, stdout_use);
}

}  // namespace nctd::cli
