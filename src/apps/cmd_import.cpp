// nctd import: a day from a facility's spreadsheets (issue 14; io/roster.h):
// roster, fleet and pairs CSV files -> one instance JSON, every problem of
// every file reported at once, nothing written when there is one.
#include <fmt/core.h>

#include <map>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/output_options.h"
#include "core/errors.h"
#include "io/instance_json.h"
#include "io/roster.h"

namespace nctd::cli {

Action add_import_command(CLI::App& app) {
  struct Args {
    io::RosterRequest request;
    std::string output;
  };
  auto args = std::make_shared<Args>();
  io::RosterRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Make a day (nctd-instance/1 JSON) from spreadsheets saved as CSV (UTF-8, with or without BOM; a header\n"
      "row; columns in any order). Roster: id, pickup, arrive_by, task (minutes) required; lat + lng (or x + y\n"
      "in km); optional name, wheelchair (yes/no), seats (default 1), notes (free text, kept in every output),\n"
      "max_ride (minutes), vehicle (a fleet id the user must ride in). --direction dropoff: an afternoon roster\n"
      "with dropoff and depart_after in place of pickup and arrive_by (docs/DROPOFF.md).\n"
      "Times HH:MM or HH:MM:SS. Fleet: id, wheelchair_seats, normal_seats. Pairs (users who must not ride\n"
      "together): a, b. Every problem of every file is reported at once, by file, line and column, and nothing\n"
      "is written then (exit 2). docs/IMPORT.md");
  cmd->add_option("roster", r.roster, "the users, one row each (CSV)")->required();
  cmd->add_option("--fleet", r.fleet, "the vehicles (CSV: id, wheelchair_seats, normal_seats)")->required();
  cmd->add_option("--pairs", r.pairs, "incompatible pairs (CSV: a, b)");
  cmd->add_option("--facility", r.facility, "the facility's location: LAT,LNG (or X,Y for a roster in km)")->required();
  cmd->add_option("--name", r.name, "the day's name (default: the roster file's name)");
  cmd->add_option("--direction", r.direction, "pickup (morning, default) or dropoff (afternoon)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Direction>{{"pickup", Direction::Pickup}, {"dropoff", Direction::Dropoff}}));
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "write the day here ('-' for stdout)")->required();
  return [args, output] {
    std::vector<std::string> inputs = {args->request.roster, args->request.fleet};
    if (!args->request.pairs.empty()) inputs.push_back(args->request.pairs);
    auto target = given_output(*output, "-o", args->output, inputs);  // checked before reading anything
    const InstanceSpec spec = io::import_roster(args->request);
    target->write(io::instance_to_json(spec).dump(2) + "\n");
    if (!target->is_stdout())
      fmt::print(stderr, "wrote {} ({} users, {} vehicles, {} incompatible pairs)\n", target->path(), spec.users.size(),
                 spec.vehicles.size(), spec.incompatible.size());
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
