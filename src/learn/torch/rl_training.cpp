#include "learn/torch/rl_training.h"

#include <fmt/core.h>

#include <cmath>
#include <optional>

#include "core/errors.h"
#include "core/objective.h"
#include "core/rng.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "learn/features.h"
#include "learn/post_process.h"
#include "learn/rl_support.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "learn/torch/reinforce.h"
#include "learn/torch/training_loop.h"

namespace nctd::learn {

// The position's history in last.pt: the fields by their names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RlEpochFigures, epoch, steps, train_cost, baseline_cost, valid_ot, valid_viol_pct,
                                   valid_viol_repair_pct, valid_cost, baseline_replaced, t_test_p, teacher_mix, seconds)

namespace {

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

struct Teacher {
  std::string path;
  gen::Family family;
  Policy policy{nullptr};
  Days gap_days;
  std::vector<double> gap_costs;  // the teacher's greedy costs on them
};

gen::Family family_or_throw(const std::string& name, const std::string& field) {
  const auto f = gen::parse_family(name);
  if (!f) throw InputError(field, "unknown family \"" + name + "\" (" + gen::kFamilyNames + ")");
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

std::string mix_text(const std::vector<Teacher>& teachers, const std::vector<int>& counts) {
  std::string s;
  for (size_t i = 0; i < teachers.size(); ++i)
    s += fmt::format("{}{}:{}", i ? " " : "", gen::family_name(teachers[i].family), counts[i]);
  return s;
}

std::vector<Teacher> load_teachers(const RlTrainRequest& r, const PolicyConfig& config, torch::Device device,
                                   double penalty) {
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
    const PolicyConfig& tc = m.policy->config();
    if (tc.inc_width != config.inc_width || tc.inc_all != config.inc_all || tc.state_width != config.state_width)
      throw InputError(path, fmt::format("reads other inputs than the student (incompatibility rows of {} users{}, {} "
                                         "state features; the student {}{}, {}): train both for the same --users / "
                                         "--inc-width / --inc-all / --fleet-context",
                                         tc.inc_width, tc.inc_all ? ", every user" : "", tc.state_width,
                                         config.inc_width, config.inc_all ? ", every user" : "", config.state_width));
    t.policy = m.policy;
    t.policy->eval();
    std::vector<uint64_t> seeds;
    for (int i = 0; i < kGapDays; ++i)
      seeds.push_back(stream_seed(r.seed, kGapStream, static_cast<uint64_t>(t.family), static_cast<uint64_t>(i)));
    t.gap_days = generate_days(t.family, r.users, r.vehicles, seeds);
    t.gap_costs = greedy_costs_of(t.policy, t.gap_days, r.batch, penalty);
    teachers.push_back(std::move(t));
  }
  return teachers;
}

// The REINFORCE steps plugged into the training loop: AM (warm-up, then the
// rollout baseline), POMO (the shared baseline) and AMDKD (AM's step
// distilling a teacher drawn by the student's gaps).
class Reinforce final : public TrainingAlgorithm<RlEpochFigures> {
 public:
  Reinforce(const RlTrainRequest& r, std::vector<Teacher>& teachers, torch::Device device)
      : r_(r),
        family_(family_or_throw(r.family, "--family")),
        am_like_(r.algo != "pomo"),
        penalty_(am_like_ ? r.vehicle_penalty : 0.0),
        teachers_(teachers),
        device_(device),
        baseline_path_(r.directory + "/baseline.pt") {
    teacher_counts_.assign(teachers.size(), 0);
  }

