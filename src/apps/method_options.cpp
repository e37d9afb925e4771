#include "apps/method_options.h"

#include <fmt/core.h>

#include <cmath>

#include "core/errors.h"
#include "engine/registry.h"

namespace nctd::cli {

using namespace nctd::engine;

namespace {

// "(search, milp)" for an option's help text.
std::string readers_of(const std::string& option) {
  std::string s;
  for (const MethodInfo& m : methods())
    if (m.reads(option)) s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

}  // namespace

std::string method_list() {
  std::string s;
  for (const MethodInfo& m : methods()) s += fmt::format("  {:<10} {}\n", m.name, m.summary);
  return s;
}

std::string default_limits() {
  std::string s;
  for (const MethodInfo& m : methods())
    if (std::isfinite(m.default_time_limit_s))
      s += fmt::format("{}{} {} s", s.empty() ? "" : ", ", m.name, m.default_time_limit_s);
  return s;
}

void add_method_flags(CLI::App& cmd, MethodFlags& f) {
  std::string names;
  for (const MethodInfo& m : methods()) names += (names.empty() ? "" : " | ") + m.name;
  cmd.add_option("-m,--method", f.method,
                 names + " [default: " + kDefaultMethod +
                     "; search on a day that prices deviation from the requested pickups, or with "
                     "--allow-unassigned]");
  for (const OptionSpec& spec : option_table()) {
    std::string flag = spec.short_name ? fmt::format("-{},--{}", spec.short_name, spec.name) : "--" + spec.name;
    std::string help = spec.help + " (" + readers_of(spec.name) + ")";
    if (!spec.default_text.empty()) help += " [default: " + spec.default_text + "]";
    if (spec.type == OptionType::Flag)
      cmd.add_flag(flag, f.flags[spec.name], help);
    else
      cmd.add_option(flag, f.texts[spec.name], help);
  }
}

SolveRequest method_request(const CLI::App& cmd, MethodFlags& f) {
  SolveRequest request;
  request.method = f.method;
  if (cmd.count("--method") > 0 && f.method.empty())
    throw InputError("--method", "empty; leave --method out for the default");
  if (!request.method.empty()) find_method(request.method);  // unknown method: exit 2 before reading anything
  for (const OptionSpec& spec : option_table()) {
    if (cmd.count("--" + spec.name) == 0 || spec.name == "warm-start") continue;
    request.options.set(spec.name, parse_option(spec, spec.type == OptionType::Flag ? "" : f.texts[spec.name]));
  }
  return request;
}

}  // namespace nctd::cli
