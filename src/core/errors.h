#pragma once
// The project's small error taxonomy (ARCHITECTURE.md point 6). Each kind maps
// to one process exit code, in one place (exit_code_for).
#include <stdexcept>
#include <string>

namespace nctd {

// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,          // success / feasible plan
  kExitInfeasible = 1,  // the plan (or result) violates a constraint
  kExitInputError = 2,  // the input was rejected; nothing was written
  kExitInternal = 3,    // a bug or an unexpected failure inside nctd
  kExitNoSolution = 4,  // a solver ran correctly but found no feasible plan
};

// Bad input: names the location (a JSON path such as "users[3].pickup", or a
// file name) and the rule that was broken.
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, const std::string& rule)
      : std::runtime_error(path.empty() ? rule : path + ": " + rule), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// An invariant of nctd itself broke.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace nctd
