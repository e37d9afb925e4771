// nctd import: a day from a facility's spreadsheets (issue 14; io/roster.h):
// roster, fleet and pairs CSV files -> one instance JSON, every problem of
// every file reported at once, nothing written when there is one.
#include <fmt/core.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "apps/choice_option.h"
#include "apps/commands.h"
#include "apps/output_options.h"
#include "core/errors.h"
#include "core/instance.h"
#include "io/instance_json.h"
#include "io/roster.h"
#include "io/vrptw.h"

namespace nctd::cli {

Action add_import_command(CLI::App& app) {
  struct Args {
    io::RosterRequest request;
    std::string format = "roster";
    io::VrptwRequest vrptw;
    std::string output;
    bool quiet = false;
    std::optional<int> max_trips;  // docs/PROBLEM.md "Multi-trip": written to the day's params
    std::optional<double> turnaround;
  };
  auto args = std::make_shared<Args>();
  io::RosterRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Make a day (nctd-instance/1 JSON) from spreadsheets saved as CSV (UTF-8, with or without BOM, or with\n"
      "--encoding cp932 the Shift-JIS that Excel in Japan saves as plain \"CSV\"; a header\n"
      "row; columns in any order). Roster: id, pickup, arrive_by, task (minutes) required; lat + lng (or x + y\n"
      "in km); optional name, wheelchair (yes/no, y/n, true/false, 1/0, はい/いいえ, ○/×), seats (default 1),\n"
      "notes (free text, kept in every output), max_ride (minutes), vehicle (a fleet id the user must ride in),\n"
      "days (the weekdays or dates the user comes: mon wed fri, 月水金, 2026-12-24;2026-12-28; empty: every\n"
      "day; with --date only that day's users are kept). --direction dropoff: an afternoon roster with dropoff\n"
      "and depart_after in place of pickup and arrive_by (docs/DROPOFF.md). Times HH:MM or HH:MM:SS.\n"
      "Fleet: id, wheelchair_seats, normal_seats; optional available_from, available_until, driver (the name\n"
      "on the driver sheet). Pairs (users who must not ride together): a, b. Any other column of the roster or\n"
      "the fleet (address, phone, ...) is kept as text in the day (\"extra\") and shown on the driver sheets and\n"
      "in the CSV export; the columns kept are listed on stderr; --strict refuses them instead.\n"
      "Every problem of every file is reported at once, by file, line and column, and nothing is written then\n"
      "(exit 2). docs/IMPORT.md\n"
      "--format solomon|vrplib: a VRPTW benchmark file instead (Solomon / Gehring-Homberger text, or CVRPTW in\n"
      "VRPLIB form): customers become users c<number> with explicit windows, service times as tasks, demands as\n"
      "seats; the file's fleet; the total distance as objective. docs/VRPTW.md");
  cmd->add_option("file", r.roster, "the roster (CSV, one row per user), or the VRPTW file with --format")->required();
  cmd->add_option("--format", args->format, "roster (default), solomon or vrplib")
      ->check(CLI::IsMember({"roster", "solomon", "vrplib"}));
  cmd->add_option("--fleet", r.fleet, "roster: the vehicles (CSV: id, wheelchair_seats, normal_seats); required");
  cmd->add_option("--pairs", r.pairs, "roster: incompatible pairs (CSV: a, b)");
  cmd->add_option("--facility", r.facility, "roster: the facility's location: LAT,LNG (or X,Y in km); required");
  io::VrptwRequest& v = args->vrptw;
  add_choice(*cmd, "--distances", v.distances,
             {{"file", io::VrptwDistances::File},
              {"exact", io::VrptwDistances::Exact},
              {"dimacs", io::VrptwDistances::Dimacs}},
             "VRPTW: file (default: Solomon exact, VRPLIB its EDGE_WEIGHT_TYPE), exact, or dimacs (truncated to one "
             "decimal)");
  add_choice(
      *cmd, "--objective", v.objective,
      {{"distance", io::VrptwObjective::Distance}, {"vehicles-distance", io::VrptwObjective::VehiclesThenDistance}},
      "VRPTW: distance (default: total distance) or vehicles-distance (fewer vehicles first)");
  cmd->add_option("--vehicles", v.vehicles, "VRPTW: the fleet size (default: the file's vehicle number)")
      ->check(CLI::Range(1, 5000));
  cmd->add_option("--name", r.name, "the day's name (default: the roster file's name)");
  add_choice(
      *cmd, "--encoding", r.encoding,
      {{"utf-8", io::TextEncoding::Utf8},
       {"utf8", io::TextEncoding::Utf8},
       {"cp932", io::TextEncoding::Cp932},
       {"shift_jis", io::TextEncoding::Cp932},
       {"sjis", io::TextEncoding::Cp932}},
      "roster: the CSV files' encoding: utf-8 (default) or cp932 (also shift_jis, sjis: Windows-31J, Excel's plain "
      "\"CSV\" in Japan), converted by iconv; a file with a UTF-8 byte-order mark is read as UTF-8");
  cmd->add_flag("--strict", r.strict,
                "roster: an unknown column is an error naming it (default: kept as extra text, and listed)");
  cmd->add_option("--date", r.date,
                  "roster: the day, YYYY-MM-DD: keep only the users whose days column includes it (its weekday or "
                  "the date; an empty cell: every day); recorded in the day file");
  cmd->add_option("--max-trips", args->max_trips,
                  "roster: trips one vehicle may make this morning (params.max_trips, 1-8; default 1, the paper's; "
                  "docs/PROBLEM.md, Multi-trip)");
  cmd->add_option("--turnaround", args->turnaround,
                  "roster: minutes at the facility between a vehicle's return and its next trip (params.turnaround, "
                  "default 5)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing but errors");
  add_choice(*cmd, "--direction", r.direction, {{"pickup", Direction::Pickup}, {"dropoff", Direction::Dropoff}},
             "pickup (morning, default) or dropoff (afternoon)");
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "write the day here ('-' for stdout)")->required();
  return [args, output] {
    if (args->format != "roster") {
      for (const auto& [given, flag] :
           {std::pair{!args->request.fleet.empty(), "--fleet"}, std::pair{!args->request.pairs.empty(), "--pairs"},
            std::pair{!args->request.facility.empty(), "--facility"},
            std::pair{args->request.direction != Direction::Pickup, "--direction"},
            std::pair{args->request.strict, "--strict"}, std::pair{!args->request.date.empty(), "--date"},
            std::pair{args->request.encoding != io::TextEncoding::Utf8, "--encoding"},
            std::pair{args->max_trips.has_value(), "--max-trips"},
            std::pair{args->turnaround.has_value(), "--turnaround"}})
        if (given) throw InputError(flag, std::string(flag) + " is for a roster; a VRPTW file gives its own");
      io::VrptwRequest v = args->vrptw;
      v.path = args->request.roster;
      v.format = args->format == "solomon" ? io::VrptwFormat::Solomon : io::VrptwFormat::Vrplib;
      v.name = args->request.name;
      auto target = given_output(*output, "-o", args->output, {v.path});
      const InstanceSpec spec = io::import_vrptw(v);
      target->write(io::instance_to_json(spec).dump(2) + "\n");
      if (!target->is_stdout() && !args->quiet)
        fmt::print(stderr, "wrote {} ({} customers, {} vehicles of {} seats{})\n", target->path(), spec.users.size(),
                   spec.vehicles.size(), spec.vehicles.front().normal_seats,
                   spec.travel_minutes ? ", distances as a matrix" : "");
      return int(kExitOk);
    }
    for (const auto& [missing, flag] :
         {std::pair{args->request.fleet.empty(), "--fleet"}, std::pair{args->request.facility.empty(), "--facility"}})
      if (missing) throw InputError(flag, std::string(flag) + " is required for a roster");
    std::vector<std::string> inputs = {args->request.roster, args->request.fleet};
    if (!args->request.pairs.empty()) inputs.push_back(args->request.pairs);
    auto target = given_output(*output, "-o", args->output, inputs);  // checked before reading anything
    io::RosterImportNotes notes;
    InstanceSpec spec = io::import_roster(args->request, &notes);
    if (args->turnaround && args->max_trips.value_or(1) < 2)
      throw InputError("--turnaround", "applies between trips: give --max-trips 2 or more with it");
    if (args->max_trips || args->turnaround) {
      if (args->max_trips) spec.params.max_trips = *args->max_trips;
      if (args->turnaround) spec.params.turnaround = *args->turnaround;
      try {
        validate_spec(spec);
      } catch (const InputError& e) {  // the day was valid before: the options are what broke it
        const std::string what = e.what();
        const std::string flag = e.path() == "params.turnaround" ? "--turnaround" : "--max-trips";
        throw InputError(flag, e.path().empty() ? what : what.substr(e.path().size() + 2));
      }
    }
    target->write(io::instance_to_json(spec).dump(2) + "\n");
    if (!args->quiet)
      for (const std::string& line : notes.lines) fmt::print(stderr, "import: {}\n", line);
    if (!target->is_stdout() && !args->quiet)
      fmt::print(stderr, "wrote {} ({} users, {} vehicles, {} incompatible pairs)\n", target->path(), spec.users.size(),
                 spec.vehicles.size(), spec.incompatible.size());
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
