#pragma once
// The method flags of `nctd solve` and `nctd replan`: --method and every
// option of the registry's table (engine/registry.h), declared once there
// and turned into flags here, so a new method or option needs no CLI edit.
#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "engine/solve.h"

namespace nctd::cli {

struct MethodFlags {
  std::string method;                        // empty: the default (engine::resolved_method)
  std::map<std::string, std::string> texts;  // option name -> text given
  std::map<std::string, bool> flags;         // flag option name -> given
};

// "  search     one-line summary\n" per method, for --help.
std::string method_list();
// "search 2 s, milp 300 s": the methods' default time limits, for --help.
std::string default_limits();

// Adds -m/--method and one flag per registry option to cmd.
void add_method_flags(CLI::App& cmd, MethodFlags& flags);

// The request the given flags describe (method and options; --warm-start is
// left to the caller, which must read its file against the day). InputError
// for an unknown method or a bad option value.
engine::SolveRequest method_request(const CLI::App& cmd, MethodFlags& flags);

}  // namespace nctd::cli
