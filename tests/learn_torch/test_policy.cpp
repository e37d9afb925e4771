// The LibTorch policy (learn/torch): decoding with random weights never
// breaks a route rule, the policy overfits a few tiny days exactly, a
// checkpoint round trip gives identical outputs, and a label the masks refuse
// is refused.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/rng.h"
#include "io/build_instance.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "support/test_support.h"
#include "torch_fixtures.h"

namespace nctd {
namespace {

using learn::DayBatch;
using learn::Policy;
using learn::PolicyConfig;

Instance random_day(uint64_t seed, int users) { return testing::random_policy_day(seed, users); }
learn::PolicyConfig small_config(int inc_width) { return testing::small_policy_config(inc_width); }

// A valid label: a sequence decoded by seeded random choices among the
// allowed nodes.
std::vector<int> random_valid_sequence(const Instance& inst, uint64_t seed) {
  learn::DecodeState s(inst);
  Rng rng(seed);
  while (!s.finished()) {
    std::vector<int> allowed;
    for (int v = 0; v < inst.num_nodes(); ++v)
      if (s.allowed()[v]) allowed.push_back(v);
    s.step(allowed[rng.below(allowed.size())]);
  }
  return s.sequence();
}

TEST(Policy, SampledDecodingWithRandomWeightsNeverBreaksARouteRule) {
  torch::manual_seed(1);
  Policy policy(small_config(20));
  auto gen = torch::make_generator<torch::CPUGeneratorImpl>(7);
  int days = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    const int n = 5 + static_cast<int>((seed * 11) % 46);  // 5..50, inc rows cut at 20 beyond
    const Instance inst = random_day(seed, n);
    const DayBatch batch = learn::make_batch({&inst});
    for (bool greedy : {true, false}) {
      const Solution plan = learn::decode(policy, batch, greedy, &gen).front();
      std::vector<int> seen(inst.num_users() + 1, 0);
      for (const Route& r : plan.routes) {
        for (int u : r.users) ASSERT_EQ(seen[u]++, 0) << inst.name();
        bool feasible = false;
        if (r.vehicle != kNoVehicle) {
          feasible = route_feasible(inst, r.vehicle, r.users);
        } else {
          for (int k = 0; k < inst.num_vehicles(); ++k) feasible |= route_feasible(inst, k, r.users);
        }
        EXPECT_TRUE(feasible) << inst.name() << (greedy ? " greedy" : " sampled");
      }
    }
    ++days;
  }
  EXPECT_EQ(days, 24);
}

TEST(Policy, OverfitsEightTinyDaysExactly) {
  torch::manual_seed(3);
  std::vector<Instance> days;
  for (uint64_t seed = 1; seed <= 8; ++seed) days.push_back(random_day(100 + seed, 6));
  std::vector<const Instance*> ptrs;
  std::vector<std::vector<int>> labels;
  for (size_t i = 0; i < days.size(); ++i) {
    ptrs.push_back(&days[i]);
    labels.push_back(random_valid_sequence(days[i], i + 1));
  }
  const DayBatch batch = learn::make_batch(ptrs);
  Policy policy(small_config(6));
  torch::optim::Adam adam(policy->parameters(), torch::optim::AdamOptions(3e-3));
  double loss = 0;
  for (int step = 0; step < 400; ++step) {
    adam.zero_grad();
    torch::Tensor l = learn::teacher_forcing_loss(policy, batch, labels);
    l.backward();
    adam.step();
    loss = l.item<double>();
    if (loss < 1e-3) break;
  }
  RecordProperty("final_loss", std::to_string(loss));
  const std::vector<Solution> greedy = learn::decode(policy, batch, true);
  for (size_t i = 0; i < days.size(); ++i)
    EXPECT_EQ(greedy[i].routes, learn::decode_sequence(days[i], labels[i]).routes) << days[i].name();
}

TEST(Policy, CheckpointRoundTripGivesIdenticalOutputs) {
  torch::manual_seed(5);
  const Instance day = random_day(9, 12);
  const DayBatch batch = learn::make_batch({&day});
  Policy a(small_config(12));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("nctd-policy-roundtrip-" + std::to_string(::getpid()) + ".pt"))
          .string();
  learn::save_model(path, a, {{"note", "round trip"}});
  torch::manual_seed(99);  // other initial weights: the load must replace them all
  learn::LoadedModel loaded = learn::load_model(path);
  std::remove(path.c_str());
  Policy b = loaded.policy;
  EXPECT_EQ(loaded.meta["note"], "round trip");
  EXPECT_EQ(b->config().d_h, small_config(12).d_h);
  const std::vector<int> label = random_valid_sequence(day, 1);
  torch::NoGradGuard no_grad;
  EXPECT_EQ(learn::teacher_forcing_loss(a, batch, {label}).item<double>(),
            learn::teacher_forcing_loss(b, batch, {label}).item<double>());
  const torch::Tensor in = learn::node_inputs(batch, small_config(12));
  EXPECT_TRUE(torch::equal(a->encode(in).nodes, b->encode(in).nodes));
}

