// SPEC §8 deviation weight (docs/DEVIATION.md): what a dispatcher trades. For
// each weight, the search plans the day (seed 1, a fixed time limit) and the
// evaluator reports the plan's travel, waiting and deviation minutes, how
// many users are fetched within 5 and 10 minutes of their requested time, the
// largest deviation, and the search's iterations per second (the priced
// route cost is a dynamic program per scored move, not an O(1) fold).
//
// Usage: bench_deviation DAY.json [--seconds 5] [--weights 0,0.02,0.05,0.1,0.2,0.5] [--seed 1]
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "core/evaluator.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "io/instance_json.h"

int main(int argc, char** argv) {
  using namespace nctd;
  return bench::run_main("bench_deviation", [&] {
    if (argc < 2)
      throw InputError("DAY", "usage: bench_deviation DAY.json [--seconds S] [--weights W,W,...] [--seed N]");
    const std::string path = argv[1];
    double seconds = 5;
    std::string weights = "0,0.02,0.05,0.1,0.2,0.5";
    int64_t seed = 1;
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string k = argv[i], v = argv[i + 1];
      if (k == "--seconds")
        seconds = std::stod(v);
      else if (k == "--weights")
        weights = v;
      else if (k == "--seed")
        seed = std::stoll(v);
      else
        throw InputError(k, "unknown option (--seconds, --weights, --seed)");
    }
    const Instance day = io::load_instance(path);
    std::printf("# bench_deviation %s --seconds %g --weights %s --seed %lld\n", path.c_str(), seconds, weights.c_str(),
                static_cast<long long>(seed));
    std::printf("# %s, %d users, %d vehicles; cpu %s; load %s\n", day.name().c_str(), day.num_users(),
                day.num_vehicles(), bench::cpu_model().c_str(), bench::load_average().c_str());
    std::printf(
        "w_dev,objective,routes,travel_min,waiting_min,deviation_min,within_5,within_10,max_deviation,"
        "iterations,iterations_per_s\n");
    std::stringstream ss(weights);
    for (std::string w; std::getline(ss, w, ',');) {
      engine::SolveRequest r;
      r.method = "search";
      r.options.set("time-limit", seconds);
      r.options.set("seed", static_cast<uint64_t>(seed));
      Weights wt = Objective::weights_of(day.params());
      wt.deviation = std::stod(w);
      r.weights = wt;
      const engine::SolveReport rep = engine::solve(day, r);
      if (!rep.evaluation) throw InternalError("no plan at w_dev " + w);
      const Evaluation& ev = *rep.evaluation;
      double travel = 0, waiting = 0, max_dev = 0;
      int routes = 0, within5 = 0, within10 = 0;
      for (const RouteResult& rr : ev.routes) {
        if (rr.users.empty()) continue;
        ++routes;
        travel += rr.schedule.travel;
        waiting += rr.schedule.waiting;
        for (size_t p = 0; p < rr.users.size(); ++p) {
          const double d = std::fabs(rr.schedule.pickups[p] - day.requested(rr.users[p]));
          max_dev = std::max(max_dev, d);
          within5 += d <= 5 + 1e-9;
          within10 += d <= 10 + 1e-9;
        }
      }
      std::printf("%s,%.3f,%d,%.1f,%.1f,%.1f,%d,%d,%.1f,%ld,%.0f\n", w.c_str(), ev.objective, routes, travel, waiting,
                  ev.deviation, within5, within10, max_dev, rep.iterations, rep.iterations / rep.seconds);
      std::fflush(stdout);
    }
    return 0;
  });
}
