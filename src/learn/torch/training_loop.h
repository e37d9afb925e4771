#pragma once
// The one resumable training loop of every `nctd train --algo` (the
// supervised trainer, learn/torch/training.h; AM, POMO and AMDKD,
// learn/torch/rl_training.h), after rl4co's one trainer with the algorithms
// plugged in. The loop does what every run does alike: the run directory
// (made, locked, emptied with --force), the policy from
// torch::manual_seed(seed), Adam, resuming from last.pt (settings compared,
// weights, optimiser state and position restored), the stop token (an
// interrupt or stop_after_steps: last.pt keeps everything done), progress
// lines with ETAs, and after every epoch the history, best.pt, last.pt,
// curve.csv and config.json. The algorithm (TrainingAlgorithm) does its
// steps, its running figures, its validation and its part of the position.
#include <fmt/core.h>
#include <torch/torch.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/clock.h"
#include "learn/run_directory.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/policy.h"
#include "learn/training_summary.h"

namespace nctd::learn {

// What the loop needs of a request; loop_request() copies the fields every
// train request has, the trainer sets the rest.
struct LoopRequest {
  std::string directory;
  std::vector<std::string> run_files;  // every file a run writes, removed by --force
  bool force = false;
  int epochs = 1;
  double learning_rate = 1e-4;
  uint64_t seed = 1;
  PolicyConfig config;
  torch::Device device = torch::kCPU;
  // The meta of last.pt, best.pt and config.json but the position, threads
  // and device; its "settings" are what a resumed run must have.
  nlohmann::json meta;
  // What the algorithm calls one step, in the messages ("batch") and in the
  // position's key ("batches_done"): runs saved before the loop keep resuming.
  std::string step_word = "step";
  std::string steps_done_key = "steps_done";
  const std::atomic<bool>* interrupt = nullptr;
  long stop_after_steps = -1;
  double progress_interval_s = 5;
  std::function<void(const std::string&)> on_message;

  void say(const std::string& line) const {
    if (on_message) on_message(line);
  }
};

template <class Request>
LoopRequest loop_request(const Request& r) {
  LoopRequest q;
  q.directory = r.directory;
  q.force = r.force;
  q.epochs = r.epochs;
  q.learning_rate = r.learning_rate;
  q.seed = r.seed;
  q.interrupt = r.interrupt;
  q.stop_after_steps = r.stop_after_steps;
  q.progress_interval_s = r.progress_interval_s;
  q.on_message = r.on_message;
  return q;
}

// LibTorch's intra-op threads set for the run (learn/run_directory.h,
// run_threads), and the device it trains on.
torch::Device training_device(int threads);

// What the loop plugs in. Figures: one epoch's row of the curve, with the
// fields epoch, steps and seconds, which the loop fills, and to_json /
// from_json (nlohmann) for the position's history.
template <class Figures>
class TrainingAlgorithm {
 public:
  virtual ~TrainingAlgorithm() = default;

  // Settings as resuming compares them (paths, for instance, are information only).
  virtual nlohmann::json comparable(nlohmann::json settings) const = 0;
  // The algorithm's part of last.pt's position (running sums, baselines), beside the loop's.
  virtual void save_position(nlohmann::json& position) const = 0;
  virtual void restore_position(const nlohmann::json& position) = 0;
  // Once the policy and the optimiser stand, new or resumed, before the first step.
  virtual void start(Policy& policy) = 0;
  // An epoch's start, fresh (first_step 0) or resumed within it: how many steps the epoch has.
  virtual int begin_epoch(Policy& policy, int epoch, int first_step) = 0;
  // One optimiser step (the policy in training mode).
  virtual void step(Policy& policy, torch::optim::Optimizer& optimizer, int epoch, int index) = 0;
  // The progress line's figures ("loss 0.1234") after `done` steps of the epoch.
  virtual std::string running_figures(int done) const = 0;
  // The finished epoch's figures but epoch, steps and seconds (the policy in
  // evaluation mode); the running sums start again.
  virtual Figures end_epoch(Policy& policy, int epoch, int done) = 0;
  // "train: epoch E done: ...", which the loop ends with " (best) [time]".
  virtual std::string epoch_line(const Figures& figures) const = 0;
  // Which epoch best.pt keeps: a better than b.
  virtual bool better(const Figures& a, const Figures& b) const = 0;
  virtual std::string curve_csv(const std::vector<Figures>& history) const = 0;
};

// Where a run stands, the algorithm's part aside; saved in last.pt's meta.
struct LoopPosition {
  int epochs_done = 0;
  int steps_done = 0;  // of epoch epochs_done + 1
  long steps = 0;      // all epochs
  double seconds = 0;  // training wall clock of earlier sessions and this one up to now
  int best_epoch = 0;
};
nlohmann::json loop_position_json(const LoopPosition& p, const nlohmann::json& history, const LoopRequest& r);
LoopPosition loop_position_from_json(const nlohmann::json& j, const LoopRequest& r);

// This session of the run: the training clock across sessions, the stop
// token and the pace of the progress lines.
class LoopSession {
 public:
  LoopSession(const LoopRequest& r, double seconds_before);
  double seconds() const;  // of every session so far
  bool should_stop() const;
  void count_step() { ++steps_; }
  // At most one progress line a progress_interval_s: true when one is due (and counted as said).
  bool progress_due();
  // "train: epoch E/epochs, step done/in_epoch, <figures>, rate, ETAs [clock]".
  std::string progress_line(int epoch, int done, int in_epoch, const std::string& running_figures) const;

