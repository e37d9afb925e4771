// nctd experiment: the paper's evaluation as one command (issue 13). Runs a
// campaign's cells (experiment/runner.h) into its SQLite database, merges
// shard databases, and prints the tables (experiment/report.h).
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/stop_signals.h"
#include "core/clock.h"
#include "core/errors.h"
#include "experiment/best_known.h"
#include "experiment/dry_run.h"
#include "experiment/paper_tables.h"
#include "experiment/plots.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "experiment/store.h"
#include "io/files.h"

namespace nctd::cli {

Action add_experiment_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string db, shard, merge, csv, svg, report_db, bks, gap_csv, layout = "sets", latex;
    int jobs = 1;
    bool force = false, quiet = false, dry_run = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "Run an evaluation campaign (a nctd-experiment/1 JSON config, e.g. experiments/paper-small.json): every\n"
      "(method, instance, run) cell solved through the engine, re-scored by the evaluator and stored in one\n"
      "SQLite file as it finishes (--db, default NAME.db), with the machine, the nctd commit and the full\n"
      "options. Rerun the same command to resume (finished cells are kept, none is duplicated); --shard k/n runs\n"
      "a disjoint share (a Slurm job array: scripts/slurm-experiment.sh), --merge OUT DB... joins shards.\n"
      "--dry-run prints the cells (per method, and how many --db holds finished) and a time estimate, and writes\n"
      "nothing. `nctd experiment report DB` prints the paper's columns (markdown; --csv FILE; --layout paper:\n"
      "the paper's tables, --latex FILE). docs/EXPERIMENTS.md\n"
      "Exit 0 done, 5 interrupted (rerun to continue), 2 bad input.");
  cmd->add_option("inputs", args->inputs, "the config (or, with --merge, the shard databases)");
  cmd->add_option("--db", args->db, "the campaign database (default: the config's name + .db)");
  cmd->add_option("-j,--jobs", args->jobs, "cells solved at once (0: one per core; MILP cells run one at a time)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "solve only shard k of n (cells with index % n == k - 1)");
  cmd->add_option("--merge", args->merge, "write the union of the given shard databases to this file");
  cmd->add_flag("--force", args->force, "with --merge: replace an existing output");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->add_flag("--dry-run", args->dry_run,
                "print the cells per method and in all (and how many --db holds finished) and a time estimate "
                "(time limits, else the database's finished cells, else unknown), with --jobs; solve and write "
                "nothing");
  CLI::App* report = cmd->add_subcommand(
      "report", "Print a campaign database's tables (markdown on stdout; --layout sets, the default, or paper)");
  report->add_option("db", args->report_db, "the campaign database")->required();
  report->add_option("--csv", args->csv, "also write the per-set table (layout sets) as CSV to this file");
  report
      ->add_option("--layout", args->layout,
                   "sets (default): a row per test set and method; paper: the paper's tables (Tables \"results\", "
                   "\"iter_process\", \"difembed\"): a block of rows per N, a row per method in the config's order, "
                   "a column group per region (Gunma = maebashi-sim, Osaka = sakai-sim, else the family or set label)")
      ->capture_default_str();
  report->add_option(
      "--latex", args->latex,
      "with --layout paper: also write its tables as LaTeX tabulars (\\usepackage{multirow}) to this file");
  report->add_option("--svg", args->svg,
                     "write the figures into this directory: anytime-SET.svg (objective / best known vs seconds, "
                     "per method) and viol.svg");
  report->add_option("--bks", args->bks,
                     "a best-known CSV (set,instance,vehicles,bks,convention): print each plan's total distance and "
                     "vehicles against it (default: the config's \"bks\", if it names one; docs/VRPTW.md)");
  report->add_option("--gap-csv", args->gap_csv, "also write the best-known table as CSV to this file");

  return [args, report] {
    if (report->parsed()) {
      const experiment::ReportLayout layout = experiment::parse_layout(args->layout);
      if (!args->latex.empty() && layout != experiment::ReportLayout::Paper)
        throw InputError("--latex", "writes the paper's tables: add --layout paper");
      const experiment::Store store(args->report_db);
      const std::vector<experiment::ReportRow> rows = experiment::report_rows(store.rows());
      const std::vector<experiment::IterationRow> iterations = experiment::iteration_rows(store.rows());
      const std::vector<experiment::EmbeddingRow> widths = experiment::embedding_rows(store.rows());
      if (layout == experiment::ReportLayout::Paper) {
        const experiment::PaperTables tables = experiment::paper_tables(store.config(), rows, iterations, widths);
        fmt::print("{}", experiment::paper_markdown(tables));
        if (!args->latex.empty()) io::write_text_file_atomic(args->latex, experiment::paper_latex(tables));
      } else {
        fmt::print("{}", experiment::report_markdown(rows));
        if (!iterations.empty())
          fmt::print("\nAlgorithm 1's iterations:\n\n{}", experiment::iteration_markdown(iterations));
        if (!widths.empty())
          fmt::print("\nThe learned dispatcher by embedding width:\n\n{}", experiment::embedding_markdown(widths));
      }
      if (!args->csv.empty()) io::write_text_file_atomic(args->csv, experiment::report_csv(rows));
      std::string bks = args->bks;
      if (bks.empty() && store.config().contains("bks")) bks = store.config()["bks"].get<std::string>();
      if (!args->gap_csv.empty() && bks.empty())
        throw InputError("--gap-csv", "needs a best-known CSV (--bks, or the config's \"bks\")");
      if (!bks.empty()) {
        const experiment::GapTable gaps = experiment::gap_table(store.rows(), experiment::read_best_known(bks));
        fmt::print("\nAgainst the best-known values of {}:\n\n{}", bks, experiment::gap_markdown(gaps));
        if (!args->gap_csv.empty()) io::write_text_file_atomic(args->gap_csv, experiment::gap_csv(gaps));
      }
      if (!args->svg.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(args->svg, ec);
        if (ec) throw InputError("--svg", "cannot create " + args->svg + ": " + ec.message());
        const std::vector<experiment::CellRow> cells = store.rows();
        std::vector<std::string> sets;
        for (const experiment::ReportRow& r : rows)
          if (std::find(sets.begin(), sets.end(), r.set) == sets.end()) sets.push_back(r.set);
        for (const std::string& set : sets)
          io::write_text_file_atomic(args->svg + "/anytime-" + set + ".svg", experiment::anytime_svg(cells, set));
        io::write_text_file_atomic(args->svg + "/viol.svg", experiment::viol_svg(rows));
      }
      return int(kExitOk);
    }
    if (!args->merge.empty()) {
      if (args->inputs.empty()) throw InputError("--merge", "give the shard databases to merge");
      if (args->dry_run) throw InputError("--dry-run", "applies to running a config, not to --merge");
      const int cells = experiment::merge_stores(args->inputs, args->merge, args->force);
      if (!args->quiet) fmt::print(stderr, "experiment: merged {} cells into {}\n", cells, args->merge);
      return int(kExitOk);
    }
    if (args->inputs.size() != 1) throw InputError("config", "give one campaign config (or --merge OUT DB...)");
    if (args->force) throw InputError("--force", "applies to --merge only");
    experiment::RunRequest req;
    req.config_path = args->inputs.front();
    req.database = args->db;
    req.jobs = args->jobs;
    if (!args->shard.empty()) req.shard = parse_shard(args->shard);
    if (args->dry_run) {
      fmt::print("{}", experiment::dry_run_text(experiment::dry_run(req)));
      return int(kExitOk);
    }
    if (!args->quiet)
      req.on_progress = [](const experiment::RunProgress& p) {
        fmt::print(stderr, "experiment: {}/{} cells ({} kept from earlier runs), {}{}\n", p.done, p.total, p.kept,
                   format_duration(p.seconds), p.eta_s >= 0 ? ", ETA " + format_duration(p.eta_s) : std::string());
      };
    experiment::RunSummary s;
    {
      StopSignals signals;
      req.interrupt = interrupt_flag();
      s = experiment::run_experiment(req);
    }
    if (!args->quiet)
      fmt::print(stderr, "experiment: {} ({} of {} cells){}\n", s.database, s.counts.done, s.counts.total,
                 s.interrupted ? "; interrupted, rerun to continue" : "");
    return s.interrupted ? int(kExitInterrupted) : int(kExitOk);
  };
}

}  // namespace nctd::cli
