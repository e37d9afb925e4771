#pragma once
// Runs the nctd binary (or any command line) the way a user's shell does, for the CLI tests: stdout and stderr
// together, the exit status, and a time bound so that a command that hangs fails its test (exit 124) instead of
// stalling it.
#include <string>

namespace nctd::testing {

struct CliRun {
  int code;         // the exit status (-1: killed by a signal)
  std::string out;  // stdout and stderr together
};

// A shell command line as given.
CliRun run_command(const std::string& command);
// `env timeout <seconds> <nctd> <args>`: env is assignments put in front ("" for none).
CliRun run_nctd(const std::string& args, int timeout_s = 60, const std::string& env = "");

}  // namespace nctd::testing
