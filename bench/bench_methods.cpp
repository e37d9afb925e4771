// Registered methods side by side on generated days (issue 10's table: the
// evolutionary baselines beside the search): for each family and N, days with
// seeds first-seed .. first-seed + count - 1 (the CLI's `nctd generate --seed S
// --count C` days), every method through engine::solve, so every plan is
// re-scored by the evaluator. Per method: feasible days, Viol.%, the mean
// MeanOT / MaxOT / OT over its feasible days (the paper's averages), the mean
// OT over the days every method solved (a like-for-like comparison), and the
// wall time per day of solve() (all of a method's --runs included).
// Markdown on stdout ("-": an average over no day), one CSV row per (day, method; the method quoted) to --csv as it
// finishes (flushed, so an interrupted campaign keeps what it did), progress on stderr.
//
// Usage: bench_methods --method SPEC [--method SPEC ...] [--families maebashi-sim] [--users 20,30,50]
//        [--count 20] [--first-seed 1] [--csv FILE]
// SPEC: a registered method with options, e.g. search:time-limit=1 or nsga2:runs=5,seed=1
//       (the options of `nctd solve`, without the dashes; seed defaults to 1).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "core/errors.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"

namespace {

using namespace nctd;

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, by);)
    if (!part.empty()) out.push_back(part);
  return out;
}

struct MethodRun {
  std::string label;  // the SPEC as given
  engine::SolveRequest request;
};

// "name:key=value,key=value" -> a validated request (InputError naming the part that is wrong).
MethodRun parse_spec(const std::string& spec) {
  MethodRun m;
  m.label = spec;
  const size_t colon = spec.find(':');
  m.request.method = spec.substr(0, colon);
  if (colon != std::string::npos)
    for (const std::string& kv : split(spec.substr(colon + 1), ',')) {
      const size_t eq = kv.find('=');
      const std::string key = kv.substr(0, eq);
      const engine::OptionSpec* option = engine::find_option(key);
      if (!option) throw InputError("--method " + spec, "unknown option '" + key + "'");
      if (option->type == engine::OptionType::Flag) {
        if (eq != std::string::npos) throw InputError("--method " + spec, "'" + key + "' is a flag, it takes no value");
        m.request.options.set(key, true);
      } else {
        if (eq == std::string::npos) throw InputError("--method " + spec, "'" + key + "' needs =VALUE");
        m.request.options.set(key, engine::parse_option(*option, kv.substr(eq + 1)));
      }
    }
  if (!m.request.options.given("seed")) m.request.options.set("seed", uint64_t{1});
  engine::validate_request(m.request);
  return m;
}

// A command-line number, range-checked by the options' own parser (InputError naming --name).
int64_t integer_arg(const std::string& name, const std::string& text, double min, double max) {
  return std::get<int64_t>(engine::parse_option({name, engine::OptionType::Integer, "", "", min, max}, text));
}

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

struct Totals {
  int feasible = 0, count = 0, common = 0;
  double mean_ot = 0, max_ot = 0, ot = 0, seconds = 0, common_ot = 0;
};

