#pragma once
// Checks on training runs shared by the tests of both trainers
// (test_training: supervised; test_rl_training: AM, POMO, AMDKD), which run
// one training loop (learn/torch/training_loop.h) and so owe the same
// files, the same resuming and the same refusals. Train: learn::train or
// learn::train_rl.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "learn/torch/checkpoint.h"
#include "support/temp_dir.h"
#include "support/test_support.h"

namespace nctd::testing {

// The tests' run: a tiny model (d_h 16, 2 heads, 1 layer, ff 32), 3 epochs,
// Adam lr 1e-3, one thread.
template <class Request>
void make_tiny(Request& r) {
  r.d_h = 16;
  r.heads = 2;
  r.layers = 1;
  r.ff_hidden = 32;
  r.epochs = 3;
  r.learning_rate = 1e-3;
  r.threads = 1;
}

// The curve without its last column (seconds: a measurement).
inline std::string curve_without_seconds(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

inline void expect_same_weights(const std::string& a, const std::string& b) {
  learn::LoadedModel ma = learn::load_model(a), mb = learn::load_model(b);
  const auto pa = ma.policy->named_parameters(), pb = mb.policy->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
}

// The run directory holds `files`, and curve.csv a header and one row per epoch.
inline void expect_run_files(const std::string& directory, std::initializer_list<const char*> files, int epochs) {
  for (const char* f : files) EXPECT_TRUE(std::filesystem::exists(directory + "/" + f)) << f;
  const std::string curve = read_file(directory + "/curve.csv");
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), epochs + 1);
  EXPECT_EQ(curve.substr(0, 6), "epoch,");
}

// The request refused with an InputError whose message holds `words`.
template <class Train, class Request>
void expect_refused(Train train, const Request& request, const std::string& words) {
  try {
    train(request);
    FAIL() << "accepted; expected a refusal mentioning " << words;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// request(directory): a run of 3 epochs of 3 steps. Stopped after 4 steps
// (mid-epoch 2) and rerun, it ends where the same run uninterrupted does:
// the same curve (seconds aside) and the same weights in `weight_files`.
template <class Train, class MakeRequest>
void expect_resumed_run_continues_exactly(Train train, MakeRequest request, const TempDir& run,
                                          const std::vector<std::string>& weight_files) {
  train(request(run / "whole"));
  auto first = request(run / "parts");
  first.stop_after_steps = 4;
  const auto a = train(first);
  EXPECT_TRUE(a.interrupted);
  EXPECT_EQ(a.history.size(), 1u);
  const auto b = train(request(run / "parts"));
  EXPECT_TRUE(b.resumed);
  EXPECT_FALSE(b.interrupted);
  EXPECT_EQ(curve_without_seconds(run / "parts/curve.csv"), curve_without_seconds(run / "whole/curve.csv"));
  for (const std::string& f : weight_files) expect_same_weights(run / ("parts/" + f), run / ("whole/" + f));
}

// A rerun with one setting changed (change(request)) is refused by the
// setting's name; with --force it starts afresh.
template <class Train, class Request, class Change>
void expect_other_settings_refused(Train train, Request request, Change change, const std::string& setting) {
  request.epochs = 1;
  train(request);
  change(request);
  expect_refused(train, request, setting);
  request.force = true;
  EXPECT_FALSE(train(request).resumed);
}

}  // namespace nctd::testing
