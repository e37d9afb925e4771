// Issue 4: the search against CBC on the paper's MILP. Per instance
// (maebashi-sim, seeds first_seed..): the search at --search-seconds (seed 1),
// then CBC for --milp-seconds either warm-started from the search's plan
// ("warm") or from nothing ("cold", no heuristic either). Reports the search's
// OT, CBC's final incumbent (re-scored by nctd::evaluate), its best bound, the
// improvement CBC made over the search, and the search's gap to CBC's bound.
// One CSV row per instance on stdout; progress on stderr.
//
// Usage: bench_search_vs_milp --mode warm|cold [--users 20,30,50] [--count 5]
//        [--first-seed 1] [--search-seconds 1] [--milp-seconds 300]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"

int main(int argc, char** argv) {
  using namespace nctd;
  std::string mode = "warm", users = "20,30,50";
  int count = 5;
  uint64_t first_seed = 1;
  double search_s = 1, milp_s = 300;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--mode")
      mode = v;
    else if (k == "--users")
      users = v;
    else if (k == "--count")
      count = std::stoi(v);
    else if (k == "--first-seed")
      first_seed = std::stoull(v);
    else if (k == "--search-seconds")
      search_s = std::stod(v);
    else if (k == "--milp-seconds")
      milp_s = std::stod(v);
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  if (mode != "warm" && mode != "cold") {
    std::cerr << "--mode warm|cold\n";
    return 2;
  }
  std::printf(
      "instance,users,vehicles,mode,search_ot,search_iterations,milp_status,milp_seconds,milp_ot,best_bound,"
      "lp_bound,nodes,warm_start_used,improvement_pct,search_gap_to_bound_pct\n");
  std::stringstream ss(users);
  for (std::string n; std::getline(ss, n, ',');) {
    for (int i = 0; i < count; ++i) {
      gen::GenerateOptions g;
      g.family = gen::Family::MaebashiSim;
      g.users = std::stoi(n);
      g.seed = first_seed + i;
      const Instance inst = io::build_instance(gen::generate(g));
      // Both through engine::solve (the one entry point): the search, then CBC on the paper's MILP.
      engine::SolveRequest sreq;
      sreq.method = "search";
      sreq.options.set("time-limit", search_s);
      sreq.options.set("seed", uint64_t{1});
      const engine::SolveReport sr = engine::solve(inst, sreq);
      if (!sr.solution) {
        std::fprintf(stderr, "%s: search found no plan\n", inst.name().c_str());
        continue;
      }
      const double search_ot = sr.evaluation->objective;
      engine::SolveRequest mreq;
      mreq.method = "milp";
      mreq.options.set("time-limit", milp_s);
      mreq.options.set("threads", int64_t{1});
      mreq.options.set("no-warm-start", true);  // no heuristic: warm means the search's plan, cold nothing
      if (mode == "warm") mreq.initial = *sr.solution;
      const engine::SolveReport mr = engine::solve(inst, mreq);
      const auto figure = [&](const char* key) {
        const auto it = mr.run_stats.find(key);
        return it == mr.run_stats.end() ? NAN : it->second;
      };
      const double milp_ot = mr.solution ? mr.evaluation->objective : NAN;
      const double best_bound = figure("best_bound");
      const double improvement = std::isfinite(milp_ot) ? 100 * (search_ot - milp_ot) / search_ot : NAN;
      const double gap = 100 * (search_ot - best_bound) / search_ot;
      std::printf("%s,%s,%d,%s,%.6f,%ld,%s,%.1f,%.6f,%.6f,%.6f,%ld,%d,%.4f,%.2f\n", inst.name().c_str(), n.c_str(),
                  inst.num_vehicles(), mode.c_str(), search_ot, sr.iterations, to_string(mr.status), figure("seconds"),
                  milp_ot, best_bound, figure("lp_bound"), static_cast<long>(figure("nodes")),
                  figure("warm_start_used") > 0 ? 1 : 0, improvement, gap);
      std::fflush(stdout);
      std::fprintf(stderr, "%s %s: search %.4f, cbc %s %.4f (bound %.4f) after %.0f s\n", inst.name().c_str(),
                   mode.c_str(), search_ot, to_string(mr.status), milp_ot, best_bound, figure("seconds"));
    }
  }
  return 0;
}
