// nctd check DAY: validates a day file and explains users no plan can serve.
#include <fmt/core.h>

#include "apps/commands.h"
#include "core/diagnose.h"
#include "core/errors.h"
#include "io/instance_json.h"

namespace nctd::cli {

Action add_check_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a day file (every rule of SPEC §7; errors name the JSON path) and diagnose users that no plan\n"
      "can serve (no fitting seat in the fleet, home too far to reach the facility in time, too few seats).\n"
      "Exit 0 when valid and nothing is provably unservable, 1 when a diagnosis was found, 2 bad input.");
  cmd->add_option("instance", *path, "day file (nctd-instance/1 JSON)")->required();
  return [path] {
    const Instance inst = io::load_instance(*path);
    int wheel = 0;
    for (int i = 1; i <= inst.num_users(); ++i) wheel += inst.wheelchair(i);
    fmt::print("{}: valid; {} users ({} wheelchair), {} vehicles, {} incompatible pairs\n", *path, inst.num_users(),
               wheel, inst.num_vehicles(), inst.spec().incompatible.size());
    const auto found = diagnose(inst);
    if (found.empty()) {
      fmt::print("no user is provably unservable (this does not prove a feasible plan exists; `nctd solve` does)\n");
      return int(kExitOk);
    }
    fmt::print("{} problem{} no plan can overcome:\n", found.size(), found.size() == 1 ? "" : "s");
    for (const auto& d : found) fmt::print("  {:<22} {}\n", d.kind, d.message);
    return int(kExitInfeasible);
  };
}

}  // namespace nctd::cli
