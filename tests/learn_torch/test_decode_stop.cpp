// Issue 31, item 13 for the learned methods: their decodings poll the stop token. The first decoding (the
// model's greedy one, the RL methods' first chunk) completes under a time limit, so that a method answers,
// but an interrupt stops it; POMO's starts and --samples decode in chunks, stopped between and inside them.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <atomic>
#include <chrono>

#include "core/objective.h"
#include "learn/torch/decoding.h"
#include "learn/torch/inference.h"
#include "learn/torch/reinforce.h"
#include "learn/torch/rl_inference.h"
#include "support/test_support.h"
#include "torch_fixtures.h"

namespace nctd {
namespace {

using learn::Policy;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

TEST(DecodeStop, AnInterruptStopsTheGreedyDecodingATimeLimitDoesNot) {
  torch::manual_seed(3);
  Policy policy(testing::small_policy_config(20));
  policy->eval();
  torch::NoGradGuard no_grad;
  const Instance day = testing::random_policy_day(7, 200);
  const Objective objective = Objective::of(day);
  // A time limit already passed: the greedy decoding still runs to its end (one iteration, a plan to judge).
  StopToken late({.time_limit_s = 0});
  auto t = std::chrono::steady_clock::now();
  const learn::Algorithm1Result greedy = learn::algorithm1(policy, day, objective, 100, 1, late);
  const double greedy_s = seconds_since(t);
  EXPECT_EQ(greedy.iterations, 1);
  EXPECT_FALSE(greedy.cut_short);
  EXPECT_FALSE(greedy.greedy_outcome.empty());
  // An interrupt (SIGTERM, a service hang-up) stops it: no iteration, no plan, at once.
  const std::atomic<bool> interrupted{true};
  StopToken stop({.time_limit_s = 60}, &interrupted);
  t = std::chrono::steady_clock::now();
  const learn::Algorithm1Result cut = learn::algorithm1(policy, day, objective, 100, 1, stop);
  EXPECT_EQ(cut.iterations, 0);
  EXPECT_TRUE(cut.cut_short);
  EXPECT_FALSE(cut.plan);
  EXPECT_EQ(stop.reason(), StopReason::Interrupted);
  EXPECT_LT(seconds_since(t), 0.5 * greedy_s) << "greedy " << greedy_s << " s";
}

// One encoder pass is the longest step a decoding takes (about 30 s at N = 5000): the stop is polled before each
// of its layers, and a decoding stopped there returns no plans.
TEST(DecodeStop, TheEncoderPollsBeforeEachLayer) {
  torch::manual_seed(5);
  learn::PolicyConfig config = testing::small_policy_config(20);
  config.layers = 3;
  Policy policy(config);
  policy->eval();
  torch::NoGradGuard no_grad;
  const Instance day = testing::random_policy_day(11, 30);
  const learn::DayBatch batch = learn::make_batch({&day});
  const torch::Tensor in = learn::node_inputs(batch, config);
  int polls = 0;
  EXPECT_TRUE(policy->encode(in, [&] { return ++polls > 4; }).nodes.defined());  // 3 layers + the end: 4 polls
  EXPECT_EQ(polls, 4);
  polls = 0;
  EXPECT_FALSE(policy->encode(in, [&] { return ++polls > 2; }).nodes.defined());  // stopped before layer 3
  EXPECT_EQ(polls, 3);
  EXPECT_TRUE(torch::equal(policy->encode(in).nodes, policy->encode(in, [] { return false; }).nodes));
  polls = 0;
  EXPECT_TRUE(learn::decode(policy, batch, true, nullptr, [&] { return ++polls > 2; }).empty());
}

// Issue 31, 13b: a large day's attention is computed in blocks of query rows, the stop polled between them; the
// blocks give what one block gives.
TEST(DecodeStop, ALargeLayersAttentionIsComputedInBlocksPolledBetween) {
  torch::manual_seed(6);
  torch::NoGradGuard no_grad;
  learn::EncoderLayer layer(16, 4, 32);
  layer->eval();
  const torch::Tensor h = torch::randn({2, 41, 16});
  const torch::Tensor whole = layer->forward(h);
  int polls = 0;
  const auto counted = [&] { return ++polls > 1000; };
  // 2 x 4 x 41 rows of 41 entries; 2 000 entries: 6 rows a block, 7 blocks.
  const torch::Tensor blocked = layer->forward(h, counted, 2000);
  EXPECT_EQ(polls, 7);
  ASSERT_TRUE(blocked.defined());
  EXPECT_TRUE(torch::allclose(whole, blocked, 1e-5, 1e-6));
  polls = 0;
  EXPECT_FALSE(layer
                   ->forward(
                       h, [&] { return ++polls > 3; }, 2000)
                   .defined());  // stopped before block 4
  EXPECT_EQ(polls, 4);
  polls = 0;
  EXPECT_TRUE(layer->forward(h, counted).defined());  // one block: no poll, exactly as before
  EXPECT_EQ(polls, 0);
  EXPECT_TRUE(torch::equal(layer->forward(h), whole));
}

TEST(DecodeStop, PomoAndSamplesDecodeInChunksStoppedBetweenThem) {
  torch::manual_seed(4);
  Policy policy(testing::small_policy_config(20));
  policy->eval();
  const int n = 60;
  const Instance day = testing::random_policy_day(9, n);
  const Objective objective = Objective::of(day);
  const int chunk = static_cast<int>(learn::kChunkCells / ((n + 1) * (n + 1)));  // 70 rollouts at N = 60
  const int starts = static_cast<int>(learn::possible_starts(day).size());
  ASSERT_GT(starts, 1);
  ASSERT_LE(starts, chunk);
  learn::RlDecodeOptions o;
  o.algo = "pomo";
  StopToken unstopped;
  o.stop = &unstopped;
  EXPECT_EQ(learn::rl_decode(policy, day, objective, o).decodings, 8 * starts);  // all of them, in 8 chunks
  // A time limit already passed: the first chunk (augmentation 0's starts) completes, the next is not begun.
  StopToken late({.time_limit_s = 0});
  o.stop = &late;
  learn::RlDecodeResult r = learn::rl_decode(policy, day, objective, o);
  EXPECT_EQ(r.decodings, starts);
  EXPECT_TRUE(r.cut_short);
  o.first_completes = false;  // a later run of --runs: nothing decoded
  EXPECT_EQ(learn::rl_decode(policy, day, objective, o).decodings, 0);
  o.first_completes = true;
  // --samples 1000 were one batch of 1000 rollouts: now chunks of 70, the first one complete.
  o.algo = "am";
  o.samples = 1000;
  r = learn::rl_decode(policy, day, objective, o);
  EXPECT_EQ(r.decodings, chunk);
  EXPECT_TRUE(r.cut_short);
  // An interrupt stops the first chunk too.
  const std::atomic<bool> interrupted{true};
  StopToken stop({.time_limit_s = 60}, &interrupted);
  o.stop = &stop;
  r = learn::rl_decode(policy, day, objective, o);
  EXPECT_EQ(r.decodings, 0);
  EXPECT_TRUE(r.cut_short);
  EXPECT_FALSE(r.plan);
}

}  // namespace
}  // namespace nctd
