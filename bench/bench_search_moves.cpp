// Per-operator move evaluations per second on a generated instance (uniform
// family), scored around random users and their granular neighbours.
// Run: ./build/bench_search_moves
#include <benchmark/benchmark.h>

#include <memory>

#include "core/rng.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "search/operators.h"
#include "search/ruin_recreate.h"
#include "search/search_state.h"

namespace {

using namespace nctd;

struct Fixture {
  explicit Fixture(int users)
      : inst(io::build_instance([&] {
          gen::GenerateOptions g;
          g.users = users;
          g.seed = 1;
          if (users > 50) g.vehicles = users / 4;  // beyond the paper's sizes: enough vehicles
          return users > 50 ? gen::generate_unchecked(g, 1) : gen::generate(g);
        }())),
        model(inst),
        nb(inst, 20),
        state(model) {
    std::vector<int> order(inst.num_users());
    for (int i = 0; i < inst.num_users(); ++i) order[i] = i + 1;
    search::recreate(state, nb, order);
  }
  Instance inst;
  search::SegmentModel model;
  search::Neighbours nb;
  search::SearchState state;
};

void BM_Operator(benchmark::State& bs, int users, int op_index) {
  static std::map<int, std::unique_ptr<Fixture>> fixtures;
  auto& fx = fixtures[users];
  if (!fx) fx = std::make_unique<Fixture>(users);
  auto ops = search::make_operators(fx->nb);
  search::Operator& op = *ops[op_index];
  bs.SetLabel(op.name());
  Rng rng(3);
  for (auto _ : bs) {
    const int u = rng.uniform_int(1, fx->inst.num_users());
    const auto& near = fx->nb.of(u);
    const int v = near.empty() ? 0 : near[rng.below(near.size())];
    benchmark::DoNotOptimize(op.evaluate(fx->state, u, v));
  }
  bs.counters["moves/s"] = benchmark::Counter(static_cast<double>(op.counters.evaluated), benchmark::Counter::kIsRate);
}

void register_all() {
  for (int users : {50, 1000})
    for (int op = 0; op < 6; ++op)
      benchmark::RegisterBenchmark(("BM_Operator/N" + std::to_string(users) + "/op" + std::to_string(op)).c_str(),
                                   [users, op](benchmark::State& s) { BM_Operator(s, users, op); });
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
