// Issue 4 benchmark table: the search at a fixed time limit per instance on
// generated test sets (families x N, 100 instances each, seeds first_seed ..
// first_seed + count - 1), against the cheapest-insertion start. Every plan
// is scored by nctd::evaluate. Markdown table on stdout, one CSV row per
// instance to --csv FILE, progress on stderr.
//
// Usage: bench_search_table [--families uniform,maebashi-sim,sakai-sim]
//        [--users 20,30,50] [--count 100] [--first-seed 1] [--seconds 1] [--seed 1] [--csv FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "search/search.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) out.push_back(part);
  return out;
}

struct Totals {
  int feasible = 0, count = 0;
  double mean_ot = 0, max_ot = 0, ot = 0, seconds = 0;
  void add(const nctd::Evaluation& ev, double s) {
    ++count;
    seconds += s;
    if (!ev.feasible) return;
    ++feasible;
    mean_ot += ev.mean_ot;
    max_ot += ev.max_ot;
    ot += ev.ot;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace nctd;
  using namespace nctd::engine;
  std::string families = "uniform,maebashi-sim,sakai-sim", users = "20,30,50", csv_path;
  int count = 100;
  uint64_t first_seed = 1, search_seed = 1;
  double seconds = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--families")
      families = v;
    else if (k == "--users")
      users = v;
    else if (k == "--count")
      count = std::stoi(v);
    else if (k == "--first-seed")
      first_seed = std::stoull(v);
    else if (k == "--seconds")
      seconds = std::stod(v);
    else if (k == "--seed")
      search_seed = std::stoull(v);
    else if (k == "--csv")
      csv_path = v;
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "family,users,instance,vehicles,method,feasible,mean_ot,max_ot,ot,seconds,iterations\n";
  }
  std::printf("search time limit %.2f s per instance, search seed %llu, instance seeds %llu..%llu, 1 thread\n\n",
              seconds, (unsigned long long)search_seed, (unsigned long long)first_seed,
              (unsigned long long)(first_seed + count - 1));
  std::printf("| family | N | NV | method | feasible | Viol.%% | MeanOT | MaxOT | OT | time/inst s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& fam : split(families)) {
    const auto family = gen::parse_family(fam);
    if (!family) {
      std::cerr << "unknown family " << fam << "\n";
      return 2;
    }
    for (const std::string& n : split(users)) {
      Totals ins, srch;
      int vehicles = 0;
      for (int i = 0; i < count; ++i) {
        gen::GenerateOptions g;
        g.family = *family;
        g.users = std::stoi(n);
        g.seed = first_seed + i;
        const Instance inst = io::build_instance(gen::generate(g));
        vehicles = inst.num_vehicles();
        auto t0 = std::chrono::steady_clock::now();
        auto start = search::construct_cheapest_insertion(inst);
        const double ins_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        Solution empty;
        const Evaluation ins_ev = evaluate(inst, start ? *start : empty);
        ins.add(ins_ev, ins_s);
        SolveRequest request;
        request.method = "search";
        request.options.set("time-limit", seconds);
        request.options.set("seed", uint64_t{search_seed});
        const SolveReport r = solve(inst, request);
        const double s = r.seconds;
        const Evaluation ev = r.evaluation ? *r.evaluation : evaluate(inst, empty);
        srch.add(ev, s);
        if (csv.is_open()) {
          auto row = [&](const char* method, const Evaluation& e, double sec, long it) {
            csv << fam << ',' << n << ',' << inst.name() << ',' << vehicles << ',' << method << ',' << e.feasible << ','
                << e.mean_ot << ',' << e.max_ot << ',' << e.ot << ',' << sec << ',' << it << '\n';
          };
          row("insertion", ins_ev, ins_s, 0);
          row("search", ev, s, r.iterations);
        }
        std::fprintf(stderr, "%s N=%s %d/%d: insertion %.3f search %.3f (%s)\n", fam.c_str(), n.c_str(), i + 1, count,
                     ins_ev.feasible ? ins_ev.ot : -1.0, ev.feasible ? ev.ot : -1.0, to_string(r.status));
      }
      for (auto [name, t] : {std::pair{"insertion", ins}, std::pair{"search", srch}}) {
        const double f = t.feasible ? t.feasible : 1;
        std::printf("| %s | %s | %d | %s | %d/%d | %.1f | %.3f | %.3f | %.3f | %.3f |\n", fam.c_str(), n.c_str(),
                    vehicles, name, t.feasible, t.count, 100.0 * (t.count - t.feasible) / t.count, t.mean_ot / f,
                    t.max_ot / f, t.ot / f, t.seconds / t.count);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
