// Issue 11's table: the exact method (route enumeration + set partitioning)
// on generated days, and the search's true gap to the proven optima. For each
// family and N, days with seeds first-seed .. first-seed + count - 1 (the
// CLI's `nctd generate --seed S --count C` days): `exact` through
// engine::solve with --time-limit (its search for the cap included), then
// the search alone at 1 s and 10 s (seed 1). Per (family, N): days proven,
// median and max time to the proof, median and max routes in the final pool,
// and the search's gap (plan / optimum - 1) over the proven days, mean and
// max, with the days it found the optimum. Markdown on stdout, a CSV row per
// day to --csv as it finishes, progress on stderr.
//
// --mode bound: no proof; `exact --bound-only` (the search's plan and column
// generation's lower bound over the routes within the cap), and the search's
// gap to that bound (plan / bound - 1: at least its true gap), for days too
// large to prove.
//
// Usage: bench_exact [--mode prove|bound] [--families maebashi-sim,sakai-sim] [--users 20,30] [--count 20]
//        [--first-seed 1] [--exact-seconds 600] [--search-seconds 1,10] [--csv FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "core/errors.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"

namespace {

using namespace nctd;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

double number_arg(const std::string& name, const std::string& text, double min, double max) {
  return std::get<double>(engine::parse_option({name, engine::OptionType::Number, "", "", min, max}, text));
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

double max_of(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

engine::SolveReport run(const Instance& inst, const std::string& method, double seconds, bool bound_only = false) {
  engine::SolveRequest request;
  request.method = method;
  if (bound_only) request.options.set("bound-only", true);
  request.options.set("time-limit", seconds);
  request.options.set("seed", uint64_t{1});
  return engine::solve(inst, request);
}

int run_bench(int argc, char** argv) {
  std::string families = "maebashi-sim,sakai-sim", users = "20,30", search_list = "1,10", csv_path, mode = "prove";
  int count = 20;
  uint64_t first_seed = 1;
  double exact_seconds = 600;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "-h" || k == "--help") {
      std::printf(
          "usage: bench_exact [--mode prove|bound] [--families maebashi-sim,sakai-sim] [--users 20,30] [--count 20]\n"
          "       [--first-seed 1] [--exact-seconds 600] [--search-seconds 1,10] [--csv FILE]\n"
          "prove: the exact method's proofs and the search's true gaps; bound: column generation's lower bound\n"
          "(exact --bound-only) and the search's gap to it\n");
      return 0;
    }
    if (i + 1 >= argc) throw InputError(k, "needs a value");
    const std::string v = argv[i + 1];
    if (k == "--mode") {
      if (v != "prove" && v != "bound") throw InputError("--mode", "prove or bound, not '" + v + "'");
      mode = v;
    } else if (k == "--families")
      families = v;
    else if (k == "--users")
      users = v;
    else if (k == "--count")
      count = static_cast<int>(number_arg("count", v, 1, 100000));
    else if (k == "--first-seed")
      first_seed = std::get<uint64_t>(engine::parse_option({"first-seed", engine::OptionType::Seed, "", "", 0, 0}, v));
    else if (k == "--exact-seconds")
      exact_seconds = number_arg("exact-seconds", v, 0, 1e6);
    else if (k == "--search-seconds")
      search_list = v;
    else if (k == "--csv")
      csv_path = v;
    else
      throw InputError(k, "unknown option (see --help)");
  }
  std::vector<double> search_seconds;
  for (const std::string& s : split(search_list)) search_seconds.push_back(number_arg("search-seconds", s, 0, 1e6));
  const bool bound_mode = mode == "bound";
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) throw InputError(csv_path, "cannot write the CSV file");
    csv << (bound_mode ? "family,users,instance,vehicles,status,objective,cg_bound,cg_seconds,cg_converged"
                       : "family,users,instance,vehicles,status,objective,best_bound,exact_seconds,routes");
    for (double s : search_seconds) csv << ",search_" << s << "s";
    csv << '\n';
  }
  std::printf(
      "bench_exact --mode %s: days %s, N %s, seeds %llu..%llu, exact --time-limit %.0f s, search %s s (seed 1)\n",
      mode.c_str(), families.c_str(), users.c_str(), static_cast<unsigned long long>(first_seed),
      static_cast<unsigned long long>(first_seed + count - 1), exact_seconds, search_list.c_str());
  std::printf("machine %s, %u cores, load average at start %s\n\n", bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(), bench::load_average().c_str());
  if (bound_mode) {
    std::printf("| family | N | NV | CG converged | CG time median / max s | exact's plan: gap to bound mean / max |");
    for (double s : search_seconds) std::printf(" search %g s: gap to bound mean / max |", s);
  } else {
    std::printf("| family | N | NV | proven | time median / max s | routes median / max |");
    for (double s : search_seconds) std::printf(" search %g s: gap mean / max, optimal |", s);
  }
  std::printf("\n|---|---|---|---|---|---|");
  for (size_t k = 0; k < search_seconds.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (const std::string& fam : split(families)) {
    const auto family = gen::parse_family(fam);
    if (!family) throw InputError("--families", "unknown family '" + fam + "'");
    for (const std::string& n_text : split(users)) {
      const int n = static_cast<int>(number_arg("users", n_text, 1, 64));
      int proven = 0, vehicles = 0;
      std::vector<double> times, routes;
      std::vector<std::vector<double>> gaps(search_seconds.size());
      std::vector<int> optimal(search_seconds.size(), 0);
      std::vector<double> gaps_plan;  // bound mode: the exact method's plan against the bound
      for (int i = 0; i < count; ++i) {
        gen::GenerateOptions g;
        g.family = *family;
        g.users = n;
        g.seed = first_seed + static_cast<uint64_t>(i);
        const Instance inst = io::build_instance(gen::generate(g));
        vehicles = inst.num_vehicles();
        const engine::SolveReport ex = run(inst, "exact", exact_seconds, bound_mode);
        const double plan_f = ex.evaluation ? ex.evaluation->objective : NAN;
        if (bound_mode) {
          const auto stat = [&](const char* key) {
            return ex.solution && ex.solution->stats.count(key) ? ex.solution->stats.at(key) : NAN;
          };
          const double cg = stat("cg_bound"), cg_s = stat("cg_seconds");
          const bool converged = stat("cg_converged") == 1;
          proven += converged;
          if (std::isfinite(cg_s)) times.push_back(cg_s);
          if (std::isfinite(cg) && cg > 0) gaps_plan.push_back(plan_f / cg - 1);
          std::fprintf(stderr, "%s N=%d day %d/%d (%s): plan %.3f, column generation bound %.3f (%s) in %.2f s;",
                       fam.c_str(), n, i + 1, count, inst.name().c_str(), plan_f, cg,
                       converged ? "converged" : "stopped", cg_s);
          if (csv.is_open())
            csv << fam << ',' << n << ',' << inst.name() << ',' << vehicles << ',' << to_string(ex.status) << ','
                << plan_f << ',' << cg << ',' << cg_s << ',' << converged;
          for (size_t k = 0; k < search_seconds.size(); ++k) {
            const engine::SolveReport s = run(inst, "search", search_seconds[k]);
            const double f = s.evaluation ? s.evaluation->objective : NAN;
            std::fprintf(stderr, " search %gs %.3f", search_seconds[k], f);
            if (csv.is_open()) csv << ',' << f;
            if (std::isfinite(cg) && cg > 0 && !std::isnan(f)) gaps[k].push_back(f / cg - 1);
          }
          std::fprintf(stderr, "\n");
          if (csv.is_open()) csv << '\n' << std::flush;
          continue;
        }
        const bool is_proven = ex.status == Status::Optimal;
        const double opt = plan_f;
        const double pool = ex.solution ? ex.solution->stats.at("routes") : NAN;
        const double bound = ex.solution ? ex.solution->stats.at("best_bound") : NAN;
        if (is_proven) {
          ++proven;
          times.push_back(ex.seconds);
          routes.push_back(pool);
        }
        std::fprintf(stderr, "%s N=%d day %d/%d (%s): exact %s %.3f in %.2f s, %g routes;", fam.c_str(), n, i + 1,
                     count, inst.name().c_str(), to_string(ex.status), opt, ex.seconds, pool);
        if (csv.is_open())
          csv << fam << ',' << n << ',' << inst.name() << ',' << vehicles << ',' << to_string(ex.status) << ',' << opt
              << ',' << bound << ',' << ex.seconds << ',' << pool;
        for (size_t k = 0; k < search_seconds.size(); ++k) {
          const engine::SolveReport s = run(inst, "search", search_seconds[k]);
          const double f = s.evaluation ? s.evaluation->objective : NAN;
          std::fprintf(stderr, " search %gs %.3f", search_seconds[k], f);
          if (csv.is_open()) csv << ',' << f;
          if (!is_proven || std::isnan(f)) continue;
          const double gap = f / opt - 1;
          gaps[k].push_back(gap);
          optimal[k] += gap <= 1e-9;
        }
        std::fprintf(stderr, "\n");
        if (csv.is_open()) csv << '\n' << std::flush;
      }
      auto mean_of = [](const std::vector<double>& v) {
        double sum = 0;
        for (double x : v) sum += x;
        return v.empty() ? NAN : sum / v.size();
      };
      if (bound_mode) {
        std::printf("| %s | %d | %d | %d/%d | %.2f / %.2f | %.3f%% / %.3f%% |", fam.c_str(), n, vehicles, proven, count,
                    median(times), max_of(times), 100 * mean_of(gaps_plan), 100 * max_of(gaps_plan));
        for (size_t k = 0; k < search_seconds.size(); ++k)
          std::printf(" %.3f%% / %.3f%% |", 100 * mean_of(gaps[k]), 100 * max_of(gaps[k]));
        std::printf("\n");
        std::fflush(stdout);
        continue;
      }
      std::printf("| %s | %d | %d | %d/%d | %.2f / %.2f | %.0f / %.0f |", fam.c_str(), n, vehicles, proven, count,
                  median(times), max_of(times), median(routes), max_of(routes));
      for (size_t k = 0; k < search_seconds.size(); ++k) {
        double mean = 0;
        for (double gap : gaps[k]) mean += gap;
        mean = gaps[k].empty() ? NAN : mean / gaps[k].size();
        std::printf(" %.3f%% / %.3f%%, %d/%zu |", 100 * mean, 100 * max_of(gaps[k]), optimal[k], gaps[k].size());
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf("\nload average at end %s\n", bench::load_average().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return nctd::bench::run_main("bench_exact", [&] { return run_bench(argc, argv); });
}
