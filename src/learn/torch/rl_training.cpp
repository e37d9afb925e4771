#include "learn/torch/rl_training.h"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <thread>

#include "core/clock.h"
#include "core/errors.h"
#include "core/objective.h"
#include "core/rng.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/files.h"
#include "learn/features.h"
#include "learn/post_process.h"
#include "learn/rl_support.h"
#include "learn/run_directory.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "learn/torch/reinforce.h"

namespace nctd::learn {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr int kGapDays = 32;              // AMDKD: days per teacher family for the student's gap
constexpr double kGapTemperature = 0.01;  // AMDKD: softmax(gap / this), gap as a fraction

// A seed from (seed, stream, a, b), kept above 2^32 so that it is never a
// test seed (1..) or a validation seed (kRlValidFirstSeed..).
uint64_t stream_seed(uint64_t seed, uint64_t stream, uint64_t a, uint64_t b) {
  uint64_t s = seed;
  s = derived_seed(s, stream);
  s = derived_seed(s, a);
  s = derived_seed(s, b);
  return (s >> 2) | (uint64_t{1} << 32);
}
enum Stream : uint64_t { kTrainDays = 1, kSampling = 2, kEvalDays = 3, kGapStream = 4, kTeacherDraw = 5 };

struct Days {
  std::vector<Instance> days;
  std::vector<const Instance*> pointers() const {
    std::vector<const Instance*> p;
    for (const Instance& d : days) p.push_back(&d);
    return p;
  }
};

Days generate_days(gen::Family family, int users, int vehicles, const std::vector<uint64_t>& seeds) {
  Days out;
  out.days.reserve(seeds.size());
  for (uint64_t seed : seeds) {
    gen::GenerateOptions opt;
    opt.family = family;
    opt.users = users;
    opt.seed = seed;
    if (vehicles > 0) opt.vehicles = vehicles;
    out.days.push_back(io::build_instance(gen::generate(opt)));
  }
  return out;
}

Objective objective_of(const Instance& day) { return Objective(Objective::weights_of(day.params())); }

// Greedy costs in chunks of `batch` days.
std::vector<double> greedy_costs_of(Policy& policy, const Days& d, int batch, double penalty) {
  torch::NoGradGuard no_grad;
  std::vector<double> costs;
  const std::vector<const Instance*> all = d.pointers();
  for (size_t s = 0; s < all.size(); s += static_cast<size_t>(batch)) {
    const std::vector<const Instance*> chunk(
        all.begin() + static_cast<std::ptrdiff_t>(s),
        all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), s + batch)));
    const std::vector<double> c = greedy_costs(policy, make_batch(chunk), objective_of(*chunk.front()), penalty);
    costs.insert(costs.end(), c.begin(), c.end());
  }
  return costs;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

struct Validation {
  double ot = 0, viol = 0, viol_repair = 0, cost = 0;
};

Validation validate(Policy& policy, const Days& d, int batch, double penalty) {
  torch::NoGradGuard no_grad;
  Validation v;
  int violated = 0, violated_after_repair = 0, solved = 0;
  double ot = 0, cost = 0;
  const std::vector<const Instance*> all = d.pointers();
  for (size_t s = 0; s < all.size(); s += static_cast<size_t>(batch)) {
    const std::vector<const Instance*> chunk(
        all.begin() + static_cast<std::ptrdiff_t>(s),
        all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), s + batch)));
    const std::vector<Solution> plans = decode(policy, make_batch(chunk), /*greedy=*/true);
    for (size_t k = 0; k < chunk.size(); ++k) {
      const Instance& day = *chunk[k];
      const Objective objective = objective_of(day);
      cost += rollout_cost(day, plans[k], objective, penalty).cost;
      const PostProcessed pp = post_process(day, plans[k], objective);
      if (!(pp.feasible() && !pp.repaired)) ++violated;
      if (!pp.feasible()) {
        ++violated_after_repair;
        continue;
      }
      ++solved;
      ot += pp.evaluation.ot;
    }
  }
  const double n = static_cast<double>(std::max<size_t>(all.size(), 1));
  v.viol = 100.0 * violated / n;
  v.viol_repair = 100.0 * violated_after_repair / n;
  v.ot = solved > 0 ? ot / solved : 0;
  v.cost = cost / n;
  return v;
}

