#pragma once
// The project's small error taxonomy (docs/ARCHITECTURE.md point 6, after VROOM's
// utils/exception.h). Each error carries its process exit code and its HTTP
// status, so the CLI and the service map them the same way, in one place.
#include <stdexcept>
#include <string>

namespace nctd {

// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,           // success / feasible plan
  kExitInfeasible = 1,   // the plan (or result) violates a constraint
  kExitInputError = 2,   // the input was rejected; nothing was written
  kExitInternal = 3,     // a bug or an unexpected failure inside nctd
  kExitNoSolution = 4,   // a solver ran correctly but found no feasible plan
  kExitInterrupted = 5,  // a signal stopped the run; the best plan found so far was written
};

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  virtual int exit_code() const = 0;
  virtual int http_status() const = 0;
};

// Bad input: names the location (a JSON path such as "users[3].pickup", an
// option such as "--time-limit", or a file name) and the rule that was broken.
class InputError : public Error {
 public:
  InputError(std::string path, const std::string& rule)
      : Error(path.empty() ? rule : path + ": " + rule), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  int exit_code() const override { return kExitInputError; }
  // Well-formed but invalid (a day or plan that breaks a rule, a bad option): 422.
  int http_status() const override { return 422; }

 private:
  std::string path_;
};

// Input that is not even well-formed JSON: the position and the reason.
class SyntaxError : public InputError {
 public:
  using InputError::InputError;
  int http_status() const override { return 400; }
};

// An invariant of nctd itself broke.
class InternalError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return kExitInternal; }
  int http_status() const override { return 500; }
};

}  // namespace nctd
