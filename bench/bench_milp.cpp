// MILP benchmark (issue 3): CBC on generated days, with and without the
// insertion warm start. For each instance and warm-start setting one run up
// to the last checkpoint; a CSV row per checkpoint gives the state then
// (proven optimum and its time, or incumbent / bound / gap), plus the root LP
// bound. Run by bench/milp/run_benchmark.sh; usage: bench_milp --help.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "milp/cbc_solve.h"

namespace {

struct Args {
  std::string family = "maebashi-sim";
  int users = 10;
  int instances = 1;
  uint64_t first_seed = 1;
  std::vector<double> checkpoints{60};
  std::vector<bool> warm{false, true};
  int threads = 1;
  bool tight_big_m = false;
  std::vector<bool> strengthen{false};
};

[[noreturn]] void usage(int code) {
  std::cerr << "bench_milp [--family maebashi-sim] [--users 10] [--instances 1] [--first-seed 1]\n"
               "           [--checkpoints 60[,300]] [--warm off|on|both] [--threads 1] [--tight-big-m 0|1]\n"
               "           [--strengthen off|on|both]   (the aggregated stay rows, milp --strengthen)\n"
               "CSV on stdout, one row per instance x warm start x checkpoint; progress on stderr.\n";
  std::exit(code);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help") usage(0);
    if (i + 1 >= argc) usage(2);
    const std::string v = argv[++i];
    if (k == "--family")
      a.family = v;
    else if (k == "--users")
      a.users = std::stoi(v);
    else if (k == "--instances")
      a.instances = std::stoi(v);
    else if (k == "--first-seed")
      a.first_seed = std::stoull(v);
    else if (k == "--threads")
      a.threads = std::stoi(v);
    else if (k == "--tight-big-m")
      a.tight_big_m = v == "1";
    else if (k == "--warm") {
      if (v == "off")
        a.warm = {false};
      else if (v == "on")
        a.warm = {true};
      else if (v == "both")
        a.warm = {false, true};
      else
        usage(2);
    } else if (k == "--strengthen") {
      if (v == "off")
        a.strengthen = {false};
      else if (v == "on")
        a.strengthen = {true};
      else if (v == "both")
        a.strengthen = {false, true};
      else
        usage(2);
    } else if (k == "--checkpoints") {
      a.checkpoints.clear();
      std::stringstream ss(v);
      for (std::string c; std::getline(ss, c, ',');) a.checkpoints.push_back(std::stod(c));
    } else
      usage(2);
  }
  return a;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  const auto family = nctd::gen::parse_family(a.family);
  if (!family) usage(2);
  std::cout << "instance,users,vehicles,warm_start,checkpoint_s,status,seconds,objective,best_bound,gap,lp_bound,"
               "nodes,warm_start_used,warm_start_objective,evaluated_objective,columns,rows,big_m_used,strengthen\n";
  for (int inst_no = 0; inst_no < a.instances; ++inst_no) {
    nctd::gen::GenerateOptions g;
    g.family = *family;
    g.users = a.users;
    g.seed = a.first_seed + inst_no;
    const nctd::Instance inst = nctd::io::build_instance(nctd::gen::generate(g));
    for (bool strengthen : a.strengthen)
      for (bool warm : a.warm) {
        // Through engine::solve (the one entry point); every progress event is kept (no throttling).
        nctd::engine::SolveRequest req;
        req.method = "milp";
        req.options.set("time-limit", a.checkpoints.back());
        req.options.set("threads", int64_t{a.threads});
        if (strengthen) req.options.set("strengthen", true);
        if (!warm) req.options.set("no-warm-start", true);
        if (a.tight_big_m) req.options.set("tight-big-m", true);
        req.progress_interval_s = 0;
        std::vector<nctd::ProgressEvent> trace;
        req.on_progress = [&](const nctd::ProgressEvent& p) {
          trace.push_back(p);
          if (p.improved)
            std::fprintf(stderr, "  %s strengthen=%d warm=%d t=%.1fs incumbent %.4f bound %.4f gap %.2f%%\n",
                         inst.name().c_str(), int(strengthen), int(warm), p.seconds, p.objective, p.bound,
                         100 * nctd::milp::relative_gap(p.objective, p.bound));
        };
        const nctd::engine::SolveReport r = nctd::engine::solve(inst, req);
        const auto figure = [&](const char* key) {
          const auto it = r.run_stats.find(key);
          return it == r.run_stats.end() ? NAN : it->second;
        };
        const double objective = r.solution ? r.solution->stats.at("milp_objective") : INFINITY;
        const double best_bound = figure("best_bound"), lp_bound = figure("lp_bound"), seconds = figure("seconds");
        for (double cp : a.checkpoints) {
          // Finished before the checkpoint: the final result; else the last
          // progress report up to it.
          std::string status = nctd::to_string(r.status);
          double sec = seconds, obj = objective, bound = best_bound,
                 gap = nctd::milp::relative_gap(objective, best_bound), nodes = figure("nodes");
          double evaluated = r.evaluation ? r.evaluation->objective : INFINITY;
          if (seconds > cp + 0.5 && cp < a.checkpoints.back()) {
            const nctd::ProgressEvent* last = nullptr;
            for (const auto& p : trace)
              if (p.seconds <= cp) last = &p;
            status = last && std::isfinite(last->objective) ? "feasible" : "no_solution";
            sec = cp;
            obj = last ? last->objective : INFINITY;
            bound = last ? last->bound : lp_bound;
            gap = last ? nctd::milp::relative_gap(last->objective, last->bound) : INFINITY;
            nodes = last ? double(last->iteration) : 0;
            evaluated = NAN;
          }
          std::cout << inst.name() << ',' << inst.num_users() << ',' << inst.num_vehicles() << ',' << (warm ? 1 : 0)
                    << ',' << cp << ',' << status << ',' << num(sec) << ',' << num(obj) << ',' << num(bound) << ','
                    << num(gap) << ',' << num(lp_bound) << ',' << nodes << ','
                    << (figure("warm_start_used") > 0 ? 1 : 0) << ','
                    << (figure("warm_start_given") > 0 ? num(figure("warm_start_objective")) : "") << ','
                    << num(evaluated) << ',' << figure("columns") << ',' << figure("rows") << ',' << figure("big_m")
                    << ',' << (strengthen ? 1 : 0) << std::endl;
        }
        for (const std::string& note : r.notes) std::fprintf(stderr, "  note: %s\n", note.c_str());
      }
  }
  return 0;
}
