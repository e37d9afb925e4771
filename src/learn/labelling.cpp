#include "learn/labelling.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/output_target.h"
#include "learn/journal.h"
#include "learn/sequence.h"

#ifndef NCTD_VERSION
#define NCTD_VERSION "unknown"
#endif

namespace nctd::learn {

using Clock = std::chrono::steady_clock;

bool labelling_option(const std::string& name) {
  return name != "warm-start" && name != "export" && name != "export-lp" && name != "log-level" &&
         name != "allow-unassigned";
}

namespace {

constexpr int kMaxJobs = 1024;

nlohmann::json option_json(const engine::OptionValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const int64_t* i = std::get_if<int64_t>(&v)) return *i;
  if (const uint64_t* u = std::get_if<uint64_t>(&v)) return *u;
  if (const double* d = std::get_if<double>(&v)) return io::number_value(*d);
  return std::get<std::string>(v);
}

// The generator's option errors under the CLI's names.
InputError as_cli_option(const InputError& e) {
  static const std::map<std::string, std::string> flag{
      {"users", "-n"}, {"vehicles", "--vehicles"}, {"side_km", "--side-km"}};
  const auto it = flag.find(e.path());
  if (it == flag.end()) return e;
  return InputError(it->second, std::string(e.what()).substr(e.path().size() + 2));
}

gen::GenerateOptions generate_options(const LabelSource& s, int index) {
  gen::GenerateOptions opt;
  opt.family = *gen::parse_family(s.family);
  opt.users = s.users;
  opt.seed = s.first_seed + static_cast<uint64_t>(index);
  opt.vehicles = s.vehicles;
  if (s.side_km) opt.side_km = *s.side_km;
  return opt;
}

void check_source(const LabellingRequest& r) {
  const LabelSource& s = r.source;
  if (s.count < 1) throw InputError("--count", "must be at least 1, got " + std::to_string(s.count));
  if (s.kind == LabelSource::Kind::Files) {
    if (static_cast<size_t>(s.count) != r.files.size())
      throw InternalError("labelling: source.count " + std::to_string(s.count) + " for " +
                          std::to_string(r.files.size()) + " files");
    return;
  }
  const auto family = gen::parse_family(s.family);
  if (!family) throw InputError("--family", "unknown family \"" + s.family + "\" (" + gen::kFamilyNames + ")");
  if (s.side_km && *family != gen::Family::Uniform)
    throw InputError("--side-km", "applies to --family uniform only (the region presets have fixed extents)");
  if (s.first_seed > UINT64_MAX - static_cast<uint64_t>(s.count))
    throw InputError("--seed", "the seeds of " + std::to_string(s.count) + " instances from " +
                                   std::to_string(s.first_seed) + " overflow 2^64");
  try {
    gen::generate_unchecked(generate_options(s, 0), s.first_seed);  // the generator's own option checks
  } catch (const InputError& e) {
    throw as_cli_option(e);
  }
}

int resolve_jobs(const LabellingRequest& r) {
  if (r.jobs < 0 || r.jobs > kMaxJobs)
    throw InputError("--jobs", "must be 0 (one per core) or a number of threads up to " + std::to_string(kMaxJobs) +
                                   ", got " + std::to_string(r.jobs));
  const int jobs = r.jobs == 0 ? std::max(1, static_cast<int>(std::thread::hardware_concurrency())) : r.jobs;
  // COIN-OR's Clp keeps process-wide state: a static "current model" for
  // the SIGINT handler it installs and restores around each LP solve (its
  // own source asks whether that is thread-safe). Two MILP solves must not
  // run at once in one process; CBC's own threads (--threads) are its
  // business, and shards are separate processes.
  if (engine::find_method(r.method).cbc_exclusive && jobs > 1)
    throw InputError("--jobs", "the " + r.method +
                                   " labeller runs one CBC solve at a time per process (CBC keeps "
                                   "process-wide state), so --jobs must be 1; use --threads for CBC's own threads, "
                                   "or --shard k/n to run shards as separate processes");
  return jobs;
}

std::string instance_name_at(const LabellingRequest& r, const std::vector<Instance>& loaded, int index) {
  if (r.source.kind == LabelSource::Kind::Files) return loaded[static_cast<size_t>(index)].name();
  return gen::instance_name(*gen::parse_family(r.source.family), r.source.users,
                            r.source.first_seed + static_cast<uint64_t>(index));
}

LabelObjective objective_of(const Evaluation& ev) { return {ev.mean_ot, ev.max_ot, ev.ot, ev.objective}; }

bool same_objective(const Evaluation& a, const Evaluation& b) {
  return std::fabs(a.objective - b.objective) <= 1e-9 * std::max(1.0, std::fabs(a.objective));
}

// One record from one solve: the plan re-scored by the evaluator, put on
// vehicles 0..R-1 (same objective, checked) and written as a sequence.
LabelRecord make_record(int index, const Instance& inst, const engine::SolveReport& report,
                        std::optional<uint64_t> seed, RouteOrder order) {
  LabelRecord r;
  r.index = index;
  r.name = inst.name();
  r.instance = inst.spec();
  r.status = report.status;
  r.runtime_ms = std::round(report.seconds * 1e4) / 10;  // 0.1 ms: a measurement, not a figure to compare
  r.seed = seed;
  if (!report.solution) {
    r.note = report.status == Status::Infeasible ? "the MILP proved that no plan satisfies every constraint"
                                                 : "the labeller found no feasible plan";
    return r;
  }
  const Solution& plan = *report.solution;
  const Evaluation ev = evaluate(inst, plan);
  if (!ev.feasible) throw InternalError("labelling: the labeller's plan for " + inst.name() + " is infeasible");
  if (const auto ordered = in_vehicle_order(inst, plan, order)) {
    const Evaluation reordered = evaluate(inst, *ordered);
    if (!reordered.feasible || !same_objective(ev, reordered))
      throw InternalError("labelling: putting the plan of " + inst.name() + " in vehicle order changed it");
    r.objective = objective_of(reordered);
    r.routes = ordered->routes;
    r.sequence = plan_to_sequence(*ordered);
    return r;
  }
  r.objective = objective_of(ev);
  r.routes.emplace();
  for (const Route& route : plan.routes)
    if (!route.users.empty()) r.routes->push_back(route);
  r.note = "no assignment of the plan's " + std::to_string(r.routes->size()) +
           " routes to the first vehicles in instance order fits their seats, so the plan has no visiting "
           "sequence (SPEC §4 decodes routes onto vehicles in order)";
  return r;
}

void count_record(LabelProgress& p, const LabelRecord& r) {
  ++p.done;
  if (!r.has_plan()) ++p.without_plan;
  if (r.has_plan() && !r.sequence) ++p.without_sequence;
  if (r.status == Status::Optimal) ++p.proven;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

void refuse_existing(const io::OutputTarget& target, bool force) {
  if (force || !exists(target.file().string())) return;
  throw InputError(target.option(), target.path() + " exists; use --force to replace it");
}

// Runs the workers over `todo` and reports progress; returns whether every
// instance got its record (false: stopped by the interrupt or stop_after).
class Workers {
 public:
  Workers(const LabellingRequest& request, const std::vector<Instance>& loaded, LabelJournal& journal,
          LabelProgress& progress)
      : request_(request), loaded_(loaded), journal_(journal), progress_(progress) {}

  // Returns when every worker has ended: all of todo done, or stopped.
  void run(const std::vector<int>& todo, int jobs) {
    todo_ = &todo;
    start_ = Clock::now();
    const int threads = std::min<int>(jobs, static_cast<int>(todo.size()));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back([this] { work(); });
    report();
    double last_report = -1e300;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      while (finished_ < threads) {
        changed_.wait_for(lock, std::chrono::milliseconds(50));  // also how soon a signal is noticed
        if (request_.interrupt && request_.interrupt->load()) stop_.store(true);
        if (pending_ && seconds() - last_report >= request_.progress_interval_s) {
          last_report = seconds();
          pending_ = false;
          lock.unlock();
          report();
          lock.lock();
        }
      }
    }
    for (std::thread& t : pool) t.join();
    if (failure_) std::rethrow_exception(failure_);
    report();
  }

 private:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  void report() {
    if (!request_.on_progress) return;
    LabelProgress p;
    {
      std::lock_guard<std::mutex> lock(counts_mutex_);
      p = progress_;
    }
    p.seconds = seconds();
    const int fresh = p.done - p.kept;
    if (fresh > 0 && p.seconds > 0) {
      p.labels_per_minute = 60.0 * fresh / p.seconds;
      p.eta_s = (p.total - p.done) * p.seconds / fresh;
    }
    request_.on_progress(p);
  }

  void work() {
    const engine::MethodInfo& method = engine::find_method(request_.method);
    const std::optional<uint64_t> seed =
        method.reads("seed") ? std::optional<uint64_t>(request_.options.seed("seed", 1)) : std::nullopt;
    while (!stop_.load()) {
      const size_t slot = next_.fetch_add(1);
      if (slot >= todo_->size()) break;
      const int index = (*todo_)[slot];
      try {
        const Instance inst = request_.source.kind == LabelSource::Kind::Files
                                  ? loaded_[static_cast<size_t>(index)]
                                  : io::build_instance(gen::generate(generate_options(request_.source, index)));
        engine::SolveRequest solve;
        solve.method = request_.method;
        solve.options = request_.options;
        solve.interrupt = &stop_;
        const engine::SolveReport report = engine::solve(inst, solve);
        if (report.stop_reason == StopReason::Interrupted) break;  // unfinished: not a label
        const LabelRecord record = make_record(index, inst, report, seed, request_.route_order);
        journal_.append(index, record_line(record));
        std::lock_guard<std::mutex> lock(counts_mutex_);
        count_record(progress_, record);
        const long fresh = progress_.done - progress_.kept;
        if (request_.stop_after_records >= 0 && fresh >= request_.stop_after_records) stop_.store(true);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
        stop_.store(true);
        break;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
      changed_.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++finished_;
    changed_.notify_all();
  }

  const LabellingRequest& request_;
  const std::vector<Instance>& loaded_;
  LabelJournal& journal_;
  LabelProgress& progress_;
  const std::vector<int>* todo_ = nullptr;
  Clock::time_point start_;
  std::atomic<size_t> next_{0};
  std::atomic<bool> stop_{false};  // the solves' interrupt: a signal, stop_after, or a failure
  std::mutex mutex_, counts_mutex_;
  std::condition_variable changed_;
  int finished_ = 0;
  bool pending_ = false;
  std::exception_ptr failure_;
};

}  // namespace

std::vector<std::string> labeller_methods() {
  std::vector<std::string> names;
  for (const engine::MethodInfo& m : engine::methods())
    if (m.labeller) names.push_back(m.name);
  return names;
}

LabellerSettings labeller_settings(const std::string& method_name, const engine::OptionValues& options) {
  const std::vector<std::string> labellers = labeller_methods();
  if (std::find(labellers.begin(), labellers.end(), method_name) == labellers.end()) {
    engine::find_method(method_name);  // unknown: the engine's message, listing the methods
    std::string list;
    for (const std::string& name : labellers) list += (list.empty() ? "" : ", ") + name;
    throw InputError("--method", method_name + " is not a labeller (" + list + "): labels are the best plans found");
  }
  for (const auto& [name, value] : options.all())
    if (!labelling_option(name))
      throw InputError("--" + name, "does not apply to labelling (it is per instance or per solve)");
  engine::SolveRequest check;
  check.method = method_name;
  check.options = options;
  engine::validate_request(check);  // options the method does not read: the engine's message

  const engine::MethodInfo& method = engine::find_method(method_name);
  LabellerSettings s;
  s.method = method_name;
  s.options = nlohmann::json::object();
  for (const std::string& name : method.options) {
    if (!labelling_option(name)) continue;
    const engine::OptionSpec& spec = *engine::find_option(name);
    nlohmann::json value;
    if (name == "time-limit") {
      const double limit = engine::effective_time_limit(method_name, options);
      value = std::isfinite(limit) ? io::number_value(limit) : nlohmann::json(nullptr);
    } else if (const auto it = options.all().find(name); it != options.all().end()) {
      value = option_json(it->second);
    } else if (spec.type == engine::OptionType::Flag) {
      value = false;
    } else if (!spec.default_text.empty()) {
      value = option_json(engine::parse_option(spec, spec.default_text));
    }
    s.options[name] = value;
  }
  return s;
}

LabelSetHeader labelling_header(const LabellingRequest& request) {
  check_source(request);
  LabelSetHeader h;
  h.source = request.source;
  h.labeller = labeller_settings(request.method, request.options);
  h.route_order = request.route_order;
  h.nctd_version = NCTD_VERSION;
  h.shard = request.shard;
  if (h.shard) {
    if (h.shard->k < 1 || h.shard->k > h.shard->n)
      throw InputError("--shard", "needs 1 <= k <= n, got " + h.shard->text());
    if (h.shard->n > h.source.count)
      throw InputError("--shard",
                       h.shard->text() + ": more shards than the " + std::to_string(h.source.count) + " instances");
  }
  return h;
}

LabellingSummary run_labelling(const LabellingRequest& request) {
  const Clock::time_point start = Clock::now();
  const LabelSetHeader header = labelling_header(request);
  LabellingSummary summary;
  summary.jobs = resolve_jobs(request);
  const io::OutputTarget target("-o", request.output, request.files, io::OutputTarget::Stdout::Refused);
  const io::OutputTarget journal_target("-o", request.output + ".partial", request.files,
                                        io::OutputTarget::Stdout::Refused);
  refuse_existing(target, request.force);
  summary.output = target.path();
  summary.journal = journal_target.file().string();

  std::vector<Instance> loaded;  // Files: every file read and validated before any work
  for (const std::string& file : request.files) loaded.push_back(io::load_instance(file));

  const std::vector<int> indices = shard_indices(header);
  LabelProgress& counts = summary.counts;
  counts.total = static_cast<int>(indices.size());
  LabelJournal journal(summary.journal, header, indices, [&](const LabelRecord& r) {
    const std::string expected = instance_name_at(request, loaded, r.index);
    if (r.name != expected || (!loaded.empty() && !(r.instance == loaded[static_cast<size_t>(r.index)].spec())))
      throw InputError("instance", "the record of index " + std::to_string(r.index) + " is for \"" + r.name +
                                       "\", but this run's instance " + std::to_string(r.index) + " is \"" + expected +
                                       "\"" + (r.name == expected ? " with other content" : ""));
    count_record(counts, r);
  });
  counts.kept = counts.done;

  std::vector<int> todo;
  for (int index : indices)
    if (!journal.has(index)) todo.push_back(index);
  Workers workers(request, loaded, journal, counts);
  workers.run(todo, summary.jobs);
  counts.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (journal.records() < counts.total) {
    summary.interrupted = true;
    return summary;
  }
  io::StagedFile staged = target.stage();
  journal.copy_in_order(header_line(header), indices, staged);
  staged.commit();
  journal.remove();
  return summary;
}

namespace {

// " (maebashi-sim-20-0004)" for an index of a generated source (known
// without its record), "" for files.
std::string missing_name(const LabelSource& s, int index) {
  const auto family = gen::parse_family(s.family);
  if (s.kind != LabelSource::Kind::Generated || !family) return "";
  return " (" + gen::instance_name(*family, s.users, s.first_seed + static_cast<uint64_t>(index)) + ")";
}

}  // namespace

MergeSummary merge_label_sets(const std::vector<std::string>& inputs, const std::string& output, bool force) {
  if (inputs.empty()) throw InputError("--merge", "give the label sets to merge");
  const io::OutputTarget target("-o", output, inputs, io::OutputTarget::Stdout::Refused);
  refuse_existing(target, force);

  struct Source {
    size_t input;
    uint64_t offset;
    size_t length;
  };
  std::map<int, Source> by_index;
  std::optional<LabelSetHeader> first;
  std::map<std::string, std::string> shard_owner;  // shard text -> input
  MergeSummary summary;
  for (size_t f = 0; f < inputs.size(); ++f) {
    const std::string& path = inputs[f];
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open the label set");
    std::string text;
    size_t line_no = 0;
    uint64_t offset = 0;
    LabelSetHeader header;
    std::vector<int> expected;
    size_t seen = 0;
    while (std::getline(in, text)) {
      ++line_no;
      const std::string where = path + " line " + std::to_string(line_no);
      if (in.eof()) throw InputError(where, "not terminated by a newline: a truncated or unfinished label set");
      const uint64_t length = text.size() + 1;
      try {
        const nlohmann::json j = io::parse_json_text(text);
        if (line_no == 1) {
          header = parse_header(j);
          expected = shard_indices(header);
          const std::string shard = header.shard ? header.shard->text() : "none";
          if (const auto [it, fresh] = shard_owner.emplace(shard, path); !fresh)
            throw InputError(path, "holds shard " + shard + ", as " + it->second + " does");
        } else {
          const LabelRecord r = parse_record(j);
          if (seen >= expected.size() || r.index != expected[seen])
            throw InputError("index", "got " + std::to_string(r.index) +
                                          (seen >= expected.size() ? std::string(" after the last index of its shard")
                                                                   : ", expected " + std::to_string(expected[seen])) +
                                          " (a finished set lists every index of its shard once, ascending)");
          ++seen;
          ++summary.records;
          if (!r.has_plan()) ++summary.without_plan;
          if (r.has_plan() && !r.sequence) ++summary.without_sequence;
          if (r.status == Status::Optimal) ++summary.proven;
          const auto [it, fresh] = by_index.emplace(r.index, Source{f, offset, static_cast<size_t>(length)});
          if (!fresh)
            throw InputError("index",
                             std::to_string(r.index) + " (" + r.name + ") is also in " + inputs[it->second.input]);
        }
      } catch (const InputError& e) {
        throw io::in_file(e, where);
      }
      offset += length;
    }
    if (line_no == 0) throw InputError(path, "empty file; expected a " + std::string(kLabelSetFormat) + " header");
    if (seen != expected.size())
      throw InputError(path, "holds " + std::to_string(seen) + " of the " + std::to_string(expected.size()) +
                                 " records of its " + (header.shard ? "shard " + header.shard->text() : "set") +
                                 " (index " + std::to_string(expected[seen]) +
                                 " is the first missing): not a finished set; finish it by rerunning its "
                                 "nctd label command");
    if (!first) {
      first = header;
    } else if (const auto d = header_difference(*first, header, true)) {
      throw InputError(path, "made with other settings than " + inputs[0] + ": " + d->field + " is " + d->there +
                                 " here, " + d->here + " there");
    }
  }
  for (int i = 0; i < first->source.count; ++i)
    if (!by_index.count(i))
      throw InputError("--merge", "index " + std::to_string(i) + missing_name(first->source, i) + " is in no input (" +
                                      std::to_string(first->source.count - static_cast<int>(by_index.size())) +
                                      " indices missing): give every shard of the set");

  LabelSetHeader merged = *first;
  merged.shard.reset();
  io::StagedFile staged = target.stage();
  staged.write(header_line(merged));
  std::vector<std::ifstream> files;
  for (const std::string& path : inputs) files.emplace_back(path, std::ios::binary);
  std::string buffer;
  for (const auto& [index, src] : by_index) {
    buffer.resize(src.length);
    std::ifstream& in = files[src.input];
    in.clear();
    in.seekg(static_cast<std::streamoff>(src.offset));
    if (!in.read(buffer.data(), static_cast<std::streamsize>(src.length)))
      throw InputError(inputs[src.input], "changed while it was merged");
    staged.write(buffer);
  }
  staged.commit();
  return summary;
}

}  // namespace nctd::learn
