// nctd report DAY PLAN -o report.html, and nctd export DAY PLAN --format geojson|csv -o FILE: a plan as a
// dispatcher prints it and as other tools read it (report/html.h, report/exports.h). Both score the plan with
// the shared evaluator first, so what they show is what `evaluate` reports.
#include <fmt/core.h>

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <tuple>

#include "apps/commands.h"
#include "apps/output_options.h"
#include "apps/travel_options.h"
#include "apps/weights_option.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "core/fmt_detail.h"
#include "io/exchange.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/solution_json.h"
#include "report/exports.h"
#include "report/html.h"
#include "search/relaxation.h"

namespace nctd::cli {

namespace {

struct PlanArgs {
  std::string instance, solution, output, weights;
  io::LoadOptions travel;
};

void add_plan_arguments(CLI::App& cmd, PlanArgs& args, bool plan_required = true) {
  cmd.add_option("instance", args.instance, "day file (nctd-instance/1 JSON)")->required();
  cmd.add_option("solution", args.solution,
                 std::string("plan file (nctd-solution/1 JSON, minimal or full)") +
                     (plan_required ? "" : "; not with --format vroom or vrplib, which export the day"))
      ->required(plan_required);
  add_weights_option(cmd, args.weights,
                     "score with these objective weights, e.g. travel=1,stay=0 (as the plan was solved with; default: "
                     "the day's)");
  add_travel_options(cmd, args.travel);
}

// Checks the output, loads the day and the plan, scores it, and writes what `render` makes of them.
int write_scored(const PlanArgs& args, const CLI::Option& output,
                 const std::function<std::string(const Instance&, const Solution&, const Evaluation&)>& render) {
  const auto out = given_output(output, "-o", args.output, {args.instance, args.solution, args.travel.travel_table});
  const Instance inst = io::load_instance(args.instance, args.travel);
  const Solution sol = io::load_solution(args.solution, inst);
  const Evaluation ev = evaluate(inst, sol, objective_for(inst, args.weights));
  out->write(render(inst, sol, ev));
  return ev.feasible ? int(kExitOk) : int(kExitInfeasible);
}

// Why users are left out: the plan file's own `unassigned` entries (solve --allow-unassigned writes them), else
// worked out here (search/relaxation.h, its 5 s budget) for a plan that leaves users out without saying why.
report::ReportNotes report_notes(const Instance& inst, const Solution& sol, const std::string& plan_file) {
  report::ReportNotes notes;
  const nlohmann::json plan = io::parse_json_text(io::read_text_file(plan_file));
  // A replan's changes, each marked whether it is a call (cmd_replan.cpp writes `changes` and the `call_list`):
  // informational, so an entry not of that form is skipped.
  const char* list = plan.is_object() && plan.contains("changes") ? "changes" : "call_list";
  if (plan.is_object() && plan.contains(list) && plan[list].is_array())
    for (const nlohmann::json& c : plan[list]) {
      if (!c.is_object() || !c.contains("user") || !c["user"].is_string()) continue;
      report::Call call{c["user"].get<std::string>(), c.value("kind", std::string()), "", "", -1, -1, true};
      if (c.contains("call") && c["call"].is_boolean()) call.call = c["call"].get<bool>();
      for (const auto& [key, vehicle, time] : {std::tuple{"from", &call.was_vehicle, &call.was_time},
                                               std::tuple{"to", &call.now_vehicle, &call.now_time}}) {
        if (!c.contains(key) || !c[key].is_object()) continue;
        const nlohmann::json& end = c[key];
        if (end.contains("vehicle") && end["vehicle"].is_string()) *vehicle = end["vehicle"].get<std::string>();
        if (end.contains("time") && end["time"].is_number()) *time = end["time"].get<double>();
      }
      notes.calls.push_back(std::move(call));
    }
  if (plan.is_object() && plan.contains("unassigned") && plan["unassigned"].is_array()) {
    for (const nlohmann::json& u : plan["unassigned"]) {
      if (!u.is_object() || !u.contains("user") || !u["user"].is_string()) continue;
      report::LeftOut l{u["user"].get<std::string>(), u.value("reason", std::string()), {}};
      if (u.contains("hints") && u["hints"].is_array())
        for (const nlohmann::json& h : u["hints"])
          if (h.is_object() && h.contains("detail") && h["detail"].is_string()) l.hints.push_back(h["detail"]);
      notes.left_out.push_back(std::move(l));
    }
    if (plan.contains("unassigned_set_hint") && plan["unassigned_set_hint"].is_string())
      notes.set_hint = plan["unassigned_set_hint"].get<std::string>();
    return notes;
  }
  std::vector<bool> served(static_cast<size_t>(inst.num_nodes()), false);
  for (const Route& r : sol.routes)
    for (int u : r.users) served[static_cast<size_t>(u)] = true;
  if (std::all_of(served.begin() + 1, served.end(), [](bool b) { return b; }) || inst.is_dropoff()) return notes;
  const search::HintOutcome hints = search::relaxation_hints(inst, sol.routes);
  for (const search::UnassignedUser& u : hints.users) {
    report::LeftOut l{inst.user_id(u.user), u.reason, {}};
    for (const search::RelaxationHint& h : u.hints) l.hints.push_back(h.detail);
    notes.left_out.push_back(std::move(l));
  }
  notes.set_hint = hints.set_hint;
  return notes;
}

}  // namespace

Action add_report_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write one self-contained HTML page of a plan (works offline; print it for the drivers): the KPIs, a map of\n"
      "the routes (a colour per vehicle; squares mark wheelchair users), a timeline per vehicle, and a sheet per\n"
      "driver, one A4 page each in print: the date, vehicle and driver, a map of the route, and per stop the\n"
      "user with the roster's address, phone and other columns, wheelchair, the requested time, the promised\n"
      "pickup, when to be ready (--ready-margin), the notes and boxes to tick (picked up / absent).\n"
      "The plan is scored by the shared evaluator first; an infeasible plan is reported with its violations\n"
      "(exit 1). A partial plan (users left out, every route within the rules) is shown as PARTIAL, each user\n"
      "left out with the reason and what one change would admit them (from the plan file's `unassigned`, as\n"
      "solve --allow-unassigned writes it, else worked out here), one change for them all where one exists,\n"
      "and on the map. Exit 0 feasible, 1 infeasible or partial, 2 bad input.");
  add_plan_arguments(*cmd, *args);
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "the HTML file to write ('-' for stdout)");
  output->required();
  auto sheet = std::make_shared<report::SheetOptions>();
  cmd->add_option("--ready-margin", sheet->ready_margin,
                  "minutes before the promised pickup that the sheets ask users to be ready at the door (never\n"
                  "before their window opens; 0: the promised time itself)")
      ->default_val(sheet->ready_margin);
  return [args, output, sheet] {
    // (CLI11's Range lets NaN through.)
    if (!(sheet->ready_margin >= 0 && sheet->ready_margin <= 60))
      throw InputError("--ready-margin", "must be minutes in [0, 60], got " + detail::fmtnum(sheet->ready_margin));
    return write_scored(*args, *output, [&](const Instance& inst, const Solution& sol, const Evaluation& ev) {
      return report::html_report(inst, sol, ev, report_notes(inst, sol, args->solution), *sheet);
    });
  };
}