json figures_json(const RlEpochFigures& f) {
  return {{"epoch", f.epoch},
          {"steps", f.steps},
          {"train_cost", f.train_cost},
          {"baseline_cost", f.baseline_cost},
          {"valid_ot", f.valid_ot},
          {"valid_viol_pct", f.valid_viol_pct},
          {"valid_viol_repair_pct", f.valid_viol_repair_pct},
          {"valid_cost", f.valid_cost},
          {"baseline_replaced", f.baseline_replaced},
          {"t_test_p", f.t_test_p},
          {"teacher_mix", f.teacher_mix},
          {"seconds", f.seconds}};
}

RlEpochFigures figures_from_json(const json& j) {
  RlEpochFigures f;
  f.epoch = j.at("epoch").get<int>();
  f.steps = j.at("steps").get<long>();
  f.train_cost = j.at("train_cost").get<double>();
  f.baseline_cost = j.at("baseline_cost").get<double>();
  f.valid_ot = j.at("valid_ot").get<double>();
  f.valid_viol_pct = j.at("valid_viol_pct").get<double>();
  f.valid_viol_repair_pct = j.at("valid_viol_repair_pct").get<double>();
  f.valid_cost = j.at("valid_cost").get<double>();
  f.baseline_replaced = j.at("baseline_replaced").get<bool>();
  f.t_test_p = j.at("t_test_p").get<double>();
  f.teacher_mix = j.at("teacher_mix").get<std::string>();
  f.seconds = j.at("seconds").get<double>();
  return f;
}

std::string curve_csv(const std::vector<RlEpochFigures>& history) {
  std::string s =
      "epoch,steps,train_cost,baseline_cost,valid_cost,valid_ot,valid_viol_pct,valid_viol_repair_pct,"
      "baseline_replaced,t_test_p,teacher_mix,seconds\n";
  for (const RlEpochFigures& f : history)
    s += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.2f},{:.2f},{},{:.4g},{},{:.1f}\n", f.epoch, f.steps,
                     f.train_cost, f.baseline_cost, f.valid_cost, f.valid_ot, f.valid_viol_pct, f.valid_viol_repair_pct,
                     f.baseline_replaced ? 1 : 0, f.t_test_p, f.teacher_mix, f.seconds);
  return s;
}

// Lower is better: Viol.% after repair, then mean OT, then Viol.% as decoded.
bool better(const RlEpochFigures& a, const RlEpochFigures& b) {
  if (a.valid_viol_repair_pct != b.valid_viol_repair_pct) return a.valid_viol_repair_pct < b.valid_viol_repair_pct;
  if (a.valid_ot != b.valid_ot) return a.valid_ot < b.valid_ot;
  return a.valid_viol_pct < b.valid_viol_pct;
}

struct Position {
  int epochs_done = 0;
  int steps_done = 0;  // of epoch epochs_done + 1
  double cost_sum = 0, baseline_sum = 0;
  long steps = 0;
  double seconds = 0;
  std::optional<double> ema;  // the warm-up baseline
  int eval_generation = 0;    // which evaluation days the rollout baseline is tested on
  bool has_baseline = false;  // baseline.pt holds the rollout baseline
  std::vector<int> teacher_counts;
  std::vector<double> teacher_p;  // this epoch's teacher probabilities (set at its start)
  std::vector<RlEpochFigures> history;
  int best_epoch = 0;
};

json position_json(const Position& p) {
  json h = json::array();
  for (const RlEpochFigures& f : p.history) h.push_back(figures_json(f));
  return {{"epochs_done", p.epochs_done},
          {"steps_done", p.steps_done},
          {"cost_sum", p.cost_sum},
          {"baseline_sum", p.baseline_sum},
          {"steps", p.steps},
          {"seconds", p.seconds},
          {"ema", p.ema ? json(*p.ema) : json(nullptr)},
          {"eval_generation", p.eval_generation},
          {"has_baseline", p.has_baseline},
          {"teacher_counts", p.teacher_counts},
          {"teacher_p", p.teacher_p},
          {"history", h},
          {"best_epoch", p.best_epoch}};
}