int run(int argc, char** argv) {
  std::vector<MethodRun> methods;
  std::string families = "maebashi-sim", users = "20,30,50", csv_path;
  int count = 20;
  uint64_t first_seed = 1;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "-h" || k == "--help") {
      std::printf(
          "usage: bench_methods --method SPEC [--method SPEC ...] [--families maebashi-sim] [--users 20,30,50]\n"
          "       [--count 20] [--first-seed 1] [--csv FILE]\n"
          "SPEC: a method of `nctd solve` with its options, e.g. search:time-limit=1 or nsga2:runs=5\n");
      return 0;
    }
    if (i + 1 >= argc) throw InputError(k, "needs a value");
    const std::string v = argv[i + 1];
    if (k == "--method")
      methods.push_back(parse_spec(v));
    else if (k == "--families")
      families = v;
    else if (k == "--users")
      users = v;
    else if (k == "--count")
      count = static_cast<int>(integer_arg("count", v, 1, 100000));
    else if (k == "--first-seed")
      first_seed = std::get<uint64_t>(engine::parse_option({"first-seed", engine::OptionType::Seed, "", "", 0, 0}, v));
    else if (k == "--csv")
      csv_path = v;
    else
      throw InputError(k, "unknown option (see --help)");
  }
  if (methods.empty()) throw InputError("--method", "give at least one method (see --help)");
  std::vector<std::pair<gen::Family, std::string>> family_list;
  for (const std::string& f : split(families, ',')) {
    const auto family = gen::parse_family(f);
    if (!family) throw InputError("--families", "unknown family '" + f + "'");
    family_list.push_back({*family, f});
  }
  std::vector<int> sizes;
  for (const std::string& n : split(users, ',')) sizes.push_back(static_cast<int>(integer_arg("users", n, 1, 5000)));
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) throw InputError(csv_path, "cannot write the CSV file");
    csv << "family,users,instance,vehicles,method,status,feasible,mean_ot,max_ot,ot,seconds,iterations\n";
  }

  std::printf("bench_methods: days %s, N %s, seeds %llu..%llu; machine %s, %u cores, load average at start %s\n",
              families.c_str(), users.c_str(), static_cast<unsigned long long>(first_seed),
              static_cast<unsigned long long>(first_seed + count - 1), bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(), bench::load_average().c_str());
  for (const MethodRun& m : methods) std::printf("  method %s\n", m.label.c_str());
  std::printf(
      "\n| family | N | NV | method | feasible | Viol.%% | MeanOT | MaxOT | OT | OT, days all solved | time/day s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [family, family_name] : family_list) {
    for (int n : sizes) {
      std::vector<Totals> totals(methods.size());
      int vehicles = 0, all_solved = 0;
      for (int i = 0; i < count; ++i) {
        gen::GenerateOptions g;
        g.family = family;
        g.users = n;
        g.seed = first_seed + static_cast<uint64_t>(i);
        const Instance inst = io::build_instance(gen::generate(g));
        vehicles = inst.num_vehicles();
        std::vector<double> ots(methods.size(), NAN);
        std::fprintf(stderr, "%s N=%d day %d/%d (%s):", family_name.c_str(), n, i + 1, count, inst.name().c_str());
        for (size_t m = 0; m < methods.size(); ++m) {
          const engine::SolveReport r = engine::solve(inst, methods[m].request);
          Totals& t = totals[m];
          ++t.count;
          t.seconds += r.seconds;
          const bool feasible = r.evaluation && r.evaluation->feasible;
          if (feasible) {
            ++t.feasible;
            t.mean_ot += r.evaluation->mean_ot;
            t.max_ot += r.evaluation->max_ot;
            t.ot += r.evaluation->ot;
            ots[m] = r.evaluation->ot;
          }
          std::fprintf(stderr, " %s %s", methods[m].request.method.c_str(),
                       feasible ? std::to_string(r.evaluation->ot).c_str() : "-");
          if (csv.is_open()) {
            csv << family_name << ',' << n << ',' << inst.name() << ',' << vehicles << ",\"" << methods[m].label
                << "\"," << to_string(r.status) << ',' << feasible << ',';
            if (feasible)
              csv << r.evaluation->mean_ot << ',' << r.evaluation->max_ot << ',' << r.evaluation->ot;
            else
              csv << ",,";
            csv << ',' << r.seconds << ',' << r.iterations << '\n' << std::flush;
          }
        }
        std::fprintf(stderr, "\n");
        bool every = true;
        for (double ot : ots) every = every && !std::isnan(ot);
        if (!every) continue;
        ++all_solved;
        for (size_t m = 0; m < methods.size(); ++m) totals[m].common_ot += ots[m];
      }
      for (size_t m = 0; m < methods.size(); ++m) {
        const Totals& t = totals[m];
        auto mean = [&](double sum, int days) { return days ? fmt_number(sum / days) : std::string("-"); };
        std::printf("| %s | %d | %d | %s | %d/%d | %.1f | %s | %s | %s | %s (%d days) | %.3f |\n", family_name.c_str(),
                    n, vehicles, methods[m].label.c_str(), t.feasible, t.count,
                    100.0 * (t.count - t.feasible) / t.count, mean(t.mean_ot, t.feasible).c_str(),
                    mean(t.max_ot, t.feasible).c_str(), mean(t.ot, t.feasible).c_str(),
                    mean(t.common_ot, all_solved).c_str(), all_solved, t.seconds / t.count);
      }
      std::fflush(stdout);
    }
  }
  std::printf("\nload average at end %s\n", bench::load_average().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return nctd::bench::run_main("bench_methods", [&] { return run(argc, argv); });
}
