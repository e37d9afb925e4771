#include "learn/torch/training_loop.h"

#include <algorithm>

#include "io/files.h"

namespace nctd::learn {

using nlohmann::json;

torch::Device training_device(int threads) {
  torch::set_num_threads(run_threads(threads));
  return default_device();
}

json loop_position_json(const LoopPosition& p, const json& history, const LoopRequest& r) {
  return {{"epochs_done", p.epochs_done}, {r.steps_done_key, p.steps_done}, {"steps", p.steps}, {"seconds", p.seconds},
          {"history", history},           {"best_epoch", p.best_epoch}};
}

LoopPosition loop_position_from_json(const json& j, const LoopRequest& r) {
  LoopPosition p;
  p.epochs_done = j.at("epochs_done").get<int>();
  p.steps_done = j.at(r.steps_done_key).get<int>();
  p.steps = j.at("steps").get<long>();
  p.seconds = j.at("seconds").get<double>();
  p.best_epoch = j.at("best_epoch").get<int>();
  return p;
}

LoopSession::LoopSession(const LoopRequest& r, double seconds_before) : r_(r), seconds_before_(seconds_before) {}

double LoopSession::seconds() const {
  return seconds_before_ + std::chrono::duration<double>(Clock::now() - start_).count();
}

bool LoopSession::should_stop() const {
  return (r_.interrupt && r_.interrupt->load()) || (r_.stop_after_steps >= 0 && steps_ >= r_.stop_after_steps);
}

bool LoopSession::progress_due() {
  if (std::chrono::duration<double>(Clock::now() - last_line_).count() < r_.progress_interval_s) return false;
  last_line_ = Clock::now();
  return true;
}

std::string LoopSession::progress_line(int epoch, int done, int in_epoch, const std::string& running_figures) const {
  const double rate = steps_ / std::max(1e-9, std::chrono::duration<double>(Clock::now() - start_).count());
  const double left_epoch = (in_epoch - done) / rate;
  const double left_run = left_epoch + static_cast<double>(r_.epochs - epoch) * in_epoch / rate;
  return fmt::format("train: epoch {}/{}, {} {}/{}, {}, {:.2f} steps/s, epoch ETA {}, run ETA {} [{}]", epoch,
                     r_.epochs, r_.step_word, done, in_epoch, running_figures, rate, format_duration(left_epoch),
                     format_duration(left_run), format_duration(seconds()));
}

void write_side_files(const std::string& directory, const std::string& curve_csv, const json& meta) {
  io::write_text_file_atomic(directory + "/curve.csv", curve_csv);
  io::write_text_file_atomic(directory + "/config.json", meta.dump(2) + "\n");
}

}  // namespace nctd::learn