Action add_export_command(CLI::App& app) {
  struct Args : PlanArgs {
    std::string format;
    bool lossy = false, excel = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a plan for other tools: --format geojson (RFC 7946: the facility and each stop as Points with their\n"
      "properties, each route as a LineString facility -> homes -> facility; needs lat/lng) or --format csv (one\n"
      "row per stop: " +
          std::string(report::kScheduleCsvHeader) +
          ";\n"
          "unassigned users as rows without a vehicle). Exit 0 feasible, 1 infeasible (still written), 2 bad input.\n"
          "Or the day itself, without a plan, for other routing tools: --format vroom (VROOM's input JSON: jobs,\n"
          "vehicles, the travel matrix in seconds) or --format vrplib (CVRPTW in LKH-3's layout, which `nctd import\n"
          "--format vrplib` reads back, with the travel minutes as an explicit matrix). A day with rules the format "
          "cannot hold\n"
          "(incompatible pairs, the visiting restriction, different arrive_by, ride limits; VRPLIB also\n"
          "wheelchairs, a mixed fleet) is refused, naming them, unless --lossy. Neither holds nctd's objective:\n"
          "score their plans with `nctd import-solution --vroom` or `nctd evaluate`. docs/VRPTW.md (Exchange)");
  add_plan_arguments(*cmd, *args, /*plan_required=*/false);
  cmd->add_option("--format", args->format, "geojson, csv (a plan), vroom or vrplib (the day)")
      ->required()
      ->check(CLI::IsMember({"geojson", "csv", "vroom", "vrplib"}));
  cmd->add_flag("--excel", args->excel,
                "csv: begin with a UTF-8 byte-order mark and end lines with CR LF, so that Excel (a Japanese "
                "Windows included) opens names and addresses correctly instead of guessing Shift_JIS");
  cmd->add_flag("--lossy", args->lossy,
                "vroom, vrplib: write the day without the rules the format cannot hold (listed on stderr)");
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "the file to write ('-' for stdout)");
  output->required();
  return [args, output] {
    const bool day_format = args->format == "vroom" || args->format == "vrplib";
    if (day_format) {
      if (!args->solution.empty())
        throw InputError("solution", "--format " + args->format + " exports the day; give no plan file");
      if (!args->weights.empty()) throw InputError("--weights", "does not apply to --format " + args->format);
      const auto out = given_output(*output, "-o", args->output, {args->instance, args->travel.travel_table});
      const Instance inst = io::load_instance(args->instance, args->travel);
      const io::ExchangeFormat f = args->format == "vroom" ? io::ExchangeFormat::Vroom : io::ExchangeFormat::Vrplib;
      const std::string text =
          f == io::ExchangeFormat::Vroom ? io::vroom_input_json(inst, args->lossy) : io::vrplib_text(inst, args->lossy);
      out->write(text);
      for (const std::string& left : io::export_limits(inst, f))
        fmt::print(stderr, "nctd: note: left out of the {} file: {}\n", args->format, left);
      for (const std::string& note : io::export_notes(inst, f)) fmt::print(stderr, "nctd: note: {}\n", note);
      return int(kExitOk);
    }
    if (args->lossy) throw InputError("--lossy", "applies to --format vroom or vrplib");
    if (args->excel && args->format != "csv") throw InputError("--excel", "applies to --format csv");
    if (args->solution.empty()) throw InputError("solution", "--format " + args->format + " needs a plan file");
    return write_scored(*args, *output, [&](const Instance& inst, const Solution&, const Evaluation& ev) {
      if (args->format == "geojson") return report::geojson_export(inst, ev);
      const std::string csv = report::schedule_csv(inst, ev);
      if (!args->excel) return csv;
      std::string excel = "\xEF\xBB\xBF";  // UTF-8 byte-order mark
      for (char c : csv) excel += c == '\n' ? std::string("\r\n") : std::string(1, c);
      return excel;
    });
  };
}

}  // namespace nctd::cli
