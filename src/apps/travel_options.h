#pragma once
// --travel-table FILE and --detour FACTOR: where a day's travel times come
// from, declared once for every command that loads a day (solve, evaluate,
// check) and passed to io::load_instance.
#include <CLI/CLI.hpp>

#include "io/instance_json.h"

namespace nctd::cli {

// Registers both options on cmd, filling `into`. A bad factor, a missing
// table file, or both options together are CLI11 errors naming the option
// (exit 2); a table's content is checked when the day is loaded.
void add_travel_options(CLI::App& cmd, io::LoadOptions& into);

}  // namespace nctd::cli