 private:
  using Clock = std::chrono::steady_clock;
  const LoopRequest& r_;
  double seconds_before_;
  Clock::time_point start_ = Clock::now(), last_line_ = Clock::now() - std::chrono::hours(1);
  long steps_ = 0;
};

// curve.csv and config.json (the meta, for people).
void write_side_files(const std::string& directory, const std::string& curve_csv, const nlohmann::json& meta);

template <class Figures>
TrainingSummary<Figures> run_training_loop(const LoopRequest& r, TrainingAlgorithm<Figures>& algorithm) {
  using nlohmann::json;
  make_run_directory(r.directory);
  const RunLock lock(r.directory);
  if (r.force) remove_run_files(r.directory, r.run_files);
  const std::string last_path = r.directory + "/last.pt", best_path = r.directory + "/best.pt";

  torch::manual_seed(r.seed);
  Policy policy(r.config);
  policy->to(r.device);
  LoopPosition pos;
  TrainingSummary<Figures> summary;
  summary.device = device_name(r.device);
  if (std::filesystem::exists(last_path) && !r.force) {
    LoadedModel saved = load_model(last_path, r.device);
    refuse_other_settings(algorithm.comparable(saved.meta.value("settings", json::object())),
                          algorithm.comparable(r.meta.at("settings")), r.directory);
    policy = saved.policy;
    const json& position = saved.meta.at("position");
    pos = loop_position_from_json(position, r);
    summary.history = position.at("history").get<std::vector<Figures>>();
    algorithm.restore_position(position);
    summary.resumed = true;
    if (const std::string w = thread_change_warning(saved.meta, torch::get_num_threads()); !w.empty()) r.say(w);
    r.say(fmt::format("train: resuming {} at epoch {} {} {} ({} steps done)", r.directory, pos.epochs_done + 1,
                      r.step_word, pos.steps_done, pos.steps));
  }
  torch::optim::Adam optimizer(policy->parameters(), torch::optim::AdamOptions(r.learning_rate));
  if (summary.resumed) load_optimizer(last_path, optimizer, r.device);
  algorithm.start(policy);

  auto meta = [&] {
    json position = loop_position_json(pos, json(summary.history), r);
    algorithm.save_position(position);
    json m = r.meta;
    m["position"] = position;
    m["threads"] = torch::get_num_threads();
    m["device"] = summary.device;
    return m;
  };
  auto save_last_and_side_files = [&] {
    const json m = meta();
    save_model(last_path, policy, m, &optimizer);
    write_side_files(r.directory, algorithm.curve_csv(summary.history), m);
  };

  LoopSession session(r, pos.seconds);
  for (int epoch = pos.epochs_done + 1; epoch <= r.epochs; ++epoch) {
    const int in_epoch = algorithm.begin_epoch(policy, epoch, pos.steps_done);
    for (int index = pos.steps_done; index < in_epoch; ++index) {
      if (session.should_stop()) {
        pos.seconds = session.seconds();
        save_last_and_side_files();
        summary.best_epoch = pos.best_epoch;
        summary.interrupted = true;
        r.say(fmt::format("train: stopped at epoch {} {} {}; {} keeps everything done, rerun to continue", epoch,
                          r.step_word, index, last_path));
        return summary;
      }
      policy->train();
      algorithm.step(policy, optimizer, epoch, index);
      pos.steps_done = index + 1;
      ++pos.steps;
      session.count_step();
      if (session.progress_due())
        r.say(session.progress_line(epoch, pos.steps_done, in_epoch, algorithm.running_figures(pos.steps_done)));
    }
    policy->eval();
    Figures f = algorithm.end_epoch(policy, epoch, pos.steps_done);
    f.epoch = epoch;
    f.steps = pos.steps;
    f.seconds = session.seconds();
    summary.history.push_back(f);
    pos.epochs_done = epoch;
    pos.steps_done = 0;
    pos.seconds = f.seconds;
    const bool is_best =
        pos.best_epoch == 0 || algorithm.better(f, summary.history[static_cast<size_t>(pos.best_epoch - 1)]);
    if (is_best) pos.best_epoch = epoch;
    // best.pt first: a crash between the two leaves last.pt an epoch behind, which reruns that epoch.
    if (is_best) save_model(best_path, policy, meta());
    save_last_and_side_files();
    r.say(fmt::format("{}{} [{}]", algorithm.epoch_line(f), is_best ? " (best)" : "", format_duration(f.seconds)));
  }
  summary.best_epoch = pos.best_epoch;
  return summary;
}

}  // namespace nctd::learn
