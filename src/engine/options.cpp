#include "engine/options.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"
#include "core/fmt_detail.h"

namespace nctd::engine {

namespace {

std::string bounds_text(const OptionSpec& s) {
  auto shown = [](double v) {  // fmtnum keeps three decimals: small bounds would read as 0
    if (std::isinf(v)) return std::string("inf");
    if (v != 0 && std::fabs(v) < 1e-3) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      return std::string(buf);
    }
    return detail::fmtnum(v);
  };
  return "[" + shown(s.min) + ", " + shown(s.max) + "]";
}

}  // namespace

OptionValue parse_option(const OptionSpec& spec, const std::string& text) {
  const std::string flag = "--" + spec.name;
  switch (spec.type) {
    case OptionType::Flag:
      return true;
    case OptionType::Path:
      if (text.empty()) throw InputError(flag, "expected a file path, got an empty string");
      return text;
    case OptionType::Seed: {
      uint64_t v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
        throw InputError(flag, "expected an integer in [0, 18446744073709551615], got \"" + text + "\"");
      return v;
    }
    case OptionType::Integer: {
      int64_t v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      // Compared as integers: as doubles, 4e18 + 1 would pass a bound of 4e18.
      const auto lo = static_cast<int64_t>(std::ceil(spec.min)), hi = static_cast<int64_t>(std::floor(spec.max));
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi)
        throw InputError(flag, "expected an integer in " + bounds_text(spec) + ", got \"" + text + "\"");
      return v;
    }
    case OptionType::Number: {
      char* end = nullptr;
      errno = 0;
      // Decimal only: strtod would also take hexadecimal ("0x10"), leading
      // blanks, "inf" and "nan".
      const bool decimal = !text.empty() && text.find_first_not_of("0123456789+-.eE") == std::string::npos;
      const double v = decimal ? std::strtod(text.c_str(), &end) : NAN;
      if (!decimal || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < spec.min || v > spec.max)
        throw InputError(flag, "expected a finite number in " + bounds_text(spec) + ", got \"" + text + "\"");
      return v;
    }
  }
  throw InternalError("parse_option: unknown option type");
}

namespace {

template <class T>
const T* get(const std::map<std::string, OptionValue>& m, const std::string& name) {
  const auto it = m.find(name);
  if (it == m.end()) return nullptr;
  if (const T* v = std::get_if<T>(&it->second)) return v;
  throw InternalError("option " + name + " holds a value of another type");
}

}  // namespace

bool OptionValues::flag(const std::string& name) const {
  const bool* v = get<bool>(values_, name);
  return v && *v;
}
int64_t OptionValues::integer(const std::string& name, int64_t fallback) const {
  const int64_t* v = get<int64_t>(values_, name);
  return v ? *v : fallback;
}
uint64_t OptionValues::seed(const std::string& name, uint64_t fallback) const {
  const uint64_t* v = get<uint64_t>(values_, name);
  return v ? *v : fallback;
}
double OptionValues::number(const std::string& name, double fallback) const {
  const double* v = get<double>(values_, name);
  return v ? *v : fallback;
}
std::string OptionValues::path(const std::string& name, const std::string& fallback) const {
  const std::string* v = get<std::string>(values_, name);
  return v ? *v : fallback;
}

}  // namespace nctd::engine
