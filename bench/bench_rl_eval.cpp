// The paper's RL baselines on held-out days (issue 12, paper Table "results"):
// for every day of a label set (the test days with their labels) and every
// model given, the decodings of nctd solve --method am|pomo|amdkd
// (learn::rl_decode: the same code), each as decoded and with Algorithm 3
// (--repair): Viol.% (days without a feasible plan), mean OT over the days
// solved, OT / labels' OT over those days, and inference time per day. Every
// figure is measured here; the run prints its settings and machine.
// Usage: bench_rl_eval LABELS ALGO=MODEL [ALGO=MODEL ...] [--samples K] [--runs R] [--threads T] [--csv FILE]
//   ALGO: am, pomo or amdkd; am and amdkd are measured greedy and with K samples x R runs (seeds 1..R).
#include <fmt/core.h>
#include <torch/torch.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "core/errors.h"
#include "io/build_instance.h"
#include "learn/label_set.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/inference.h"
#include "learn/torch/rl_inference.h"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Row {
  std::string method, decoding;
  bool repair = false;
  int days = 0, violated = 0;
  double ot = 0, label_ot = 0, ms = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace nctd;
  return bench::run_main("bench_rl_eval", [&] {
    if (argc < 3)
      throw InputError("usage",
                       "bench_rl_eval LABELS ALGO=MODEL [ALGO=MODEL ...] [--samples K] [--runs R] [--threads T] "
                       "[--csv FILE]");
    const std::string labels_path = argv[1];
    std::vector<std::pair<std::string, std::string>> models;
    int samples = 128, runs = 1, threads = 1;
    std::string csv_path;
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw InputError(a, "needs a value");
        return argv[++i];
      };
      if (a == "--samples")
        samples = std::stoi(value());
      else if (a == "--runs")
        runs = std::stoi(value());
      else if (a == "--threads")
        threads = std::stoi(value());
      else if (a == "--csv")
        csv_path = value();
      else if (const size_t eq = a.find('='); eq != std::string::npos) {
        const std::string algo = a.substr(0, eq);
        if (algo != "am" && algo != "pomo" && algo != "amdkd") throw InputError(a, "ALGO is am, pomo or amdkd");
        models.emplace_back(algo, learn::model_file(a.substr(eq + 1)));
      } else
        throw InputError(a, "unknown argument");
    }
    if (models.empty()) throw InputError("ALGO=MODEL", "give at least one model");
    if (samples < 1 || runs < 1 || threads < 1) throw InputError("--samples", "--samples, --runs, --threads >= 1");
    torch::set_num_threads(threads);

    const learn::LabelSet set = learn::read_label_set(labels_path);
    std::vector<Instance> days;
    std::vector<double> label_ot;
    for (const learn::LabelRecord& r : set.records) {
      if (!r.objective) continue;
      days.push_back(io::build_instance(r.instance));
      label_ot.push_back(r.objective->ot);
    }
    std::printf("bench_rl_eval: labels %s (%zu days with a label); samples %d, runs %d (seeds 1..%d)\n",
                labels_path.c_str(), days.size(), samples, runs, runs);
    std::printf("machine: %s, %u cores, LibTorch threads %d, load average at start %s\n", bench::cpu_model().c_str(),
                std::thread::hardware_concurrency(), torch::get_num_threads(), bench::load_average().c_str());

    std::vector<Row> rows;
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      if (!csv) throw InputError(csv_path, "cannot write");
      csv << "method,decoding,repair,day,feasible,ot,label_ot,ms\n";
    }
    for (const auto& [algo, path] : models) {
      learn::LoadedModel model = learn::load_model(path);
      model.policy->eval();
      std::printf("%s: %s (trained as %s, d_h %d)\n", algo.c_str(), path.c_str(),
                  model.meta.value("algo", std::string("?")).c_str(), model.policy->config().d_h);
      std::vector<std::pair<std::string, int>> decodings;  // name, samples (0: greedy or pomo's)
      if (algo == "pomo")
        decodings = {{"every start x 8 augmentations", 0}};
      else
        decodings = {{"greedy", 0}, {fmt::format("{} samples x {} runs", samples, runs), samples}};
      for (const auto& [name, k] : decodings)
        for (bool repair : {false, true}) {
          Row row{algo, name, repair};
          for (size_t d = 0; d < days.size(); ++d) {
            const Objective objective(Objective::weights_of(days[d].params()));
            learn::RlDecodeOptions o;
            o.algo = algo;
            o.samples = k;
            o.repair = repair;
            const auto t = Clock::now();
            std::optional<learn::RlDecodeResult> best;
            for (int run = 0; run < (k > 0 ? runs : 1); ++run) {
              o.seed = 1 + static_cast<uint64_t>(run);
              learn::RlDecodeResult r = learn::rl_decode(model.policy, days[d], objective, o);
              if (!best || (r.plan && (!best->plan || r.best.objective < best->best.objective))) best = std::move(r);
            }
            const double ms = ms_since(t);
            ++row.days;
            row.ms += ms;
            const bool feasible = best->plan.has_value();
            if (!feasible) ++row.violated;
            if (feasible) {
              row.ot += best->best.ot;
              row.label_ot += label_ot[d];
            }
            if (csv)
              csv << fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.2f}\n", algo, name, repair ? 1 : 0, days[d].name(),
                                 feasible ? 1 : 0, feasible ? best->best.ot : 0.0, label_ot[d], ms);
          }
          rows.push_back(row);
          std::fflush(stdout);
        }
    }
    std::printf("\n| method | decoding | repair | Viol.%% | mean OT (solved days) | OT / labels | ms per day |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      const int solved = r.days - r.violated;
      std::printf("| %s | %s | %s | %.1f | %s | %s | %.1f |\n", r.method.c_str(), r.decoding.c_str(),
                  r.repair ? "yes" : "no", 100.0 * r.violated / std::max(1, r.days),
                  solved ? fmt::format("{:.3f}", r.ot / solved).c_str() : "-",
                  solved ? fmt::format("{:.4f}", r.ot / r.label_ot).c_str() : "-", r.ms / std::max(1, r.days));
    }
    std::printf("load average at end %s\n", bench::load_average().c_str());
    return 0;
  });
}
