// Evaluator throughput (issue 2): routes scored per second by nctd::evaluate
// on realistic plans (cheapest-insertion plans of generated maebashi-sim days).
// Run: ./build/bench/bench_evaluator  (counters: routes/s).
#include <benchmark/benchmark.h>

#include "core/evaluator.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "search/insertion.h"

namespace {

struct Day {
  nctd::Instance inst;
  nctd::Solution plan;
};

Day make_day(int users) {
  nctd::gen::GenerateOptions opt;
  opt.family = nctd::gen::Family::MaebashiSim;
  opt.users = users;
  opt.seed = 1;
  nctd::Instance inst = nctd::io::build_instance(nctd::gen::generate(opt));
  auto plan = nctd::search::construct_cheapest_insertion(inst);
  if (!plan) throw std::runtime_error("no plan");
  return {std::move(inst), std::move(*plan)};
}

// Whole-solution evaluation: schedule, costs and every check, as the CLI does.
void BM_EvaluateSolution(benchmark::State& state) {
  const Day day = make_day(static_cast<int>(state.range(0)));
  size_t routes = 0;
  for (auto _ : state) {
    nctd::Evaluation ev = nctd::evaluate(day.inst, day.plan);
    benchmark::DoNotOptimize(ev.ot);
    routes += day.plan.routes.size();
  }
  state.counters["routes/s"] = benchmark::Counter(double(routes), benchmark::Counter::kIsRate);
  state.counters["users/route"] = double(day.inst.num_users()) / double(day.plan.routes.size());
}
BENCHMARK(BM_EvaluateSolution)->Arg(20)->Arg(50);

// The per-route feasibility check heuristics call in their inner loop.
void BM_RouteFeasible(benchmark::State& state) {
  const Day day = make_day(static_cast<int>(state.range(0)));
  size_t routes = 0;
  for (auto _ : state) {
    for (const auto& r : day.plan.routes) benchmark::DoNotOptimize(nctd::route_feasible(day.inst, r.vehicle, r.users));
    routes += day.plan.routes.size();
  }
  state.counters["routes/s"] = benchmark::Counter(double(routes), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RouteFeasible)->Arg(20)->Arg(50);

}  // namespace

BENCHMARK_MAIN();