// Issue 31, item 21: a model file with bytes flipped inside a weight tensor loaded (LibTorch checks no sum)
// and the policy decoded nonsense. The meta's CRC-32 of the weights refuses it, naming the file; a file
// from before the checksum (none recorded) still loads.
// Issue 33: the size-agnostic form (every user's pairs, the fleet-aware state).
learn::PolicyConfig every_pair_config() {
  learn::PolicyConfig c = small_config(1);
  c.inc_all = true;
  c.state_width = learn::DecodeContext::kSize;
  return c;
}

TEST(PolicyEveryPair, SeesAPairBetweenUsersBeyondTheTwentiethWhereTheRowsFormCannot) {
  // Users 25 and 27 of a 30-user day made incompatible (nothing else changes): the inc_all encoder's
  // embeddings of both change, the rows form with inc_width 20 embeds user 25 exactly as before (its row
  // is cut at column 20, and user 27's pairs lie beyond it too).
  torch::manual_seed(8);
  InstanceSpec spec = random_day(21, 30).spec();
  spec.incompatible.clear();
  const Instance plain = io::build_instance(spec);
  spec.incompatible = {{spec.users[24].id, spec.users[26].id}};
  const Instance paired = io::build_instance(spec);
  torch::NoGradGuard no_grad;
  Policy every(every_pair_config());
  every->eval();
  // A zero-initialised pair bias would hide the pair at the start; training moves it, as here.
  for (auto& p : every->named_parameters())
    if (p.key().find("pair_bias") != std::string::npos) p.value().fill_(-2.0);
  const torch::Tensor a = learn::encode_batch(every, learn::make_batch({&plain})).nodes;
  const torch::Tensor b = learn::encode_batch(every, learn::make_batch({&paired})).nodes;
  EXPECT_GT((a[0][25] - b[0][25]).abs().max().item<double>(), 1e-4);
  EXPECT_GT((a[0][27] - b[0][27]).abs().max().item<double>(), 1e-4);
  Policy rows(small_config(20));
  rows->eval();
  const torch::Tensor c = learn::encode_batch(rows, learn::make_batch({&plain})).nodes;
  const torch::Tensor d = learn::encode_batch(rows, learn::make_batch({&paired})).nodes;
  EXPECT_TRUE(torch::equal(c, d));  // blind to the pair: no input it reads changed
}

