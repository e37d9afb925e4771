// nctd matrix DAY [--osrm URL] -o road.csv: a day's travel table as an
// id-keyed CSV (io/travel_table.h), from an OSRM server's `table` service or
// from the day's own times; what --travel-table reads (docs/ROAD_TIMES.md).
#include <fmt/core.h>

#include <cmath>

#include "apps/commands.h"
#include "apps/output_options.h"
#include "apps/travel_options.h"
#include "core/errors.h"
#include "io/instance_json.h"
#include "io/travel_table.h"
#include "service/osrm_client.h"

namespace nctd::cli {

Action add_matrix_command(CLI::App& app) {
  struct Args {
    std::string instance, output;
    service::OsrmRequest osrm;
    io::LoadOptions travel;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "matrix",
      "Write a day's travel table (minutes) as a CSV keyed by id: a header \"from\\to,facility,<user ids>\" and one\n"
      "labelled row per node, which --travel-table reads back in any order (and, being keyed by id, also for a day\n"
      "with fewer users, or for `replan --add` when the table has the added users' rows). With --osrm URL the\n"
      "times come from an OSRM server (GET URL/table/v1/PROFILE/<lng,lat;...>?annotations=duration, seconds\n"
      "converted to minutes; the day needs lat/lng); without it, the day's own times (SPEC §1's default, or\n"
      "--travel-table / --detour), e.g. as a template to edit. docs/ROAD_TIMES.md. Exit 0 written, 2 bad input\n"
      "or no usable answer from the server.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("--osrm", args->osrm.url, "an OSRM server's base URL, http://host[:port][/path]");
  cmd->add_option("--profile", args->osrm.profile, "OSRM profile in the request path")->capture_default_str();
  cmd->add_option("--timeout", args->osrm.timeout_s, "seconds to wait for the server")->capture_default_str();
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "the CSV to write ('-' for stdout)")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "no summary line");
  add_travel_options(*cmd, args->travel);
  return [args, cmd, output] {
    if (!(args->osrm.timeout_s > 0 && std::isfinite(args->osrm.timeout_s)))
      throw InputError("--timeout", "must be a positive number of seconds");
    const bool osrm = cmd->count("--osrm") > 0;
    if (osrm && !args->travel.travel_table.empty())
      throw InputError("--osrm", "asks the server for the times; --travel-table gives them: choose one");
    if (!osrm && (cmd->count("--profile") || cmd->count("--timeout")))
      throw InputError(cmd->count("--profile") ? "--profile" : "--timeout", "applies with --osrm only");
    const auto out = given_output(*output, "-o", args->output, {args->instance, args->travel.travel_table});
    const Instance day = io::load_instance(args->instance, args->travel);
    const TravelMatrix minutes = osrm ? service::osrm_travel_matrix(day.spec(), args->osrm) : day.travel_matrix();
    out->write(io::travel_table_csv(io::table_node_ids(day.spec()), minutes));
    if (!args->quiet && !out->is_stdout())
      fmt::print(stderr, "matrix: wrote {} ({} x {} minutes, {})\n", args->output, minutes.nodes(), minutes.nodes(),
                 osrm ? "from OSRM at " + args->osrm.url : std::string("the day's own times"));
    return 0;
  };
}

}  // namespace nctd::cli
