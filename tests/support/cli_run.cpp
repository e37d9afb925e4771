#include "support/cli_run.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <stdexcept>

namespace nctd::testing {

CliRun run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed: " + command);
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

CliRun run_nctd(const std::string& args, int timeout_s, const std::string& env) {
  return run_command(env + (env.empty() ? "" : " ") + "timeout " + std::to_string(timeout_s) + " " +
                     std::string(NCTD_BINARY) + " " + args);
}

}  // namespace nctd::testing