Position position_from_json(const json& j) {
  Position p;
  p.epochs_done = j.at("epochs_done").get<int>();
  p.steps_done = j.at("steps_done").get<int>();
  p.cost_sum = j.at("cost_sum").get<double>();
  p.baseline_sum = j.at("baseline_sum").get<double>();
  p.steps = j.at("steps").get<long>();
  p.seconds = j.at("seconds").get<double>();
  if (!j.at("ema").is_null()) p.ema = j.at("ema").get<double>();
  p.eval_generation = j.at("eval_generation").get<int>();
  p.has_baseline = j.at("has_baseline").get<bool>();
  p.teacher_counts = j.at("teacher_counts").get<std::vector<int>>();
  p.teacher_p = j.at("teacher_p").get<std::vector<double>>();
  for (const json& f : j.at("history")) p.history.push_back(figures_from_json(f));
  p.best_epoch = j.at("best_epoch").get<int>();
  return p;
}

struct Teacher {
  std::string path;
  gen::Family family;
  Policy policy{nullptr};
  Days gap_days;
  std::vector<double> gap_costs;  // the teacher's greedy costs on them
};

gen::Family family_or_throw(const std::string& name, const std::string& field) {
  const auto f = gen::parse_family(name);
  if (!f) throw InputError(field, "unknown family \"" + name + "\" (uniform, clustered, maebashi-sim, sakai-sim)");
  return *f;
}

void check_request(const RlTrainRequest& r) {
  if (r.algo != "am" && r.algo != "pomo" && r.algo != "amdkd")
    throw InputError("--algo", "\"" + r.algo + "\" is not one of am, pomo, amdkd");
  family_or_throw(r.family, "--family");
  if (r.directory.empty()) throw InputError("--dir", "a run directory is needed");
  if (r.users < 2) throw InputError("--users", "at least 2");
  if (r.vehicles < 0) throw InputError("--vehicles", "0 (the generator's) or more");
  if (r.epochs < 1) throw InputError("--epochs", "at least 1");
  if (r.steps_per_epoch < 1) throw InputError("--steps", "at least 1");
  if (r.batch < 1) throw InputError("--batch", "at least 1");
  if (r.eval_days < 2) throw InputError("--eval-days", "at least 2 (the t-test needs two)");
  if (r.valid_days < 1) throw InputError("--valid-days", "at least 1");
  if (!(r.learning_rate > 0) || !std::isfinite(r.learning_rate)) throw InputError("--lr", "a positive number");
  if (!(r.vehicle_penalty >= 0) || !std::isfinite(r.vehicle_penalty))
    throw InputError("--vehicle-penalty", "0 or a positive number");
  if (!(r.ema_beta >= 0 && r.ema_beta < 1)) throw InputError("--ema-beta", "in [0, 1)");
  if (!(r.clip_norm > 0)) throw InputError("--clip", "a positive number");
  if (r.algo == "amdkd" && r.teachers.empty()) throw InputError("--teacher", "amdkd needs teacher models");
  if (r.algo != "amdkd" && !r.teachers.empty()) throw InputError("--teacher", "only amdkd reads teachers");
  if (!(r.rl_weight >= 0 && r.rl_weight <= 1)) throw InputError("--rl-weight", "in [0, 1]");
  if (r.d_h < 1 || r.heads < 1 || r.d_h % r.heads != 0)
    throw InputError("--d-h", "must be a positive multiple of --heads");
  if (r.layers < 0 || r.ff_hidden < 1) throw InputError("--layers", "layers >= 0 and --ff-hidden >= 1");
}

