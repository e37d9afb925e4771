// Speed of the LibTorch policy on this CPU (issue 9): greedy decoding per day
// (batch 1 and batched) and supervised training steps (teacher forcing, Adam,
// batch B), on generated maebashi-sim days with random valid label sequences.
// The weights are untrained: the cost of the network does not depend on them.
// Usage: ./build/bench/bench_policy [users=20] [batch=32] [d_h=128] [steps=20] [seed=1]
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/rng.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "learn/torch/decoding.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> random_valid_sequence(const nctd::Instance& inst, uint64_t seed) {
  nctd::learn::DecodeState s(inst);
  nctd::Rng rng(seed);
  while (!s.finished()) {
    std::vector<int> allowed;
    for (int v = 0; v < inst.num_nodes(); ++v)
      if (s.allowed()[v]) allowed.push_back(v);
    s.step(allowed[rng.below(allowed.size())]);
  }
  return s.sequence();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nctd;
  const int users = argc > 1 ? std::atoi(argv[1]) : 20;
  const int batch = argc > 2 ? std::atoi(argv[2]) : 32;
  const int d_h = argc > 3 ? std::atoi(argv[3]) : 128;
  const int steps = argc > 4 ? std::atoi(argv[4]) : 20;
  const uint64_t seed = argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 1;
  torch::manual_seed(seed);

  std::vector<Instance> days;
  gen::GenerateOptions g;
  g.family = gen::Family::MaebashiSim;
  g.users = users;
  for (int i = 0; i < batch; ++i) {
    g.seed = seed + static_cast<uint64_t>(i);
    days.push_back(io::build_instance(gen::generate(g)));
  }
  std::vector<const Instance*> ptrs;
  std::vector<std::vector<int>> labels;
  for (size_t i = 0; i < days.size(); ++i) {
    ptrs.push_back(&days[i]);
    labels.push_back(random_valid_sequence(days[i], i + 1));
  }
  learn::PolicyConfig config;
  config.d_h = d_h;
  config.inc_width = users;
  learn::Policy policy(config);
  const learn::DayBatch all = learn::make_batch(ptrs);
  std::printf("N=%d batch=%d d_h=%d layers=%d heads=%d torch_threads=%d\n", users, batch, d_h, config.layers,
              config.heads, torch::get_num_threads());

  // Greedy decoding, one day at a time and the whole batch at once.
  auto t0 = std::chrono::steady_clock::now();
  for (const Instance* day : ptrs) learn::decode(policy, learn::make_batch({day}), true);
  const double single = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  learn::decode(policy, all, true);
  const double batched = seconds_since(t0);
  std::printf("greedy decode: %.2f ms per day one at a time, %.2f ms per day in one batch of %d\n",
              1000 * single / batch, 1000 * batched / batch, batch);

  // Training steps: teacher forcing over the batch, backward, Adam (lr 1e-4, the paper's).
  torch::optim::Adam adam(policy->parameters(), torch::optim::AdamOptions(1e-4));
  t0 = std::chrono::steady_clock::now();
  double loss = 0;
  for (int s = 0; s < steps; ++s) {
    adam.zero_grad();
    torch::Tensor l = learn::teacher_forcing_loss(policy, all, labels);
    l.backward();
    adam.step();
    loss = l.item<double>();
  }
  const double train = seconds_since(t0);
  std::printf("training: %d steps of batch %d in %.2f s: %.2f steps/s (last loss %.4f)\n", steps, batch, train,
              steps / train, loss);
  return 0;
}
