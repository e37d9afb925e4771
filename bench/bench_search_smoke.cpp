// Smoke run of solve_search on one generated instance, to check scaling.
// Usage: ./build/bench/bench_search_smoke [users=200] [seconds=1] [vehicles=users/4] [seed=1]
// Prints N, vehicles, iterations, seconds, objective (MeanOT+MaxOT via
// nctd::evaluate), the initial plan's objective, and the
// objective-against-time curve (one "curve" line per new best; the issue 4
// scale runs use it with a 60 s limit).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/evaluator.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"

int main(int argc, char** argv) {
  using namespace nctd;
  using namespace nctd::engine;
  const int users = argc > 1 ? std::atoi(argv[1]) : 200;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 1.0;
  gen::GenerateOptions g;
  g.users = users;
  g.vehicles = argc > 3 ? std::atoi(argv[3]) : std::max(1, users / 4);
  g.seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
  const auto t0 = std::chrono::steady_clock::now();
  const Instance inst = io::build_instance(gen::generate_unchecked(g, g.seed));
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SolveRequest request;
  request.method = "search";
  request.options.set("time-limit", seconds);
  request.progress_interval_s = 0;  // every event: the curve keeps the new bests
  double first = -1;
  int first_unassigned = -1;
  std::vector<ProgressEvent> curve;
  request.on_progress = [&](const ProgressEvent& p) {
    if (!p.improved) return;
    curve.push_back(p);
    if (first_unassigned < 0) {
      first = p.objective;
      first_unassigned = p.unassigned;
    }
  };
  const SolveReport r = solve(inst, request);
  std::printf("N=%d vehicles=%d instance_build_s=%.3f limit_s=%.2f\n", users, inst.num_vehicles(), gen_s, seconds);
  std::printf("status=%s iterations=%ld seconds=%.3f unassigned=%d\n", to_string(r.status), r.iterations, r.seconds,
              curve.empty() ? 0 : curve.back().unassigned);
  std::printf("initial: objective=%.4f unassigned=%d\n", first, first_unassigned);
  if (r.solution) {
    const Evaluation& ev = *r.evaluation;
    std::printf("best: feasible=%d mean_ot=%.4f max_ot=%.4f ot=%.4f objective=%.4f vehicles_used=%d\n", ev.feasible,
                ev.mean_ot, ev.max_ot, ev.ot, ev.objective, ev.vehicles_used);
  }
  for (const auto& p : curve)
    std::printf("curve t=%.3f iteration=%ld objective=%.4f unassigned=%d\n", p.seconds, p.iteration, p.objective,
                p.unassigned);
  // Peak resident memory of the whole process (Linux).
  std::FILE* status = std::fopen("/proc/self/status", "r");
  for (char line[256]; status && std::fgets(line, sizeof line, status);)
    if (std::strncmp(line, "VmHWM:", 6) == 0) std::printf("peak_rss:%s", line + 6);
  if (status) std::fclose(status);
  return r.solution ? 0 : 4;
}
