#include "experiment/runner.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/errors.h"
#include "core/timestamp.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "experiment/store.h"
#include "io/solution_json.h"
#include "nctd_commit.h"

namespace nctd::experiment {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
constexpr int kMaxJobs = 256;

json option_json(const engine::OptionValue& v) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, uint64_t>)
          return std::to_string(x);  // seeds as text: JSON readers lose bits above 2^53
        else
          return x;
      },
      v);
}

}  // namespace

std::string machine_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "?";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

std::string build_commit() { return kNctdCommit; }

int resolve_jobs(int jobs) {
  if (jobs < 0 || jobs > kMaxJobs)
    throw InputError("--jobs", "0 (one per core) or a number of threads up to " + std::to_string(kMaxJobs));
  return jobs == 0 ? std::max(1, static_cast<int>(std::thread::hardware_concurrency())) : jobs;
}

std::string database_path(const RunRequest& request, const Config& config) {
  return request.database.empty() ? config.name + ".db" : request.database;
}

RunSummary run_experiment(const RunRequest& req) {
  const Config config = read_config(req.config_path);
  const int jobs = resolve_jobs(req.jobs);
  RunSummary summary;
  summary.database = database_path(req, config);
  std::vector<CampaignInstance> instances = load_instances(config);
  const std::vector<Cell> all = enumerate_cells(config, static_cast<int>(instances.size()));
  Store store(summary.database, config.canonical);
  const std::set<CellKey> finished = store.finished();

  std::vector<Cell> todo;
  RunProgress progress;
  for (const Cell& c : all) {
    if (req.shard && !req.shard->holds(c.index)) continue;
    ++progress.total;
    const CellKey key{config.methods[c.method].label, instances[c.instance].name, c.run};
    if (finished.count(key))
      ++progress.kept;
    else
      todo.push_back(c);
  }
  progress.done = progress.kept;
  const std::string machine = machine_description(), commit = build_commit();

  std::mutex mutex;  // guards progress, the error and the store's writes
  std::mutex cbc;    // COIN-OR keeps process-wide state: one CBC solve at a time per process
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<long> new_cells{0};
  std::exception_ptr error;
  const auto start = Clock::now();
  auto last_report = Clock::now() - std::chrono::hours(1);
  auto report = [&](bool force) {  // under mutex
    if (!req.on_progress) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_report).count() < req.progress_interval_s) return;
    last_report = now;
    progress.seconds = std::chrono::duration<double>(now - start).count();
    const int made = progress.done - progress.kept;
    progress.eta_s = made > 0 ? progress.seconds / made * (progress.total - progress.done) : -1;
    req.on_progress(progress);
  };
  {
    std::lock_guard lock(mutex);
    report(true);
  }
  auto interrupted = [&] { return stop.load() || (req.interrupt && req.interrupt->load()); };

  auto worker = [&] {
    while (!interrupted()) {
      const size_t i = next++;
      if (i >= todo.size()) return;
      const Cell& c = todo[i];
      const MethodEntry& m = config.methods[c.method];
      const CampaignInstance& inst = instances[c.instance];
      engine::SolveRequest sr;
      sr.method = m.method;
      sr.options = m.options;
      const engine::MethodInfo& info = engine::find_method(m.method);
      if (info.reads("seed")) sr.options.set("seed", m.seed + static_cast<uint64_t>(c.run));
      sr.interrupt = req.interrupt;
      CellRow row;
      // Every event reaches the curve (no throttle), which keeps those with a new complete plan: the anytime
      // curve at the resolution the method reports.
      sr.progress_interval_s = 0;
      sr.on_progress = [&row](const ProgressEvent& e) {
        if (e.unassigned == 0 && std::isfinite(e.objective) &&
            (row.curve.empty() || e.objective < row.curve.back().objective))
          row.curve.push_back({e.seconds, e.objective, e.bound});
      };
      try {
        std::unique_lock<std::mutex> cbc_lock(cbc, std::defer_lock);
        if (info.cbc_exclusive) cbc_lock.lock();
        const engine::SolveReport r = engine::solve(inst.instance, sr);
        if (r.status == Status::Interrupted || interrupted()) return;  // not the method's result: not stored
        row.method = m.label;
        row.instance = inst.name;
        row.run = c.run;
        row.set = config.sets[inst.set].label;
        row.users = inst.instance.num_users();
        row.method_name = m.method;
        row.seed = info.reads("seed") ? std::to_string(m.seed + static_cast<uint64_t>(c.run)) : "";
        json options = json::object();
        for (const auto& [name, value] : sr.options.all()) options[name] = option_json(value);
        options["time-limit"] = std::isfinite(r.time_limit_s) ? json(r.time_limit_s) : json(nullptr);
        row.options = options;
        row.status = to_string(r.status);
        row.feasible = r.solution.has_value() && r.evaluation && r.evaluation->feasible;
        if (row.feasible) {
          row.objective = r.evaluation->objective;
          row.mean_ot = r.evaluation->mean_ot;
          row.max_ot = r.evaluation->max_ot;
          row.ot = r.evaluation->ot;
          row.plan = io::solution_to_json(inst.instance, *r.solution, *r.evaluation).dump();
        }
        row.seconds = r.seconds;
        row.iterations = r.iterations;
        row.stop_reason = to_string(r.stop_reason);
        row.machine = machine;
        row.commit = commit;
        row.finished_at = utc_now();
        std::lock_guard lock(mutex);
        store.add(row);
        ++progress.done;
        report(false);
        if (req.stop_after_cells >= 0 && ++new_cells >= req.stop_after_cells) stop = true;
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::min<int>(jobs, static_cast<int>(std::max<size_t>(todo.size(), 1))); ++t)
    threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  summary.interrupted = progress.done < progress.total;
  {
    std::lock_guard lock(mutex);
    report(true);
  }
  summary.counts = progress;
  return summary;
}

}  // namespace nctd::experiment
