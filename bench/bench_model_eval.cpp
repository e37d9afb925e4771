// The learned dispatcher on held-out days (issue 9, paper Tables "results" and
// "iter_process"): for every day of a label set (the test days with their
// labels), the model's greedy decoding, greedy + Algorithm 3, and the full
// Algorithm 1, against the labels' OT; feasibility after iterations 1 and 2;
// inference time per day (greedy, with repair, batched); and, with --polish
// P, model + P s of search against the search alone for the same total time.
// Every figure is measured here; the run prints its settings and machine.
// Usage: ./build/bench/bench_model_eval MODEL LABELS [--runs 5] [--polish P] [--threads 1] [--csv FILE]
#include <fmt/core.h>
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "core/evaluator.h"
#include "core/stop.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "learn/label_set.h"
#include "learn/model_method.h"
#include "learn/post_process.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "learn/torch/inference.h"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Ratio {  // sum of the method's OT / sum of the labels' OT over the days the method solved
  double method = 0, label = 0;
  int solved = 0;
  void add(double m, double l) {
    method += m;
    label += l;
    ++solved;
  }
  double value() const { return label > 0 ? method / label : 0; }
};

}  // namespace

int evaluate_model(const std::string& model_path, const std::string& labels_path, int runs, int threads, double polish,
                   const std::string& csv_path);