TEST(PolicyEveryPair, BlockwiseAttentionWithThePairBiasIsExact) {
  torch::manual_seed(9);
  const Instance day = random_day(22, 40);
  const DayBatch batch = learn::make_batch({&day});
  learn::PolicyConfig c = every_pair_config();
  learn::EncoderLayer layer(c.d_h, c.heads, c.ff_hidden, true);
  torch::NoGradGuard no_grad;
  for (auto& p : layer->named_parameters())
    if (p.key().find("pair_bias") != std::string::npos) p.value().uniform_(-3, 3);
  const torch::Tensor h = torch::randn({1, 41, c.d_h});
  const torch::Tensor pairs = learn::incompatible_pairs(batch);
  ASSERT_GT(pairs.sum().item<double>(), 0);
  const torch::Tensor whole = layer->forward(h, {}, learn::EncoderLayerImpl::kAttentionBlockEntries, pairs);
  const torch::Tensor blocks = layer->forward(h, {}, c.heads * 41 * 7, pairs);  // 7 query rows per block
  EXPECT_TRUE(torch::allclose(whole, blocks, 1e-5, 1e-6));
}

TEST(PolicyEveryPair, DecodesEverySizeWithinTheRulesOverfitsAndRoundTrips) {
  torch::manual_seed(10);
  Policy policy(every_pair_config());
  auto gen = torch::make_generator<torch::CPUGeneratorImpl>(3);
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const Instance inst = random_day(seed, 5 + static_cast<int>((seed * 13) % 46));
    for (bool greedy : {true, false}) {
      const Solution plan = learn::decode(policy, learn::make_batch({&inst}), greedy, &gen).front();
      for (const Route& r : plan.routes)
        if (r.vehicle != kNoVehicle) {
          EXPECT_TRUE(route_feasible(inst, r.vehicle, r.users)) << inst.name();
        }
    }
  }
  // Overfits eight tiny days, as the paper's form does.
  std::vector<Instance> days;
  for (uint64_t seed = 1; seed <= 8; ++seed) days.push_back(random_day(200 + seed, 6));
  std::vector<const Instance*> ptrs;
  std::vector<std::vector<int>> labels;
  for (size_t i = 0; i < days.size(); ++i) {
    ptrs.push_back(&days[i]);
    labels.push_back(random_valid_sequence(days[i], i + 1));
  }
  const DayBatch batch = learn::make_batch(ptrs);
  torch::optim::Adam adam(policy->parameters(), torch::optim::AdamOptions(3e-3));
  for (int step = 0; step < 400; ++step) {
    adam.zero_grad();
    torch::Tensor l = learn::teacher_forcing_loss(policy, batch, labels);
    l.backward();
    adam.step();
    if (l.item<double>() < 1e-3) break;
  }
  const std::vector<Solution> greedy = learn::decode(policy, batch, true);
  for (size_t i = 0; i < days.size(); ++i)
    EXPECT_EQ(greedy[i].routes, learn::decode_sequence(days[i], labels[i]).routes) << days[i].name();
  // The file keeps the form; the loaded policy gives the same outputs.
  const std::string path =
      (std::filesystem::temp_directory_path() / ("nctd-policy-every-pair-" + std::to_string(::getpid()) + ".pt"))
          .string();
  learn::save_model(path, policy, {});
  learn::LoadedModel loaded = learn::load_model(path);
  std::remove(path.c_str());
  EXPECT_TRUE(loaded.policy->config().inc_all);
  EXPECT_EQ(loaded.policy->config().state_width, learn::DecodeContext::kSize);
  torch::NoGradGuard no_grad;
  EXPECT_EQ(learn::teacher_forcing_loss(policy, batch, labels).item<double>(),
            learn::teacher_forcing_loss(loaded.policy, batch, labels).item<double>());
}

TEST(PolicyEveryPair, AModelFileFromBeforeReadsAsThePapersFormAndBadValuesAreNamed) {
  nlohmann::json j = learn::policy_config_json(small_config(20));
  j.erase("inc_all");
  j.erase("state_width");
  const PolicyConfig old = learn::policy_config_from_json(j);
  EXPECT_FALSE(old.inc_all);
  EXPECT_EQ(old.state_width, learn::DecodeContext::kPaperSize);
  j["state_width"] = 7;
  try {
    learn::policy_config_from_json(j);
    ADD_FAILURE() << "state_width 7 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "policy.state_width");
  }
  j["state_width"] = 9;
  j["inc_all"] = "yes";
  EXPECT_THROW(learn::policy_config_from_json(j), InputError);
}

