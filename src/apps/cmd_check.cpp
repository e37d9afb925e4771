// nctd check DAY: validates a day file and explains users no plan can serve.
#include <fmt/core.h>

#include "apps/commands.h"
#include "apps/travel_options.h"
#include "core/diagnose.h"
#include "core/errors.h"
#include "io/instance_json.h"

namespace nctd::cli {

Action add_check_command(CLI::App& app) {
  struct Args {
    std::string instance;
    io::LoadOptions travel;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a day file (every rule of SPEC §7; errors name the JSON path) and diagnose users that no plan\n"
      "can serve (no fitting seat in the fleet, home too far to reach the facility in time, too few seats), and\n"
      "sets of users that cannot be served together (more users than vehicles that pairwise cannot share one:\n"
      "incompatible, no vehicle seats both, or windows no order of the two meets); prints a lower bound on the\n"
      "vehicles any plan needs.\n"
      "Exit 0 when valid and nothing is provably unservable, 1 when a diagnosis was found, 2 bad input.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  add_travel_options(*cmd, args->travel);
  return [args] {
    const Instance inst = io::load_instance(args->instance, args->travel);
    int wheel = 0;
    for (int i = 1; i <= inst.num_users(); ++i) wheel += inst.wheelchair(i);
    fmt::print("{}: valid; {} users ({} wheelchair), {} vehicles, {} incompatible pairs\n", args->instance,
               inst.num_users(), wheel, inst.num_vehicles(), inst.spec().incompatible.size());
    if (inst.is_dropoff()) fmt::print("drop-off day: checked on its pick-up form (docs/DROPOFF.md)\n");
    const VehicleBound bound = vehicle_lower_bound(inst);
    if (inst.multi_trip())  // docs/PROBLEM.md, Multi-trip: the bound is on routes, K x max_trips of them
      fmt::print("routes needed: at least {} of {} ({} vehicles x {} trips; {})\n", bound.vehicles,
                 inst.num_vehicles() * inst.max_trips(), inst.num_vehicles(), inst.max_trips(), bound.reason);
    else
      fmt::print("vehicles needed: at least {} of {} ({})\n", bound.vehicles, inst.num_vehicles(), bound.reason);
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
