#include "experiment/dry_run.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/clock.h"
#include "core/errors.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "experiment/store.h"

namespace nctd::experiment {

DryRun dry_run(const RunRequest& req) {
  const Config config = read_config(req.config_path);
  DryRun plan;
  plan.jobs = resolve_jobs(req.jobs);
  plan.database = database_path(req, config);
  const std::vector<CampaignInstance> instances = load_instances(config);
  const std::vector<Cell> all = enumerate_cells(config, static_cast<int>(instances.size()));

  // The database as it is, when there: opened only to read (a rerun's checks, as run_experiment makes them).
  std::set<CellKey> finished;
  std::map<std::string, std::pair<double, int>> measured;  // method label -> seconds, cells
  std::error_code ec;
  plan.database_exists = std::filesystem::exists(plan.database, ec);
  if (plan.database_exists) {
    const Store store(plan.database);
    const std::string diff = first_difference(store.config(), config.canonical);
    if (!diff.empty())
      throw InputError(plan.database, "holds a campaign with another configuration (first difference: " + diff +
                                          "); use another database file");
    finished = store.finished();
    for (const CellRow& c : store.rows()) {
      measured[c.method].first += c.seconds;
      ++measured[c.method].second;
    }
  }

  for (const MethodEntry& m : config.methods) {
    DryRunMethod d;
    d.label = m.label;
    d.method = m.method;
    d.exclusive = engine::find_method(m.method).cbc_exclusive;
    const double limit = engine::effective_time_limit(m.method, m.options);
    if (std::isfinite(limit)) {
      d.seconds_per_cell = limit;
      d.basis = m.options.given("time-limit") ? "time limit" : "the method's default time limit";
      if (measured.count(m.label))  // shown beside it: the limit is an upper bound, often far above
        d.basis += fmt::format(" (finished cells: {:.3f} s on average)",
                               measured.at(m.label).first / measured.at(m.label).second);
    } else if (measured.count(m.label)) {
      const auto [seconds, cells] = measured.at(m.label);
      d.seconds_per_cell = seconds / cells;
      d.basis = fmt::format("mean of {} finished cell{}", cells, cells == 1 ? "" : "s");
    } else {
      d.basis = "no time limit, no finished cell";
    }
    plan.methods.push_back(d);
  }
  for (const Cell& c : all) {
    if (req.shard && !req.shard->holds(c.index)) continue;
    DryRunMethod& d = plan.methods[static_cast<size_t>(c.method)];
    ++d.cells;
    ++plan.cells;
    if (finished.count({d.label, instances[static_cast<size_t>(c.instance)].name, c.run})) {
      ++d.finished;
      ++plan.finished;
    }
  }
  double exclusive = 0, other = 0;
  for (const DryRunMethod& d : plan.methods) {
    const int left = d.cells - d.finished;
    if (left == 0) continue;
    if (!d.seconds_per_cell) {
      plan.unknown.push_back(d.label);
      continue;
    }
    (d.exclusive ? exclusive : other) += left * *d.seconds_per_cell;
  }
  plan.known_seconds = std::max(exclusive, (exclusive + other) / plan.jobs);
  return plan;
}

std::string dry_run_text(const DryRun& p) {
  std::string s = fmt::format("dry run: nothing is solved or written; database {} ({})\n\n", p.database,
                              p.database_exists ? "exists: its finished cells are kept" : "not there yet");
  s += "| method | cells | finished | left | seconds per cell | from |\n|---|---|---|---|---|---|\n";
  for (const DryRunMethod& d : p.methods)
    s += fmt::format("| {} | {} | {} | {} | {} | {}{} |\n", d.label, d.cells, d.finished, d.cells - d.finished,
                     d.seconds_per_cell ? fmt::format("{:.3f}", *d.seconds_per_cell) : "unknown", d.basis,
                     d.exclusive ? " (one at a time)" : "");
  s += fmt::format("| total | {} | {} | {} | | |\n\n", p.cells, p.finished, p.cells - p.finished);
  std::string unknown;
  for (const std::string& u : p.unknown) unknown += (unknown.empty() ? "" : ", ") + u;
  if (p.cells == p.finished)
    s += "time: nothing left to run\n";
  else if (p.unknown.empty())
    s += fmt::format("time: about {} with --jobs {} (time limits are upper bounds)\n", format_duration(p.known_seconds),
                     p.jobs);
  else
    s += fmt::format(
        "time: unknown; at least {} with --jobs {} for the methods with a figure, plus the cells of {} "
        "(no time limit and no finished cell to go by)\n",
        format_duration(p.known_seconds), p.jobs, unknown);
  return s;
}

}  // namespace nctd::experiment
