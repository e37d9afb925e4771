// nctd label: labelled sets for supervised learning (issue 9, SPEC §4): each
// instance of a source solved by a labeller through the engine, its best
// plan written as a visiting sequence. The work (jobs, shards, resuming,
// merging) is learn::run_labelling / merge_label_sets; this file turns flags
// into a request and prints progress. The format: docs/LABELS.md.
#include <fmt/core.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/instance_options.h"
#include "apps/stop_signals.h"
#include "core/clock.h"
#include "core/errors.h"
#include "core/limits.h"
#include "engine/registry.h"
#include "gen/generate.h"
#include "learn/labelling.h"

namespace nctd::cli {

namespace {

// The registry's option name -> the flag label uses. "seed" is the
// instances' first seed here (as in `nctd generate`), so the labeller's seed
// is --solver-seed.
std::string flag_of(const std::string& option) { return option == "seed" ? "solver-seed" : option; }

std::vector<const engine::OptionSpec*> labelling_options() {
  std::vector<const engine::OptionSpec*> out;
  for (const engine::OptionSpec& spec : engine::option_table()) {
    bool read = false;
    for (const std::string& m : learn::labeller_methods()) read = read || engine::find_method(m).reads(spec.name);
    if (read && learn::labelling_option(spec.name)) out.push_back(&spec);
  }
  return out;
}

std::string readers_of(const std::string& option) {
  std::string s;
  for (const std::string& m : learn::labeller_methods())
    if (engine::find_method(m).reads(option)) s += (s.empty() ? "" : ", ") + m;
  return s;
}

void print_progress(const learn::LabelProgress& p) {
  std::string line = fmt::format("label: {}/{} done", p.done, p.total);
  if (p.kept > 0) line += fmt::format(" ({} kept from the journal)", p.kept);
  if (p.done > p.kept)
    line += fmt::format(", {:.1f} labels/min, ETA {}", p.labels_per_minute, format_duration(p.eta_s));
  if (p.without_plan > 0) line += fmt::format(", {} without a feasible plan", p.without_plan);
  if (p.without_sequence > 0) line += fmt::format(", {} without a sequence", p.without_sequence);
  if (p.proven > 0) line += fmt::format(", {} proven optimal", p.proven);
  fmt::print(stderr, "{} [{}]\n", line, format_duration(p.seconds));
}

std::string set_counts(int records, int without_plan, int without_sequence, int proven) {
  return fmt::format("{} records, {} without a feasible plan, {} with a plan but no sequence, {} proven optimal ({})",
                     records, without_plan, without_sequence, proven,
                     records > 0 ? fmt::format("{:.1f}%", 100.0 * proven / records) : std::string("-"));
}

}  // namespace

Action add_label_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> files;
    std::string family = "maebashi-sim", output, method = "search", shard, route_order = "first-pickup";
    int users = 20, count = 0, vehicles = 0, jobs = 1;
    std::string seed = "1";  // read like solve's --seed (instance_options.h)
    double side_km = 12;
    bool merge = false, force = false, quiet = false;
    std::map<std::string, std::string> texts;  // option name -> text given
    std::map<std::string, bool> flags;         // flag option name -> given
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "label",
      "Make a labelled set for supervised learning (SPEC §4): each instance solved by a labeller, its best plan\n"
      "written as one visiting sequence (user indices 1..N, 0 closing each route; routes by their first pickup,\n"
      "then matched to the vehicles in instance order: --route-order).\n"
      "Instances: --family F -n N --count C --seed S (instance i uses seed S+i, as `nctd generate --count`),\n"
      "or instance files (FILE...). Labellers (--method): search (default; --time-limit, default 2 s, or\n"
      "--max-iterations for labels that repeat exactly), milp (the paper's labeller, warm-started; small N) and\n"
      "exact (proven optima: route enumeration + set partitioning, docs/EXACT.md; status optimal per label).\n"
      "Output: -o FILE, JSON Lines 'nctd-labels/1' (a header line, then one record per instance with the whole\n"
      "instance, the plan's routes, sequence and objective); the format is docs/LABELS.md.\n"
      "Finished records are appended to FILE.partial as they come: an interrupted run (Ctrl-C, SIGTERM, a crash)\n"
      "keeps every one, and rerunning the same command continues; FILE is written, atomically, at the end.\n"
      "--jobs J labels J instances at a time (0: one per core); --shard k/n labels only the instances with\n"
      "index % n == k-1; `nctd label --merge A B ... -o FILE` joins finished shards into the file one run makes.\n"
      "Progress (done, labels/min, ETA) on stderr. Exit 0 done, 5 interrupted (rerun to continue), 2 bad input.");
  cmd->add_option("files", args->files, "instance files (nctd-instance/1), or with --merge the label sets to merge");
  cmd->add_option("--family", args->family, std::string(gen::kFamilyNames) + " (generated instances)")
      ->capture_default_str();
  cmd->add_option("-n,--users", args->users, "users per generated instance")->capture_default_str();
  cmd->add_option("--count", args->count, "number of generated instances");
  cmd->add_option("--seed", args->seed, "seed of the first generated instance (instance i: seed + i)")
      ->capture_default_str();
  cmd->add_option("--vehicles", args->vehicles, "vehicles per generated instance (default: paper table)");
  cmd->add_option("--side-km", args->side_km, "square side for --family uniform")->capture_default_str();
  cmd->add_option("-m,--method,--labeller", args->method, "labeller: search | milp | exact")->capture_default_str();
  for (const engine::OptionSpec* spec : labelling_options()) {
    const std::string flag = flag_of(spec->name);
    std::string names = spec->short_name ? fmt::format("-{},--{}", spec->short_name, flag) : "--" + flag;
    std::string help = spec->help + " (" + readers_of(spec->name) + ")";
    if (spec->name == "seed") help = "the labeller's random seed, the same for every instance (search, milp, exact)";
    if (!spec->default_text.empty()) help += " [default: " + spec->default_text + "]";
    if (spec->type == engine::OptionType::Flag)
      cmd->add_flag(names, args->flags[spec->name], help);
    else
      cmd->add_option(names, args->texts[spec->name], help);
  }
  cmd->add_option("--route-order", args->route_order,
                  "how each sequence orders its routes: first-pickup (canonical: by the minute of each route's first "
                  "pickup, so the first user of a route is learnable) | plan-vehicles (the labeller's own vehicle "
                  "order); docs/LABELS.md")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", args->jobs, "instances labelled at a time (0: one per core; milp, exact: 1)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "k/n: label only the instances with index % n == k-1");
  cmd->add_option("-o,--output", args->output, "the label set to write (JSON Lines; journal: FILE.partial)")
      ->required();
  cmd->add_flag("--merge", args->merge, "merge the finished label sets given as FILE... into -o");
  cmd->add_flag("--force", args->force, "replace -o when it exists");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");

  return [args, cmd] {
    if (args->merge) {
      for (const char* flag : {"--family", "--users", "--count", "--seed", "--vehicles", "--side-km", "--method",
                               "--jobs", "--shard", "--route-order"})
        if (cmd->count(flag)) throw InputError(flag, "does not apply to --merge (the inputs' headers say it)");
      for (const engine::OptionSpec* spec : labelling_options())
        if (cmd->count("--" + flag_of(spec->name)))
          throw InputError("--" + flag_of(spec->name), "does not apply to --merge (the inputs' headers say it)");
      const learn::MergeSummary s = learn::merge_label_sets(args->files, args->output, args->force);
      if (!args->quiet)
        fmt::print(stderr, "label: merged {} sets into {}: {}\n", args->files.size(), args->output,
                   set_counts(s.records, s.without_plan, s.without_sequence, s.proven));
      return int(kExitOk);
    }

    learn::LabellingRequest request;
    request.method = args->method;
    const auto order = learn::parse_route_order(args->route_order);
    if (!order)
      throw InputError("--route-order", "expected first-pickup or plan-vehicles, got \"" + args->route_order + "\"");
    request.route_order = *order;
    for (const engine::OptionSpec* spec : labelling_options()) {
      const std::string flag = "--" + flag_of(spec->name);
      if (cmd->count(flag) == 0) continue;
      try {
        request.options.set(
            spec->name,
            engine::parse_option(*spec, spec->type == engine::OptionType::Flag ? "" : args->texts[spec->name]));
      } catch (const InputError& e) {  // the registry names --seed; label calls it --solver-seed
        if (flag == "--" + spec->name) throw;
        throw InputError(flag, std::string(e.what()).substr(e.path().size() + 2));
      }
    }
    if (!args->files.empty()) {
      for (const char* flag : {"--family", "--users", "--count", "--seed", "--vehicles", "--side-km"})
        if (cmd->count(flag))
          throw InputError(flag, "applies to generated instances, not to instance files given on the command line");
      request.source.kind = learn::LabelSource::Kind::Files;
      request.source.count = static_cast<int>(args->files.size());
      request.files = args->files;
    } else {
      if (!cmd->count("--count"))
        throw InputError("--count", "required for generated instances (or give instance files)");
      if (args->users < 1 || args->users > limits::kMaxUsers)
        throw InputError("-n", "must be in [1, " + std::to_string(limits::kMaxUsers) + "] users, got " +
                                   std::to_string(args->users));
      request.source.kind = learn::LabelSource::Kind::Generated;
      request.source.family = args->family;
      request.source.users = args->users;
      request.source.count = args->count;
      request.source.first_seed = parse_first_seed(args->seed, args->count);
      if (cmd->count("--vehicles")) {
        check_vehicles_option(args->vehicles, args->users);
        request.source.vehicles = args->vehicles;
      }
      if (args->family == "uniform" || cmd->count("--side-km")) request.source.side_km = args->side_km;
    }
    if (cmd->count("--shard")) request.shard = learn::parse_shard(args->shard);
    request.jobs = args->jobs;
    request.output = args->output;
    request.force = args->force;
    request.interrupt = interrupt_flag();
    if (!args->quiet) request.on_progress = print_progress;

    learn::LabellingSummary s;
    {
      StopSignals signals;  // before the workers start, so that they inherit the blocked signals
      s = learn::run_labelling(request);
    }
    const learn::LabelProgress& c = s.counts;
    if (s.interrupted) {
      fmt::print(stderr,
                 "label: interrupted: {} of {} labels are kept in {}; rerun the same command to continue "
                 "(the labels being made were discarded)\n",
                 c.done, c.total, s.journal);
      return int(kExitInterrupted);
    }
    if (!args->quiet)
      fmt::print(stderr, "label: wrote {}: {} ({} new, {} jobs, {})\n", s.output,
                 set_counts(c.done, c.without_plan, c.without_sequence, c.proven), c.done - c.kept, s.jobs,
                 format_duration(c.seconds));
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