TEST(Policy, AModelFileWithFlippedWeightBytesIsRefusedNamingTheFile) {
  torch::manual_seed(6);
  Policy a(small_config(12));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("nctd-policy-flipped-" + std::to_string(::getpid()) + ".pt")).string();
  learn::save_model(path, a, {{"note", "flipped"}});
  EXPECT_NO_THROW(learn::load_model(path));
  std::string bytes = testing::read_file(path);
  // The largest weight tensor's bytes, found in the (uncompressed) archive by its first 64 bytes.
  torch::Tensor largest;
  for (const auto& p : a->named_parameters())
    if (!largest.defined() || p.value().nbytes() > largest.nbytes()) largest = p.value().detach().contiguous();
  ASSERT_GE(largest.nbytes(), 64u);
  const size_t at = bytes.find(std::string(static_cast<const char*>(largest.data_ptr()), 64));
  ASSERT_NE(at, std::string::npos);
  const size_t n = std::min<size_t>(4096, largest.nbytes());
  for (size_t i = at; i < at + n; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    learn::load_model(path);
    FAIL() << "a model with " << n << " flipped weight bytes loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  // An old file: the same archive without the checksum in its meta, as save_model wrote it before.
  {
    nlohmann::json meta = {{"policy", learn::policy_config_json(a->config())}};
    torch::serialize::OutputArchive archive, weights;
    archive.write("format", c10::IValue(std::string(learn::kModelFormat)));
    archive.write("meta", c10::IValue(meta.dump()));
    a->save(weights);
    archive.write("policy", weights);
    archive.save_to(path);
  }
  const learn::LoadedModel old = learn::load_model(path);
  EXPECT_FALSE(old.meta.contains(learn::kWeightsChecksumKey));
  std::remove(path.c_str());
}

// Issue 31, item 13 (the model method's loading): the configuration in a model file's meta is read before the
// weights, each field within its bound, but their product unbounded: a meta saying d_h 4096, 64 layers,
// ff_hidden 65536 made load_model build a policy of 154 GB before reading a weight. Weights the file cannot hold
// are now refused at once, naming the file; the file's own configuration still loads.
TEST(Policy, AConfigurationLargerThanItsFileIsRefusedBeforeAnyAllocation) {
  torch::manual_seed(8);
  Policy a(small_config(12));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("nctd-policy-huge-" + std::to_string(::getpid()) + ".pt")).string();
  learn::save_model(path, a, {});
  EXPECT_NO_THROW(learn::load_model(path));
  {
    nlohmann::json policy = learn::policy_config_json(a->config());
    policy["d_h"] = 4096;
    policy["heads"] = 8;
    policy["layers"] = 64;
    policy["ff_hidden"] = 65536;
    torch::serialize::OutputArchive archive, weights;
    archive.write("format", c10::IValue(std::string(learn::kModelFormat)));
    archive.write("meta", c10::IValue(nlohmann::json{{"policy", policy}}.dump()));
    a->save(weights);
    archive.write("policy", weights);
    archive.save_to(path);
  }
  const auto t = std::chrono::steady_clock::now();
  try {
    learn::load_model(path);
    FAIL() << "a configuration of 154 GB of weights loaded from a small file";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("policy.d_h 4096, layers 64, ff_hidden 65536"), std::string::npos) << what;
    EXPECT_NE(what.find("MB of weights"), std::string::npos) << what;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(), 1.0);
  std::remove(path.c_str());
}

TEST(Policy, ALabelTheMasksRefuseIsRefusedByName) {
  Policy policy(small_config(4));
  const Instance day = random_day(4, 5);
  const DayBatch batch = learn::make_batch({&day});
  try {
    learn::teacher_forcing_loss(policy, batch, {{0, 1, 0}});  // the facility first: an empty route
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(day.name()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sequence[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nctd