int main(int argc, char** argv) {
  using namespace nctd;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MODEL LABELS [--runs 5] [--polish P] [--threads 1] [--csv FILE]\n", argv[0]);
    return 2;
  }
  std::string model_path, labels_path = argv[2];
  try {
    model_path = learn::model_file(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_model_eval: %s\n", e.what());
    return 2;
  }
  int runs = 5, threads = 1;
  double polish = 0;
  std::string csv_path;
  if ((argc - 3) % 2 != 0) {
    std::fprintf(stderr, "bench_model_eval: option %s needs a value\n", argv[argc - 1]);
    return 2;
  }
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) {
      runs = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--polish")) {
      polish = std::atof(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--threads")) {
      threads = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--csv")) {
      csv_path = argv[i + 1];
    } else {
      std::fprintf(stderr, "bench_model_eval: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (runs < 1 || threads < 1 || !(polish >= 0)) {
    std::fprintf(stderr, "bench_model_eval: --runs and --threads must be at least 1, --polish at least 0\n");
    return 2;
  }
  try {
    return evaluate_model(model_path, labels_path, runs, threads, polish, csv_path);
  } catch (const std::exception& e) {  // a bad model or label file, days of several sizes: said, not a crash
    std::fprintf(stderr, "bench_model_eval: %s\n", e.what());
    return 2;
  }
}

int evaluate_model(const std::string& model_path, const std::string& labels_path, int runs, int threads, double polish,
                   const std::string& csv_path) {
  using namespace nctd;
  torch::set_num_threads(threads);
  engine::register_method(learn::model_method(&learn::run_model));
  const auto load_start = Clock::now();
  learn::LoadedModel model = learn::load_model(model_path);
  const double load_ms = ms_since(load_start);
  model.policy->eval();
  const learn::LabelSet set = learn::read_label_set(labels_path);
  std::vector<Instance> days;
  std::vector<double> label_ot;
  for (const learn::LabelRecord& r : set.records) {
    if (!r.objective) continue;  // a day without a label has no OT to compare with
    days.push_back(io::build_instance(r.instance));
    label_ot.push_back(r.objective->ot);
  }
  std::printf("bench_model_eval: model %s (%s), labels %s (%zu days with a label)\n", model_path.c_str(),
              model.meta.value("policy", nlohmann::json()).dump().c_str(), labels_path.c_str(), days.size());
  std::printf("machine: %s, %u cores, LibTorch threads %d, load average at start %s\n", bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(), torch::get_num_threads(), bench::load_average().c_str());
  std::printf("Algorithm 1: iteration cap %ld, best of %d runs (seeds 1..%d); polish %.2f s; model load %.1f ms\n",
              learn::kDefaultModelIterations, runs, runs, polish, load_ms);

  // Batched greedy decoding of all days (their N must agree; the test sets have one N).
  double batched_ms = 0;
  {
    std::vector<const Instance*> ptrs;
    for (const Instance& d : days) ptrs.push_back(&d);
    const learn::DayBatch batch = learn::make_batch(ptrs);
    learn::decode(model.policy, batch, true);  // warm-up
    const auto t = Clock::now();
    learn::decode(model.policy, batch, true);
    batched_ms = ms_since(t) / static_cast<double>(days.size());
  }

  Ratio greedy_repair, alg1_single, alg1_best, polished, search_alone;
  int greedy_feasible = 0, after1 = 0, after2 = 0, viol_single = 0, viol_best = 0;
  double greedy_ms = 0, repair_ms = 0, alg1_ms = 0;
  long alg1_iterations = 0;
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "day,label_ot,greedy_feasible,greedy_repair_ot,alg1_iterations,alg1_ot,alg1_best_ot,polished_ot,search_ot\n";
  }
  for (size_t i = 0; i < days.size(); ++i) {
    const Instance& day = days[i];
    const Objective objective(Objective::weights_of(day.params()));
    const learn::DayBatch one = learn::make_batch({&day});
    auto t = Clock::now();
    const Solution decoded = learn::decode(model.policy, one, true).front();
    greedy_ms += ms_since(t);
    t = Clock::now();
    const learn::PostProcessed pp = learn::post_process(day, decoded, objective);
    repair_ms += ms_since(t);
    if (pp.feasible() && !pp.repaired) ++greedy_feasible;
    if (pp.feasible()) greedy_repair.add(pp.evaluation.ot, label_ot[i]);

    double best_ot = -1, single_ot = -1;
    learn::Algorithm1Result first;
    for (int run = 1; run <= runs; ++run) {
      StopToken stop;
      t = Clock::now();
      const learn::Algorithm1Result a = learn::algorithm1(model.policy, day, objective, learn::kDefaultModelIterations,
                                                          static_cast<uint64_t>(run), stop);
      if (run == 1) {
        alg1_ms += ms_since(t);
        first = a;
      }
      if (a.plan) {
        const double ot = evaluate(day, *a.plan, objective).ot;
        if (run == 1) single_ot = ot;
        if (best_ot < 0 || ot < best_ot) best_ot = ot;
      }
    }
    alg1_iterations += first.iterations;
    if (first.plan && first.iterations <= 1) ++after1;
    if (first.plan && first.iterations <= 2) ++after2;
    if (single_ot >= 0)
      alg1_single.add(single_ot, label_ot[i]);
    else
      ++viol_single;
    if (best_ot >= 0)
      alg1_best.add(best_ot, label_ot[i]);
    else
      ++viol_best;

    double polished_ot = -1, search_ot = -1;
    if (polish > 0) {
      engine::SolveRequest m;
      m.method = "model";
      m.options.set("model", model_path);
      m.options.set("polish", polish);
      const auto tm = Clock::now();
      const engine::SolveReport a = engine::solve(day, m);
      const double model_total_s = std::chrono::duration<double>(Clock::now() - tm).count();
      if (a.evaluation) polished.add(polished_ot = a.evaluation->ot, label_ot[i]);
      engine::SolveRequest s;
      s.method = "search";
      s.options.set("time-limit", model_total_s);  // the same wall clock as the model's whole run
      const engine::SolveReport b = engine::solve(day, s);
      if (b.evaluation) search_alone.add(search_ot = b.evaluation->ot, label_ot[i]);
    }
    if (csv.is_open())
      csv << fmt::format("{},{:.4f},{},{:.4f},{},{:.4f},{:.4f},{:.4f},{:.4f}\n", day.name(), label_ot[i],
                         pp.feasible() && !pp.repaired ? 1 : 0, pp.feasible() ? pp.evaluation.ot : -1.0,
                         first.iterations, single_ot, best_ot, polished_ot, search_ot);
  }
  const double n = static_cast<double>(days.size());
  std::printf("\n%-34s %8s %10s %10s\n", "", "Viol.%", "OT/labels", "mean OT");
  auto row = [&](const char* name, const Ratio& r, int violated) {
    std::printf("%-34s %8.1f %10.4f %10.3f\n", name, 100.0 * violated / n, r.value(),
                r.solved ? r.method / r.solved : 0.0);
  };
  row("greedy + repair (iteration 1)", greedy_repair, static_cast<int>(n) - greedy_repair.solved);
  row("Algorithm 1, one run (seed 1)", alg1_single, viol_single);
  row(fmt::format("Algorithm 1, best of {} runs", runs).c_str(), alg1_best, viol_best);
  if (polish > 0) {
    row(fmt::format("model + {:.2f} s polish", polish).c_str(), polished, static_cast<int>(n) - polished.solved);
    row("search alone, same wall clock", search_alone, static_cast<int>(n) - search_alone.solved);
  }
  std::printf("labels' mean OT over all days: %.3f\n", [&] {
    double s = 0;
    for (double v : label_ot) s += v;
    return s / n;
  }());
  std::printf(
      "\nfeasible straight from greedy decoding: %.1f%%; after iteration 1 (greedy + repair): %.1f%%; after "
      "iteration 2: %.1f%%; mean Algorithm 1 iterations %.2f\n",
      100.0 * greedy_feasible / n, 100.0 * after1 / n, 100.0 * after2 / n, static_cast<double>(alg1_iterations) / n);
  std::printf(
      "inference per day: greedy %.2f ms, repair + evaluation %.2f ms, Algorithm 1 (seed 1) %.2f ms, greedy "
      "batched over all %zu days %.2f ms\n",
      greedy_ms / n, repair_ms / n, alg1_ms / n, days.size(), batched_ms);
  std::printf("load average at end %s\n", bench::load_average().c_str());
  return 0;
}
