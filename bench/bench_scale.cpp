// Where the time and memory of a city-wide day go (issue 16, "Scale"): each stage at one N, timed on its own, with
// the process's peak resident memory after it.
// Usage: ./build/bench/bench_scale USERS [search_seconds=30] [family=maebashi-sim] [seed=1]
// The day: gen::generate_unchecked (region families beyond their pool draw fresh homes, docs/GENERATORS.md),
// vehicles USERS / 4. Stages: generate; build (the N x N travel matrix: Karney geodesics for lat/lng);
// write + parse the day file (JSON text); construction (cheapest insertion: the first plan); the evaluator (one
// full evaluation of that plan, repeated); the search (solve(), "search", the time limit given): iterations per
// second, and the time of its first plan serving everyone.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/evaluator.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "search/insertion.h"

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// VmHWM and VmRSS of this process, MiB (Linux).
std::string memory() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  long hwm = 0, rss = 0;
  for (char line[256]; f && std::fgets(line, sizeof line, f);) {
    if (std::strncmp(line, "VmHWM:", 6) == 0) hwm = std::atol(line + 6);
    if (std::strncmp(line, "VmRSS:", 6) == 0) rss = std::atol(line + 6);
  }
  if (f) std::fclose(f);
  char buf[96];
  std::snprintf(buf, sizeof buf, "peak_rss=%.1fMiB rss=%.1fMiB", hwm / 1024.0, rss / 1024.0);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nctd;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s USERS [search_seconds=30] [family=maebashi-sim] [seed=1]\n", argv[0]);
    return 2;
  }
  gen::GenerateOptions g;
  g.users = std::atoi(argv[1]);
  const double seconds = argc > 2 ? std::atof(argv[2]) : 30.0;
  const std::string family = argc > 3 ? argv[3] : "maebashi-sim";
  g.family = gen::parse_family(family).value_or(gen::Family::MaebashiSim);
  g.seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
  g.vehicles = std::max(1, g.users / 4);
  std::printf("bench_scale N=%d vehicles=%d family=%s seed=%llu search_s=%.1f\n", g.users, *g.vehicles, family.c_str(),
              static_cast<unsigned long long>(g.seed), seconds);

  auto t0 = std::chrono::steady_clock::now();
  InstanceSpec spec = gen::generate_unchecked(g, g.seed);
  std::printf("generate_s=%.3f %s\n", since(t0), memory().c_str());

  t0 = std::chrono::steady_clock::now();
  const Instance inst = io::build_instance(spec);
  std::printf("build_matrix_s=%.3f %s\n", since(t0), memory().c_str());

  t0 = std::chrono::steady_clock::now();
  const std::string text = io::instance_to_json(spec).dump(2);
  const double write_s = since(t0);
  t0 = std::chrono::steady_clock::now();
  const InstanceSpec back = io::parse_instance(io::parse_json_text(text));
  std::printf("day_file_bytes=%zu write_s=%.3f parse_s=%.3f same=%d %s\n", text.size(), write_s, since(t0),
              back == spec ? 1 : 0, memory().c_str());

  t0 = std::chrono::steady_clock::now();
  const std::optional<Solution> first = search::construct_cheapest_insertion(inst);
  std::printf("construction_s=%.3f plan=%d %s\n", since(t0), first ? 1 : 0, memory().c_str());
  if (first) {
    t0 = std::chrono::steady_clock::now();
    int reps = 0;
    double objective = 0;
    do {
      objective = evaluate(inst, *first).objective;
      ++reps;
    } while (since(t0) < 1.0);
    std::printf("evaluate_ms=%.3f (%d calls) objective=%.4f %s\n", 1000 * since(t0) / reps, reps, objective,
                memory().c_str());
  }

  engine::SolveRequest request;
  request.method = "search";
  request.options.set("time-limit", seconds);
  request.progress_interval_s = 0;
  double first_full = -1;
  long iterations_at_first = 0;
  request.on_progress = [&](const ProgressEvent& p) {
    if (first_full < 0 && p.improved && p.unassigned == 0) {
      first_full = p.seconds;
      iterations_at_first = p.iteration;
    }
  };
  t0 = std::chrono::steady_clock::now();
  const engine::SolveReport r = engine::solve(inst, request);
  const double wall = since(t0);
  std::printf(
      "search: status=%s wall_s=%.3f iterations=%ld iterations_per_s=%.1f first_full_plan_s=%.3f "
      "(iteration %ld) objective=%.4f feasible=%d %s\n",
      to_string(r.status), wall, r.iterations, r.iterations / std::max(1e-9, r.seconds), first_full,
      iterations_at_first, r.evaluation ? r.evaluation->objective : -1.0,
      r.evaluation ? int(r.evaluation->feasible) : 0, memory().c_str());
  return r.solution ? 0 : 4;
}
