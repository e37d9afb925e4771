#include "learn/torch/training.h"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <cmath>
#include <map>

#include "core/errors.h"
#include "core/objective.h"
#include "core/rng.h"
#include "io/build_instance.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "learn/decode_state.h"
#include "learn/features.h"
#include "learn/label_set.h"
#include "learn/post_process.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "learn/torch/training_loop.h"

namespace nctd::learn {

// The position's history in last.pt: the fields by their names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EpochFigures, epoch, steps, train_loss, valid_loss, valid_viol_pct,
                                   valid_feasible_greedy_pct, valid_ot_ratio, seconds)

namespace {

using nlohmann::json;

struct Day {
  Instance instance;
  std::vector<int> sequence;
  double label_ot = 0;
};

// FNV-1a of the file's bytes: a resumed run must learn from the same labels.
std::string content_hash(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

struct LoadedSets {
  std::vector<Day> days;
  std::vector<std::string> day_hashes;  // of each day's instance (SPEC §7 JSON), to find overlaps
  json identity = json::array();        // per file: content hash and days used (what resuming compares)
  json paths = json::array();           // per file: the path as given (information only)
  int skipped_without_sequence = 0;
};

LoadedSets load_sets(const std::vector<std::string>& paths) {
  LoadedSets out;
  for (const std::string& path : paths) {
    const LabelSet set = read_label_set(path);
    int used = 0;
    for (const LabelRecord& r : set.records) {
      if (!r.sequence) {
        ++out.skipped_without_sequence;
        continue;
      }
      Instance inst = io::build_instance(r.instance);
      try {
        decode_sequence(inst, *r.sequence);  // a label the masks refuse cannot be learnt
      } catch (const InputError& e) {
        throw InputError(path, r.name + ": the decoding masks refuse this label (" + e.what() + ")");
      }
      out.days.push_back({std::move(inst), *r.sequence, r.objective->ot});
      out.day_hashes.push_back(content_hash(io::instance_to_json(r.instance).dump()));
      ++used;
    }
    out.identity.push_back({{"hash", content_hash(io::read_text_file(path))}, {"days", used}});
    out.paths.push_back(path);
  }
  return out;
}

// Epoch e's batches (indices into days): within each N shuffled and cut into
// batches of `size`, then the batches shuffled.
std::vector<std::vector<int>> epoch_batches(const std::vector<Day>& days, int size, uint64_t seed, int epoch) {
  uint64_t mix = seed;
  splitmix64(mix);
  Rng rng(mix ^ (0x9e3779b97f4a7c15ULL * static_cast<uint64_t>(epoch)));
  std::map<int, std::vector<int>> by_n;
  for (int i = 0; i < static_cast<int>(days.size()); ++i) by_n[days[i].instance.num_users()].push_back(i);
  std::vector<std::vector<int>> batches;
  for (auto& [n, idx] : by_n) {
    rng.shuffle(idx);
    for (size_t s = 0; s < idx.size(); s += static_cast<size_t>(size))
      batches.emplace_back(idx.begin() + static_cast<std::ptrdiff_t>(s),
                           idx.begin() + static_cast<std::ptrdiff_t>(std::min(idx.size(), s + size)));
  }
  rng.shuffle(batches);
  return batches;
}

DayBatch batch_of(const std::vector<Day>& days, const std::vector<int>& idx) {
  std::vector<const Instance*> p;
  for (int i : idx) p.push_back(&days[i].instance);
  return make_batch(p);
}

std::vector<std::vector<int>> sequences_of(const std::vector<Day>& days, const std::vector<int>& idx) {
  std::vector<std::vector<int>> s;
  for (int i : idx) s.push_back(days[i].sequence);
  return s;
}

struct Validation {
  double loss = 0, viol_pct = 0, feasible_greedy_pct = 0, ot_ratio = 0;
};

Validation validate(Policy& policy, const std::vector<Day>& days, int batch) {
  torch::NoGradGuard no_grad;
  Validation v;
  double loss_sum = 0, step_count = 0, model_ot = 0, label_ot = 0;
  int violated = 0, greedy_feasible = 0;
  std::map<int, std::vector<int>> by_n;
  for (int i = 0; i < static_cast<int>(days.size()); ++i) by_n[days[i].instance.num_users()].push_back(i);
  for (const auto& [n, idx] : by_n) {
    for (size_t s = 0; s < idx.size(); s += static_cast<size_t>(batch)) {
      const std::vector<int> chunk(idx.begin() + static_cast<std::ptrdiff_t>(s),
                                   idx.begin() + static_cast<std::ptrdiff_t>(std::min(idx.size(), s + batch)));
      const DayBatch b = batch_of(days, chunk);
      int64_t steps = 0;
      loss_sum += teacher_forcing_loss(policy, b, sequences_of(days, chunk), &steps).item<double>() *
                  static_cast<double>(steps);
      step_count += static_cast<double>(steps);
      const std::vector<Solution> plans = decode(policy, b, /*greedy=*/true);
      for (size_t k = 0; k < chunk.size(); ++k) {
        const Day& day = days[chunk[k]];
        const Objective objective(Objective::weights_of(day.instance.params()));
        const PostProcessed pp = post_process(day.instance, plans[k], objective);
        if (pp.feasible() && !pp.repaired) ++greedy_feasible;
        if (!pp.feasible()) {
          ++violated;
          continue;
        }
        model_ot += pp.evaluation.ot;
        label_ot += day.label_ot;
      }
    }
  }
  const double count = static_cast<double>(std::max<size_t>(days.size(), 1));
  v.loss = step_count > 0 ? loss_sum / step_count : 0;  // mean over every step of every day (B x T)
  v.viol_pct = 100.0 * violated / count;
  v.feasible_greedy_pct = 100.0 * greedy_feasible / count;
  v.ot_ratio = label_ot > 0 ? model_ot / label_ot : 0;
  return v;
}

// The settings that shape the curve; a resumed run must have the same.
json settings_json(const TrainRequest& r, const PolicyConfig& config, const LoadedSets& train,
                   const LoadedSets& valid) {
  return {{"labels", train.identity},
          {"label_paths", train.paths},
          {"validation", r.valid_sets.empty() ? json("every 20th training day") : valid.identity},
          {"features", kFeaturesVersion},
          {"policy", policy_config_json(config)},
          {"batch", r.batch},
          {"learning_rate", r.learning_rate},
          {"seed", std::to_string(r.seed)}};
}

// The supervised step plugged into the training loop: teacher forcing along
// epoch e's batches (epoch_batches), Adam; after the epoch the validation.
class Supervised final : public TrainingAlgorithm<EpochFigures> {
 public:
  Supervised(const TrainRequest& r, const std::vector<Day>& train_days, const std::vector<Day>& valid_days,
             std::string intro)
      : r_(r), train_days_(train_days), valid_days_(valid_days), intro_(std::move(intro)) {}

  // Label sets by content (not by the path they were named by), and the
  // features of runs saved before the version was recorded as the first definition.
  json comparable(json settings) const override {
    for (const char* key : {"labels", "validation"})
      if (settings.contains(key) && settings[key].is_array())
        for (json& set : settings[key]) set.erase("path");
    if (!settings.contains("features")) settings["features"] = "nctd-features/1";
    settings.erase("label_paths");  // information only
    return settings;
  }
  void save_position(json& position) const override { position["loss_sum"] = loss_sum_; }
  void restore_position(const json& position) override { loss_sum_ = position.at("loss_sum").get<double>(); }
  void start(Policy&) override {
    if (r_.on_message) r_.on_message(intro_);
  }
  int begin_epoch(Policy&, int epoch, int) override {
    batches_ = epoch_batches(train_days_, r_.batch, r_.seed, epoch);
    return static_cast<int>(batches_.size());
  }
  void step(Policy& policy, torch::optim::Optimizer& optimizer, int, int index) override {
    const std::vector<int>& batch = batches_[static_cast<size_t>(index)];
    const torch::Tensor loss =
        teacher_forcing_loss(policy, batch_of(train_days_, batch), sequences_of(train_days_, batch));
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    loss_sum_ += loss.item<double>();
  }
  std::string running_figures(int done) const override { return fmt::format("loss {:.4f}", loss_sum_ / done); }
  EpochFigures end_epoch(Policy& policy, int, int done) override {
    EpochFigures f;
    f.train_loss = loss_sum_ / std::max(1, done);
    loss_sum_ = 0;
    const Validation v = validate(policy, valid_days_, r_.batch);
    f.valid_loss = v.loss;
    f.valid_viol_pct = v.viol_pct;
    f.valid_feasible_greedy_pct = v.feasible_greedy_pct;
    f.valid_ot_ratio = v.ot_ratio;
    return f;
  }
  std::string epoch_line(const EpochFigures& f) const override {
    return fmt::format(
        "train: epoch {} done: loss {:.4f}, valid loss {:.4f}, Viol. {:.1f}%, greedy feasible {:.1f}%, OT ratio "
        "{:.4f}",
        f.epoch, f.train_loss, f.valid_loss, f.valid_viol_pct, f.valid_feasible_greedy_pct, f.valid_ot_ratio);
  }
  // Lower is better: the validation loss (the cross-entropy on the labels, which the training lowers), then
  // Viol.% and OT. Not Viol.% first (as before issue 33): one greedy decoding + Algorithm 3 per validation day is
  // noisy (3-6 points between epochs on 196 tight days) and did not follow what Algorithm 1 then does: on the
  // held-out valley-sim N = 20 days, the epoch best by that Viol.% (1, 50.5 %) gave Algorithm 1 Viol. 10 % and
  // OT 1.162 x the optima, epoch 31 (55.1 %, lower loss) 6 % and 1.120 (docs/results/learned.md).
  bool better(const EpochFigures& a, const EpochFigures& b) const override {
    if (a.valid_loss != b.valid_loss) return a.valid_loss < b.valid_loss;
    if (a.valid_viol_pct != b.valid_viol_pct) return a.valid_viol_pct < b.valid_viol_pct;
    return a.valid_ot_ratio < b.valid_ot_ratio;
  }
  std::string curve_csv(const std::vector<EpochFigures>& history) const override {
    std::string s =
        "epoch,steps,train_loss,valid_loss,valid_viol_pct,valid_feasible_greedy_pct,valid_ot_ratio,seconds\n";
    for (const EpochFigures& f : history)
      s += fmt::format("{},{},{:.6f},{:.6f},{:.2f},{:.2f},{:.6f},{:.1f}\n", f.epoch, f.steps, f.train_loss,
                       f.valid_loss, f.valid_viol_pct, f.valid_feasible_greedy_pct, f.valid_ot_ratio, f.seconds);
    return s;
  }

 private:
  const TrainRequest& r_;
  const std::vector<Day>& train_days_;
  const std::vector<Day>& valid_days_;
  std::string intro_;
  std::vector<std::vector<int>> batches_;  // this epoch's
  double loss_sum_ = 0;                    // over its steps so far
};

}  // namespace

TrainSummary train(const TrainRequest& r) {
  if (r.label_sets.empty()) throw InputError("labels", "no label set given");
  if (r.directory.empty()) throw InputError("--dir", "a run directory is needed");
  if (r.batch < 1) throw InputError("--batch", "at least 1");
  if (r.epochs < 1) throw InputError("--epochs", "at least 1");
  if (!(r.learning_rate > 0) || !std::isfinite(r.learning_rate)) throw InputError("--lr", "a positive number");
  auto say = [&](const std::string& line) {
    if (r.on_message) r.on_message(line);
  };

  LoadedSets train_sets = load_sets(r.label_sets);
  LoadedSets valid_sets;
  if (!r.valid_sets.empty()) {
    valid_sets = load_sets(r.valid_sets);
    // Validation must be on held-out days: no validation day may be a training day (same instance).
    std::vector<std::string> trained = train_sets.day_hashes;
    std::sort(trained.begin(), trained.end());
    int shared = 0;
    for (const std::string& h : valid_sets.day_hashes) shared += std::binary_search(trained.begin(), trained.end(), h);
    if (shared > 0)
      throw InputError("--valid", std::to_string(shared) + " of the " + std::to_string(valid_sets.days.size()) +
                                      " validation days are also training days: validation must be on held-out days");
  } else {
    std::vector<Day> kept;
    for (size_t i = 0; i < train_sets.days.size(); ++i)
      (i % 20 == 19 ? valid_sets.days : kept).push_back(std::move(train_sets.days[i]));
    train_sets.days = std::move(kept);
  }
  if (train_sets.days.empty()) throw InputError("labels", "no day with a label sequence to learn from");
  const bool validate_on_training = valid_sets.days.empty();
  if (validate_on_training)
    say("train: fewer than 20 days and no --valid set: validating on the training days themselves");
  const std::vector<Day>& valid_days = validate_on_training ? train_sets.days : valid_sets.days;

  int largest_n = 0;
  std::vector<int> sizes;
  for (const Day& d : train_sets.days) {
    largest_n = std::max(largest_n, d.instance.num_users());
    if (std::find(sizes.begin(), sizes.end(), d.instance.num_users()) == sizes.end())
      sizes.push_back(d.instance.num_users());
  }
  std::sort(sizes.begin(), sizes.end());
  std::vector<int> valid_sizes;
  for (const Day& d : valid_days)
    if (std::find(valid_sizes.begin(), valid_sizes.end(), d.instance.num_users()) == valid_sizes.end())
      valid_sizes.push_back(d.instance.num_users());
  std::sort(valid_sizes.begin(), valid_sizes.end());
  for (int n : valid_sizes)
    if (!std::binary_search(sizes.begin(), sizes.end(), n))
      say(fmt::format("train: warning: validation days of N = {}, a size the training days do not have", n));
  PolicyConfig config;
  config.d_h = r.d_h;
  config.layers = r.layers;
  config.heads = r.heads;
  config.ff_hidden = r.ff_hidden;
  config.inc_width = r.inc_width > 0 ? r.inc_width : largest_n;
  config.inc_all = r.inc_all;
  config.state_width = r.fleet_context ? DecodeContext::kSize : DecodeContext::kPaperSize;
  if (config.d_h < 1 || config.heads < 1 || config.d_h % config.heads != 0)
    throw InputError("--d-h", "must be a positive multiple of --heads");
  if (config.layers < 0 || config.ff_hidden < 1) throw InputError("--layers", "layers >= 0 and --ff-hidden >= 1");

  LoopRequest loop = loop_request(r);
  loop.run_files = {"last.pt", "best.pt", "curve.csv", "config.json"};
  loop.config = config;
  loop.device = training_device(r.threads);
  loop.step_word = "batch";
  loop.steps_done_key = "batches_done";
  loop.meta = {{"settings", settings_json(r, config, train_sets, valid_sets)},
               {"policy", policy_config_json(config)},  // save_model sets it too; config.json shows it
               {"trained_users", sizes},
               {"features", kFeaturesVersion},
               {"feature_scaling",
                "x, y: Karney east-west / north-south distance from the day's min corner / d_max (planar: coordinate "
                "differences); TS, TG: (t - day start) / horizon, task: minutes / horizon, day start = earliest "
                "window opening, horizon = latest arrive_by - day start; wheel 0/1; inc rows padded or cut to "
                "inc_width, or with inc_all the degree deg / (1 + deg) and the pairs as an attention bias"},
               {"training_days", train_sets.days.size()}};
  const std::string intro = fmt::format(
      "train: {} training days (N = {}), {} validation days, {} without a sequence skipped; d_h {}, {} layers, {} "
      "heads, incompatibility {}, {} state features, batch {}, lr {}, device {}, {} threads",
      train_sets.days.size(), fmt::join(sizes, "/"), valid_days.size(),
      train_sets.skipped_without_sequence + valid_sets.skipped_without_sequence, config.d_h, config.layers,
      config.heads, config.inc_all ? std::string("of every user") : fmt::format("rows of {} users", config.inc_width),
      config.state_width, r.batch, r.learning_rate, device_name(loop.device), torch::get_num_threads());
  Supervised supervised(r, train_sets.days, valid_days, intro);
  return run_training_loop(loop, supervised);
}

}  // namespace nctd::learn
