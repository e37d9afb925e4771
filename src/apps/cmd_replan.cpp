// nctd replan DAY PLAN --now 08:20 [--cancel u07] [--add u21.json]: the
// morning changed; keep what is under way, re-plan the rest with few
// changes (engine/replan.h), list what changed.
#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/method_options.h"
#include "apps/output_options.h"
#include "apps/plan_output.h"
#include "apps/stop_signals.h"
#include "apps/travel_options.h"
#include "core/clock.h"
#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "engine/plan_json.h"
#include "engine/replan.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/solution_json.h"
#include "io/travel_table.h"

namespace nctd::cli {

namespace {

std::string change_line(const engine::PlanChange& c) {
  auto at = [](const std::string& vehicle, double t) { return vehicle + " " + format_clock(t, true); };
  if (c.kind == "cancelled") return fmt::format("  cancelled  {:<10} was {}", c.user, at(c.from_vehicle, c.from_time));
  if (c.kind == "added") return fmt::format("  added      {:<10} {}", c.user, at(c.to_vehicle, c.to_time));
  return fmt::format("  {:<10} {:<10} {} -> {}", c.kind, c.user, at(c.from_vehicle, c.from_time),
                     at(c.to_vehicle, c.to_time));
}

}  // namespace

Action add_replan_command(CLI::App& app) {
  struct Args {
    std::string instance, plan, output, day_out, now;
    std::vector<std::string> cancel, add;
    double min_gain_pct = 2, change_cost = 0.5, call_minutes = 5;
    int max_changes = -1;
    bool quiet = false;
    io::LoadOptions travel;
    MethodFlags method;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "replan",
      "Re-plan the rest of a day that has begun. Routes whose vehicle has left the facility by --now are kept\n"
      "as they are (locked, their times held); --cancel takes a user off (one not reached yet, even on a route\n"
      "under way); --add brings new users (a JSON file: one user, an array, or {\"users\": [...]}, in the day's\n"
      "form). The other routes are kept as they were with the added users inserted where they cost least,\n"
      "unless re-optimising them with --method (warm-started, the routes under way locked) is worth its\n"
      "changes: its routes first get back the vehicles their users had (a route moved whole to another car is\n"
      "no change), then it must save at least --min-gain percent of the objective and --change-cost per extra\n"
      "user to call, and call at most --max-changes users. Every user not under way is reached no earlier than\n"
      "a vehicle leaving at --now can. Prints what changed (cancelled, added, moved to another vehicle, retimed\n"
      "by half a minute or more), the call list (moved, added, or retimed by --call-minutes or more: who, old and\n"
      "new time) and the plan; -o writes it (every route with its times, the changes and call list),\n"
      "--day-out the new day it is for. Exit 0 feasible, 2 bad input (a user no vehicle can still reach, one\n"
      "already picked up or on board, an unknown id, or no plan found that serves everybody from --now on).");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("plan", args->plan, "the plan being driven (nctd-solution/1 JSON)")->required();
  cmd->add_option("--now", args->now, "the time now, HH:MM (or minutes)")->required();
  cmd->add_option("--cancel", args->cancel, "user id to take off the day (repeat, or comma-separated)")->delimiter(',');
  cmd->add_option("--add", args->add, "JSON file of users to add (repeat for several files)")->check(CLI::ExistingFile);
  cmd->add_option("--min-gain", args->min_gain_pct,
                  "percent the re-optimised plan must save over keeping the routes to replace them")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--change-cost", args->change_cost,
                  "objective units (minutes of OT) the re-optimised plan must save per extra user to call")
      ->capture_default_str();
  cmd->add_option("--max-changes", args->max_changes,
                  "keep the routes unless the re-optimised plan calls at most this many users (default: no cap)");
  cmd->add_option("--call-minutes", args->call_minutes,
                  "a pickup moved by this many minutes or more is a call (and a change)")
      ->capture_default_str();
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "write the new plan's JSON here ('-': stdout)");
  CLI::Option* day_out =
      cmd->add_option("--day-out", args->day_out, "write the new day here (needed with --cancel or --add)");
  cmd->add_flag("-q,--quiet", args->quiet, "print neither the changes nor the schedule");
  add_travel_options(*cmd, args->travel);
  add_method_flags(*cmd, args->method);
  return [args, cmd, output, day_out] {
    engine::ReplanRequest request;
    request.solve = method_request(*cmd, args->method);
    if (cmd->count("--warm-start")) throw InputError("--warm-start", "replan warm-starts from the plan it is given");
    const std::optional<double> now = parse_clock(args->now, true);
    if (now) {
      request.now = *now;
    } else {
      try {
        size_t used = 0;
        request.now = std::stod(args->now, &used);
        if (used != args->now.size() || !(request.now >= 0)) throw std::invalid_argument("");
      } catch (const std::logic_error&) {
        throw InputError("--now", "expected HH:MM or minutes, got \"" + args->now + "\"");
      }
      if (!(request.now <= limits::kMaxMinutes)) throw InputError("--now", limits::above_max_minutes(args->now));
    }
    // (CLI11's Range lets NaN through.)
    if (!(args->min_gain_pct >= 0 && args->min_gain_pct <= 100))
      throw InputError("--min-gain", "must be a percent in [0, 100], got " + detail::fmtnum(args->min_gain_pct));
    request.min_gain = args->min_gain_pct / 100;
    if (!(args->change_cost >= 0 && std::isfinite(args->change_cost)))
      throw InputError("--change-cost", "must be 0 or more, got " + detail::fmtnum(args->change_cost));
    request.change_cost = args->change_cost;
    if (cmd->count("--max-changes")) {
      if (args->max_changes < 0) throw InputError("--max-changes", "must be 0 or more");
      request.max_changes = args->max_changes;
    }
    if (!(args->call_minutes >= 0 && std::isfinite(args->call_minutes)))
      throw InputError("--call-minutes", "must be 0 or more, got " + detail::fmtnum(args->call_minutes));
    request.call_minutes = args->call_minutes;
    request.cancel = args->cancel;
    const std::vector<std::string> inputs = {args->instance, args->plan, args->travel.travel_table};
    std::vector<std::string> all_inputs = inputs;
    all_inputs.insert(all_inputs.end(), args->add.begin(), args->add.end());
    const auto json_out = given_output(*output, "-o", args->output, all_inputs);
    const auto day_target =
        given_output(*day_out, "--day-out", args->day_out, all_inputs, io::OutputTarget::Stdout::Refused);
    if ((!args->cancel.empty() || !args->add.empty()) && !day_target)
      throw InputError("--day-out", "required with --cancel or --add: the new plan is for the changed day");
    std::vector<const io::OutputTarget*> targets;
    if (json_out) targets.push_back(&*json_out);
    if (day_target) targets.push_back(&*day_target);
    io::require_distinct(targets);

    const Instance day = io::load_instance(args->instance, args->travel);
    const Solution plan = io::load_solution(args->plan, day);
    for (const std::string& path : args->add) {
      try {
        for (UserSpec& u :
             io::parse_users(io::parse_json_text(io::read_text_file(path)), day.direction(), day.coords()))
          request.add.push_back(std::move(u));
      } catch (const InputError& e) {
        throw io::in_file(e, path);
      }
    }
    if (!args->travel.travel_table.empty() && !request.add.empty()) {
      const std::string table = args->travel.travel_table;
      request.new_day_travel = [table](const InstanceSpec& new_day) {
        return io::load_travel_table(table, io::table_node_ids(new_day));
      };
    }
    request.solve.interrupt = interrupt_flag();
    engine::ReplanResult result;
    {
      StopSignals signals;
      result = engine::replan(day, plan, request);
    }
    const Instance& new_day = *result.day;
    nlohmann::json j = io::solution_to_json(new_day, result.plan, result.evaluation);
    j["changes"] = engine::changes_json(result.changes);
    std::vector<engine::PlanChange> calls;
    for (const engine::PlanChange& c : result.changes)
      if (c.call) calls.push_back(c);
    j["call_list"] = engine::changes_json(calls);
    if (day_target) day_target->write(io::instance_to_json(new_day.spec()).dump(2) + "\n");
    if (json_out) json_out->write(j.dump(2) + "\n");
    if (!args->quiet) {
      std::FILE* out = json_out && json_out->is_stdout() ? stderr : stdout;
      fmt::print(out, "replan at {}: {} route{} under way kept; {} user{} unchanged; {} change{}{}\n",
                 format_clock(request.now, true), result.routes_under_way, result.routes_under_way == 1 ? "" : "s",
                 result.users_kept, result.users_kept == 1 ? "" : "s", result.changes.size(),
                 result.changes.size() == 1 ? "" : "s", result.changes.empty() ? "" : ":");
      for (const engine::PlanChange& c : result.changes) fmt::print(out, "{}\n", change_line(c));
      fmt::print(out, "calls to make: {}{}\n", calls.size(), calls.empty() ? "" : " (user: was -> now)");
      for (const engine::PlanChange& c : calls) fmt::print(out, "{}\n", change_line(c));
      for (const std::string& note : result.notes) fmt::print(out, "note: {}\n", note);
      print_plan(out, new_day, result.plan, result.evaluation);
    }
    return plan_exit_code(result.evaluation);
  };
}

}  // namespace nctd::cli