json settings_json(const RlTrainRequest& r, const PolicyConfig& config, const std::vector<Teacher>& teachers) {
  json t = json::array();
  for (const Teacher& x : teachers) t.push_back({{"family", gen::family_name(x.family)}, {"path", x.path}});
  json s = {{"algo", r.algo},
            {"family", r.family},
            {"users", r.users},
            {"vehicles", r.vehicles},
            {"features", kFeaturesVersion},
            {"policy", policy_config_json(config)},
            {"steps_per_epoch", r.steps_per_epoch},
            {"batch", r.batch},
            {"eval_days", r.eval_days},
            {"valid_days", r.valid_days},
            {"learning_rate", r.learning_rate},
            {"vehicle_penalty", r.algo == "pomo" ? 0.0 : r.vehicle_penalty},
            {"ema_beta", r.ema_beta},
            {"clip_norm", r.clip_norm},
            {"seed", std::to_string(r.seed)}};
  if (r.algo == "amdkd") {
    s["teachers"] = t;
    s["rl_weight"] = r.rl_weight;
  }
  return s;
}

// Paths are information only: a resumed run may name its teachers by another path.
json comparable(json settings) {
  if (settings.contains("teachers"))
    for (json& t : settings["teachers"]) t.erase("path");
  return settings;
}

std::string mix_text(const std::vector<Teacher>& teachers, const std::vector<int>& counts) {
  std::string s;
  for (size_t i = 0; i < teachers.size(); ++i)
    s += fmt::format("{}{}:{}", i ? " " : "", gen::family_name(teachers[i].family), counts[i]);
  return s;
}

}  // namespace

