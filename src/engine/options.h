#pragma once
// Method options declared once (docs/ARCHITECTURE.md point 7, after HiGHS's
// HighsOptions): name, type, bounds, default and help. The CLI builds its
// flags from these declarations, the service will read the same names from
// JSON, and every value is parsed and range-checked here, so "--threads 0",
// "--time-limit nan" or "--seed -1" is refused with the option named.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace nctd::engine {

enum class OptionType {
  Flag,     // present or not
  Integer,  // int64 in [min, max]
  Seed,     // uint64 (0 .. 2^64-1), decimal
  Number,   // finite double in [min, max]
  Path,     // non-empty file path
};

// The largest number of seconds an option takes: about 31 years, "no limit" without infinities.
inline constexpr double kMaxOptionSeconds = 1e9;

struct OptionSpec {
  std::string name;  // "time-limit" (the CLI flag is "--time-limit")
  OptionType type = OptionType::Flag;
  std::string help;
  std::string default_text;  // shown in --help ("" for flags / none)
  double min = 0, max = 0;   // Integer / Number bounds (inclusive)
  char short_name = 0;       // CLI alias, e.g. 't' for -t
};

using OptionValue = std::variant<bool, int64_t, uint64_t, double, std::string>;

// Parses text as the spec's type; InputError("--<name>", ...) when it is not
// a valid value (NaN, out of range, trailing characters, overflow, ...).
OptionValue parse_option(const OptionSpec& spec, const std::string& text);

// The options given to one solve, by name, already parsed.
class OptionValues {
 public:
  void set(const std::string& name, OptionValue value) { values_[name] = std::move(value); }
  bool given(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, OptionValue>& all() const { return values_; }

  // The given value or the fallback (typed; InternalError on a type mismatch).
  bool flag(const std::string& name) const;
  int64_t integer(const std::string& name, int64_t fallback) const;
  uint64_t seed(const std::string& name, uint64_t fallback) const;
  double number(const std::string& name, double fallback) const;
  std::string path(const std::string& name, const std::string& fallback = "") const;

 private:
  std::map<std::string, OptionValue> values_;
};

}  // namespace nctd::engine