  // Paths are information only: a resumed run may name its teachers by another path.
  json comparable(json settings) const override {
    if (settings.contains("teachers"))
      for (json& t : settings["teachers"]) t.erase("path");
    return settings;
  }
  void save_position(json& position) const override {
    position["cost_sum"] = cost_sum_;
    position["baseline_sum"] = baseline_sum_;
    position["ema"] = ema_ ? json(*ema_) : json(nullptr);
    position["eval_generation"] = eval_generation_;
    position["has_baseline"] = has_baseline_;
    position["teacher_counts"] = teacher_counts_;
    position["teacher_p"] = teacher_p_;
  }
  void restore_position(const json& j) override {
    cost_sum_ = j.at("cost_sum").get<double>();
    baseline_sum_ = j.at("baseline_sum").get<double>();
    if (!j.at("ema").is_null()) ema_ = j.at("ema").get<double>();
    eval_generation_ = j.at("eval_generation").get<int>();
    has_baseline_ = j.at("has_baseline").get<bool>();
    teacher_counts_ = j.at("teacher_counts").get<std::vector<int>>();
    teacher_p_ = j.at("teacher_p").get<std::vector<double>>();
    if (has_baseline_) baseline_ = load_model(baseline_path_, device_).policy;
  }
  void start(Policy&) override {
    std::vector<uint64_t> valid_seeds;
    for (int i = 0; i < r_.valid_days; ++i) valid_seeds.push_back(kRlValidFirstSeed + static_cast<uint64_t>(i));
    valid_ = generate_days(family_, r_.users, r_.vehicles, valid_seeds);
    if (baseline_) draw_eval_days();
    say(fmt::format(
        "train: --algo {} on {} N = {} days generated on the fly, {} steps of {} days per epoch, {} epochs; d_h {}, "
        "{} layers, {} heads, lr {}, vehicle penalty {}, device {}, {} threads",
        r_.algo, r_.family, r_.users, r_.steps_per_epoch, r_.batch, r_.epochs, r_.d_h, r_.layers, r_.heads,
        r_.learning_rate, penalty_, device_name(device_), torch::get_num_threads()));
  }
  int begin_epoch(Policy& policy, int epoch, int first_step) override {
    // AMDKD: the epoch's teacher probabilities from the student's gaps at its
    // start (kept in the position, so that a resumed epoch draws the same).
    if (!teachers_.empty() && first_step == 0) set_teacher_probabilities(policy, epoch);
    return r_.steps_per_epoch;
  }
  void step(Policy& policy, torch::optim::Optimizer& optimizer, int epoch, int index) override {
    const uint64_t step_key = static_cast<uint64_t>(epoch) * 1000003ULL + static_cast<uint64_t>(index);
    const int teacher = teachers_.empty() ? -1 : draw_teacher(step_key);
    std::vector<uint64_t> seeds;
    for (int b = 0; b < r_.batch; ++b)
      seeds.push_back(stream_seed(r_.seed, kTrainDays, step_key, static_cast<uint64_t>(b)));
    const Days days = generate_days(teacher >= 0 ? teachers_[static_cast<size_t>(teacher)].family : family_, r_.users,
                                    r_.vehicles, seeds);
    const Objective objective = objective_of(days.days.front());
    auto generator = torch::make_generator<torch::CPUGeneratorImpl>(stream_seed(r_.seed, kSampling, step_key, 0));
    StepFigures f;
    if (!am_like_) {
      f = pomo_step(policy, optimizer, days.pointers(), objective, &generator, r_.clip_norm);
    } else {
      const DayBatch batch = make_batch(days.pointers());
      const std::vector<double> base = baseline_costs(policy, batch, days.days.size(), objective);
      if (teacher >= 0)
        f = amdkd_step(policy, teachers_[static_cast<size_t>(teacher)].policy, optimizer, batch, base, objective,
                       penalty_, r_.rl_weight, &generator, r_.clip_norm);
      else
        f = reinforce_step(policy, optimizer, batch, base, objective, penalty_, &generator, r_.clip_norm);
      if (!baseline_) ema_ = ema_ ? r_.ema_beta * *ema_ + (1 - r_.ema_beta) * f.mean_cost : f.mean_cost;
    }
    cost_sum_ += f.mean_cost;
    baseline_sum_ += f.mean_baseline;
  }
  std::string running_figures(int done) const override {
    return fmt::format("cost {:.4f} (baseline {:.4f})", cost_sum_ / done, baseline_sum_ / done);
  }
  RlEpochFigures end_epoch(Policy& policy, int, int done) override {
    RlEpochFigures f;
    f.train_cost = cost_sum_ / std::max(1, done);
    f.baseline_cost = baseline_sum_ / std::max(1, done);
    if (am_like_) update_rollout_baseline(policy, f);
    const Validation v = validate(policy, valid_, r_.batch, penalty_);
    f.valid_ot = v.ot;
    f.valid_viol_pct = v.viol;
    f.valid_viol_repair_pct = v.viol_repair;
    f.valid_cost = v.cost;
    if (!teachers_.empty()) f.teacher_mix = mix_text(teachers_, teacher_counts_);
    cost_sum_ = baseline_sum_ = 0;
    std::fill(teacher_counts_.begin(), teacher_counts_.end(), 0);
    return f;
  }
  std::string epoch_line(const RlEpochFigures& f) const override {
    return fmt::format(
        "train: epoch {} done: cost {:.4f} (baseline {:.4f}); valid: cost {:.4f}, Viol. {:.1f}% as decoded, {:.1f}% "
        "after repair, mean OT {:.4f}{}",
        f.epoch, f.train_cost, f.baseline_cost, f.valid_cost, f.valid_viol_pct, f.valid_viol_repair_pct, f.valid_ot,
        am_like_ && f.epoch > 1
            ? fmt::format(", t-test p {:.3g}{}", f.t_test_p, f.baseline_replaced ? " (baseline replaced)" : "")
            : "");
  }
  // Lower is better: Viol.% after repair, then mean OT, then Viol.% as decoded.
  bool better(const RlEpochFigures& a, const RlEpochFigures& b) const override {
    if (a.valid_viol_repair_pct != b.valid_viol_repair_pct) return a.valid_viol_repair_pct < b.valid_viol_repair_pct;
    if (a.valid_ot != b.valid_ot) return a.valid_ot < b.valid_ot;
    return a.valid_viol_pct < b.valid_viol_pct;
  }
  std::string curve_csv(const std::vector<RlEpochFigures>& history) const override {
    std::string s =
        "epoch,steps,train_cost,baseline_cost,valid_cost,valid_ot,valid_viol_pct,valid_viol_repair_pct,"
        "baseline_replaced,t_test_p,teacher_mix,seconds\n";
    for (const RlEpochFigures& f : history)
      s += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.2f},{:.2f},{},{:.4g},{},{:.1f}\n", f.epoch, f.steps,
                       f.train_cost, f.baseline_cost, f.valid_cost, f.valid_ot, f.valid_viol_pct,
                       f.valid_viol_repair_pct, f.baseline_replaced ? 1 : 0, f.t_test_p, f.teacher_mix, f.seconds);
    return s;
  }

 private:
  void say(const std::string& line) const {
    if (r_.on_message) r_.on_message(line);
  }

  void set_teacher_probabilities(Policy& policy, int epoch) {
    teacher_p_.clear();
    policy->eval();
    std::vector<double> gaps;
    for (Teacher& t : teachers_) {
      const double student = mean_of(greedy_costs_of(policy, t.gap_days, r_.batch, penalty_));
      const double teacher = mean_of(t.gap_costs);
      gaps.push_back(teacher > 0 ? student / teacher - 1 : 0);
    }
    const double top = *std::max_element(gaps.begin(), gaps.end());
    double z = 0;
    for (double g : gaps) z += std::exp((g - top) / kGapTemperature);
    std::string text;
    for (size_t i = 0; i < gaps.size(); ++i) {
      teacher_p_.push_back(std::exp((gaps[i] - top) / kGapTemperature) / z);
      text += fmt::format("{}{} gap {:.2f}% p {:.2f}", i ? ", " : "", gen::family_name(teachers_[i].family),
                          100 * gaps[i], teacher_p_.back());
    }
    say(fmt::format("train: epoch {}: student vs teachers: {}", epoch, text));
  }

  // AMDKD: the step's teacher, drawn by this epoch's probabilities (and counted).
  int draw_teacher(uint64_t step_key) {
    Rng draw(stream_seed(r_.seed, kTeacherDraw, step_key, 0));
    double u = draw.uniform01(), acc = 0;
    int teacher = static_cast<int>(teachers_.size()) - 1;
    for (size_t i = 0; i < teacher_p_.size(); ++i)
      if (u < (acc += teacher_p_[i])) {
        teacher = static_cast<int>(i);
        break;
      }
    ++teacher_counts_[static_cast<size_t>(teacher)];
    return teacher;
  }

  // AM, AMDKD: the rollout baseline's greedy costs, or in the warm-up the
  // moving average (the very first batch: its own greedy rollout).
  std::vector<double> baseline_costs(Policy& policy, const DayBatch& batch, size_t days, const Objective& objective) {
    if (baseline_) return greedy_costs(*baseline_, batch, objective, penalty_);
    if (ema_) return std::vector<double>(days, *ema_);
    torch::NoGradGuard no_grad;
    return greedy_costs(policy, batch, objective, penalty_);
  }

  // The evaluation days of the rollout baseline's t-test, and its costs on them.
  void draw_eval_days() {
    std::vector<uint64_t> seeds;
    for (int i = 0; i < r_.eval_days; ++i)
      seeds.push_back(
          stream_seed(r_.seed, kEvalDays, static_cast<uint64_t>(eval_generation_), static_cast<uint64_t>(i)));
    eval_ = generate_days(family_, r_.users, r_.vehicles, seeds);
    baseline_eval_costs_ = greedy_costs_of(*baseline_, eval_, r_.batch, penalty_);
  }

  // AM, AMDKD at an epoch's end: the warm-up's end makes the policy the
  // rollout baseline; later the policy replaces it when the t-test says so.
  void update_rollout_baseline(Policy& policy, RlEpochFigures& f) {
    if (!baseline_) {
      baseline_ = clone_policy(policy);
      draw_eval_days();
    } else {
      const std::vector<double> candidate = greedy_costs_of(policy, eval_, r_.batch, penalty_);
      f.t_test_p = paired_t_test_lower(candidate, baseline_eval_costs_).p;
      if (candidate_replaces_baseline(candidate, baseline_eval_costs_)) {
        f.baseline_replaced = true;
        baseline_ = clone_policy(policy);
        ++eval_generation_;  // fresh evaluation days, so that the test does not overfit them
        draw_eval_days();
      }
    }
    (*baseline_)->eval();
    save_model(baseline_path_, *baseline_, {{"algo", r_.algo}, {"role", "rollout baseline"}});
    has_baseline_ = true;
  }

  const RlTrainRequest& r_;
  const gen::Family family_;
  const bool am_like_;
  const double penalty_;
  std::vector<Teacher>& teachers_;
  const torch::Device device_;
  const std::string baseline_path_;
  Days valid_, eval_;
  std::optional<Policy> baseline_;
  std::vector<double> baseline_eval_costs_;
  // The position's part of the algorithm (last.pt's meta).
  double cost_sum_ = 0, baseline_sum_ = 0;  // over this epoch's steps so far
  std::optional<double> ema_;               // the warm-up baseline
  int eval_generation_ = 0;                 // which evaluation days the rollout baseline is tested on
  bool has_baseline_ = false;               // baseline.pt holds the rollout baseline
  std::vector<int> teacher_counts_;         // this epoch's
  std::vector<double> teacher_p_;           // this epoch's teacher probabilities (set at its start)
};

}  // namespace

RlTrainSummary train_rl(const RlTrainRequest& r) {
  check_request(r);
  const double penalty = r.algo != "pomo" ? r.vehicle_penalty : 0.0;
  LoopRequest loop = loop_request(r);
  loop.run_files = {"last.pt", "best.pt", "baseline.pt", "curve.csv", "config.json"};
  loop.device = training_device(r.threads);
  loop.config.d_h = r.d_h;
  loop.config.layers = r.layers;
  loop.config.heads = r.heads;
  loop.config.ff_hidden = r.ff_hidden;
  loop.config.inc_width = r.inc_width > 0 ? r.inc_width : r.users;
  loop.config.inc_all = r.inc_all;
  loop.config.state_width = r.fleet_context ? DecodeContext::kSize : DecodeContext::kPaperSize;
  std::vector<Teacher> teachers = load_teachers(r, loop.config, loop.device, penalty);
  loop.meta = {{"settings", settings_json(r, loop.config, teachers)},
               {"trained_users", std::vector<int>{r.users}},
               {"features", kFeaturesVersion},
               {"algo", r.algo}};
  Reinforce reinforce(r, teachers, loop.device);
  return run_training_loop(loop, reinforce);
}

}  // namespace nctd::learn