RlTrainSummary train_rl(const RlTrainRequest& r) {
  check_request(r);
  auto say = [&](const std::string& line) {
    if (r.on_message) r.on_message(line);
  };
  const bool am_like = r.algo != "pomo";
  const double penalty = am_like ? r.vehicle_penalty : 0.0;
  const gen::Family family = family_or_throw(r.family, "--family");

  torch::set_num_threads(run_threads(r.threads));
  const torch::Device device = default_device();

  PolicyConfig config;
  config.d_h = r.d_h;
  config.layers = r.layers;
  config.heads = r.heads;
  config.ff_hidden = r.ff_hidden;
  config.inc_width = r.inc_width > 0 ? r.inc_width : r.users;

  std::vector<Teacher> teachers;
  for (const std::string& path : r.teachers) {
    LoadedModel m = load_model(path, device);
    const json rl = m.meta.value("settings", json::object());
    if (rl.value("algo", std::string()) != "am" || !rl.contains("family"))
      throw InputError(path,
                       "not a teacher: AMDKD's teachers are runs of nctd train --algo am (their meta names "
                       "the family they were trained on)");
    Teacher t;
    t.path = path;
    t.family = family_or_throw(rl["family"].get<std::string>(), path);
    for (const Teacher& other : teachers)
      if (other.family == t.family)
        throw InputError("--teacher", path + " and " + other.path + " are both teachers of " +
                                          std::string(gen::family_name(t.family)) + ": one per family");
    if (m.policy->config().inc_width != config.inc_width)
      throw InputError(path, fmt::format("reads incompatibility rows of {} users, the student {}: train both for "
                                         "the same --users / --inc-width",
                                         m.policy->config().inc_width, config.inc_width));
    t.policy = m.policy;
    t.policy->eval();
    std::vector<uint64_t> seeds;
    for (int i = 0; i < kGapDays; ++i)
      seeds.push_back(stream_seed(r.seed, kGapStream, static_cast<uint64_t>(t.family), static_cast<uint64_t>(i)));
    t.gap_days = generate_days(t.family, r.users, r.vehicles, seeds);
    t.gap_costs = greedy_costs_of(t.policy, t.gap_days, r.batch, penalty);
    teachers.push_back(std::move(t));
  }

  const json settings = settings_json(r, config, teachers);
  make_run_directory(r.directory);
  const RunLock lock(r.directory);
  const std::string last_path = r.directory + "/last.pt", best_path = r.directory + "/best.pt",
                    baseline_path = r.directory + "/baseline.pt";
  if (r.force) remove_run_files(r.directory, {"last.pt", "best.pt", "baseline.pt", "curve.csv", "config.json"});

  torch::manual_seed(r.seed);
  Policy policy(config);
  policy->to(device);
  Position pos;
  pos.teacher_counts.assign(teachers.size(), 0);
  RlTrainSummary summary;
  summary.device = device_name(device);
  std::optional<Policy> baseline;

  if (std::filesystem::exists(last_path) && !r.force) {
    LoadedModel saved = load_model(last_path, device);
    const json had = comparable(saved.meta.value("settings", json::object())), now = comparable(settings);
    refuse_other_settings(had, now, r.directory);
    policy = saved.policy;
    pos = position_from_json(saved.meta.at("position"));
    if (pos.has_baseline) baseline = load_model(baseline_path, device).policy;
    summary.resumed = true;
    if (const std::string w = thread_change_warning(saved.meta, torch::get_num_threads()); !w.empty()) say(w);
    say(fmt::format("train: resuming {} at epoch {} step {} ({} steps done)", r.directory, pos.epochs_done + 1,
                    pos.steps_done, pos.steps));
  }
  torch::optim::Adam optimizer(policy->parameters(), torch::optim::AdamOptions(r.learning_rate));
  if (summary.resumed) load_optimizer(last_path, optimizer, device);

  std::vector<uint64_t> valid_seeds;
  for (int i = 0; i < r.valid_days; ++i) valid_seeds.push_back(kRlValidFirstSeed + static_cast<uint64_t>(i));
  const Days valid = generate_days(family, r.users, r.vehicles, valid_seeds);
  auto eval_days_of = [&](int generation) {
    std::vector<uint64_t> seeds;
    for (int i = 0; i < r.eval_days; ++i)
      seeds.push_back(stream_seed(r.seed, kEvalDays, static_cast<uint64_t>(generation), static_cast<uint64_t>(i)));
    return generate_days(family, r.users, r.vehicles, seeds);
  };
  Days eval;
  std::vector<double> baseline_eval_costs;
  if (baseline) {
    eval = eval_days_of(pos.eval_generation);
    baseline_eval_costs = greedy_costs_of(*baseline, eval, r.batch, penalty);
  }

  say(
      fmt::format("train: --algo {} on {} N = {} days generated on the fly, {} steps of {} days per epoch, {} "
                  "epochs; d_h {}, {} layers, {} heads, lr {}, vehicle penalty {}, device {}, {} threads",
                  r.algo, r.family, r.users, r.steps_per_epoch, r.batch, r.epochs, config.d_h, config.layers,
                  config.heads, r.learning_rate, penalty, summary.device, torch::get_num_threads()));

  auto meta_of = [&](const Position& p) {
    return json{{"settings", settings},
                {"position", position_json(p)},
                {"trained_users", std::vector<int>{r.users}},
                {"features", kFeaturesVersion},
                {"algo", r.algo},
                {"threads", torch::get_num_threads()},
                {"device", summary.device}};
  };
  auto save_last = [&] { save_model(last_path, policy, meta_of(pos), &optimizer); };
  auto write_side_files = [&] {
    io::write_text_file_atomic(r.directory + "/curve.csv", curve_csv(pos.history));
    io::write_text_file_atomic(r.directory + "/config.json", meta_of(pos).dump(2) + "\n");
  };

  const auto session_start = Clock::now();
  const double seconds_before = pos.seconds;
  auto now_seconds = [&] {
    return seconds_before + std::chrono::duration<double>(Clock::now() - session_start).count();
  };
  long steps_this_run = 0;
  auto last_message = Clock::now() - std::chrono::hours(1);

  for (int epoch = pos.epochs_done + 1; epoch <= r.epochs; ++epoch) {
    // AMDKD: this epoch's teacher probabilities from the student's gaps at
    // its start (kept in the position, so that a resumed epoch draws the same).
    std::vector<double>& teacher_p = pos.teacher_p;
    if (!teachers.empty() && pos.steps_done == 0) {
      teacher_p.clear();
      policy->eval();
      std::vector<double> gaps;
      for (Teacher& t : teachers) {
        const double student = mean_of(greedy_costs_of(policy, t.gap_days, r.batch, penalty));
        const double teacher = mean_of(t.gap_costs);
        gaps.push_back(teacher > 0 ? student / teacher - 1 : 0);
      }
      const double top = *std::max_element(gaps.begin(), gaps.end());
      double z = 0;
      for (double g : gaps) z += std::exp((g - top) / kGapTemperature);
      std::string text;
      for (size_t i = 0; i < gaps.size(); ++i) {
        teacher_p.push_back(std::exp((gaps[i] - top) / kGapTemperature) / z);
        text += fmt::format("{}{} gap {:.2f}% p {:.2f}", i ? ", " : "", gen::family_name(teachers[i].family),
                            100 * gaps[i], teacher_p.back());
      }
      say(fmt::format("train: epoch {}: student vs teachers: {}", epoch, text));
    }
    for (int step = pos.steps_done; step < r.steps_per_epoch; ++step) {
      if ((r.interrupt && r.interrupt->load()) || (r.stop_after_steps >= 0 && steps_this_run >= r.stop_after_steps)) {
        pos.seconds = now_seconds();
        save_last();
        write_side_files();
        summary.history = pos.history;
        summary.best_epoch = pos.best_epoch;
        summary.interrupted = true;
        say(fmt::format("train: stopped at epoch {} step {}; {} keeps everything done, rerun to continue", epoch, step,
                        last_path));
        return summary;
      }
      const uint64_t step_key = static_cast<uint64_t>(epoch) * 1000003ULL + static_cast<uint64_t>(step);
      int teacher = -1;
      gen::Family day_family = family;
      if (!teachers.empty()) {
        Rng draw(stream_seed(r.seed, kTeacherDraw, step_key, 0));
        double u = draw.uniform01(), acc = 0;
        teacher = static_cast<int>(teachers.size()) - 1;
        for (size_t i = 0; i < teacher_p.size(); ++i)
          if (u < (acc += teacher_p[i])) {
            teacher = static_cast<int>(i);
            break;
          }
        day_family = teachers[static_cast<size_t>(teacher)].family;
        ++pos.teacher_counts[static_cast<size_t>(teacher)];
      }
      std::vector<uint64_t> seeds;
      for (int b = 0; b < r.batch; ++b)
        seeds.push_back(stream_seed(r.seed, kTrainDays, step_key, static_cast<uint64_t>(b)));
      const Days days = generate_days(day_family, r.users, r.vehicles, seeds);
      const Objective objective = objective_of(days.days.front());
      auto generator = torch::make_generator<torch::CPUGeneratorImpl>(stream_seed(r.seed, kSampling, step_key, 0));
      policy->train();
      StepFigures f;
      if (!am_like) {
        f = pomo_step(policy, optimizer, days.pointers(), objective, &generator, r.clip_norm);
      } else {
        const DayBatch batch = make_batch(days.pointers());
        std::vector<double> base;
        if (baseline) {
          base = greedy_costs(*baseline, batch, objective, penalty);
        } else if (pos.ema) {
          base.assign(days.days.size(), *pos.ema);
        } else {  // the very first batch: its own greedy rollout
          torch::NoGradGuard no_grad;
          base = greedy_costs(policy, batch, objective, penalty);
        }
        if (teacher >= 0)
          f = amdkd_step(policy, teachers[static_cast<size_t>(teacher)].policy, optimizer, batch, base, objective,
                         penalty, r.rl_weight, &generator, r.clip_norm);
        else
          f = reinforce_step(policy, optimizer, batch, base, objective, penalty, &generator, r.clip_norm);
        if (!baseline) pos.ema = pos.ema ? r.ema_beta * *pos.ema + (1 - r.ema_beta) * f.mean_cost : f.mean_cost;
      }
      pos.cost_sum += f.mean_cost;
      pos.baseline_sum += f.mean_baseline;
      pos.steps_done = step + 1;
      ++pos.steps;
      ++steps_this_run;
      if (std::chrono::duration<double>(Clock::now() - last_message).count() >= r.progress_interval_s) {
        last_message = Clock::now();
        const double rate =
            steps_this_run / std::max(1e-9, std::chrono::duration<double>(Clock::now() - session_start).count());
        const double left = (static_cast<double>(r.steps_per_epoch - pos.steps_done) +
                             static_cast<double>(r.epochs - epoch) * r.steps_per_epoch) /
                            rate;
        say(fmt::format(
            "train: epoch {}/{}, step {}/{}, cost {:.4f} (baseline {:.4f}), {:.2f} steps/s, run ETA {} [{}]", epoch,
            r.epochs, pos.steps_done, r.steps_per_epoch, pos.cost_sum / pos.steps_done,
            pos.baseline_sum / pos.steps_done, rate, format_duration(left), format_duration(now_seconds())));
      }
    }

    RlEpochFigures f;
    f.epoch = epoch;
    f.steps = pos.steps;
    f.train_cost = pos.cost_sum / std::max(1, pos.steps_done);
    f.baseline_cost = pos.baseline_sum / std::max(1, pos.steps_done);
    policy->eval();
    if (am_like) {
      if (!baseline) {  // the end of the warm-up: the rollout baseline starts as the policy now
        baseline = clone_policy(policy);
        eval = eval_days_of(pos.eval_generation);
        baseline_eval_costs = greedy_costs_of(*baseline, eval, r.batch, penalty);
      } else {
        const std::vector<double> candidate = greedy_costs_of(policy, eval, r.batch, penalty);
        const PairedTTest t = paired_t_test_lower(candidate, baseline_eval_costs);
        f.t_test_p = t.p;
        if (candidate_replaces_baseline(candidate, baseline_eval_costs)) {
          f.baseline_replaced = true;
          baseline = clone_policy(policy);
          ++pos.eval_generation;  // fresh evaluation days, so that the test does not overfit them
          eval = eval_days_of(pos.eval_generation);
          baseline_eval_costs = greedy_costs_of(*baseline, eval, r.batch, penalty);
        }
      }
      (*baseline)->eval();
      save_model(baseline_path, *baseline, {{"algo", r.algo}, {"role", "rollout baseline"}});
      pos.has_baseline = true;
    }
    const Validation v = validate(policy, valid, r.batch, penalty);
    f.valid_ot = v.ot;
    f.valid_viol_pct = v.viol;
    f.valid_viol_repair_pct = v.viol_repair;
    f.valid_cost = v.cost;
    if (!teachers.empty()) f.teacher_mix = mix_text(teachers, pos.teacher_counts);
    f.seconds = now_seconds();
    pos.history.push_back(f);
    pos.epochs_done = epoch;
    pos.steps_done = 0;
    pos.cost_sum = pos.baseline_sum = 0;
    std::fill(pos.teacher_counts.begin(), pos.teacher_counts.end(), 0);
    pos.seconds = f.seconds;
    const bool is_best = pos.best_epoch == 0 || better(f, pos.history[static_cast<size_t>(pos.best_epoch - 1)]);
    if (is_best) pos.best_epoch = epoch;
    if (is_best) save_model(best_path, policy, meta_of(pos));
    save_last();
    write_side_files();
    say(fmt::format(
        "train: epoch {} done: cost {:.4f} (baseline {:.4f}); valid: cost {:.4f}, Viol. {:.1f}% as "
        "decoded, {:.1f}% after repair, mean OT {:.4f}{}{} [{}]",
        epoch, f.train_cost, f.baseline_cost, f.valid_cost, f.valid_viol_pct, f.valid_viol_repair_pct, f.valid_ot,
        am_like && epoch > 1
            ? fmt::format(", t-test p {:.3g}{}", f.t_test_p, f.baseline_replaced ? " (baseline replaced)" : "")
            : "",
        is_best ? " (best)" : "", format_duration(f.seconds)));
  }
  summary.history = pos.history;
  summary.best_epoch = pos.best_epoch;
  return summary;
}

}  // namespace nctd::learn
