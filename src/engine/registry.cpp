#include "engine/registry.h"

#include <algorithm>

#include "core/errors.h"

namespace nctd::engine {

bool MethodInfo::reads(const std::string& option) const {
  return std::find(options.begin(), options.end(), option) != options.end();
}

namespace {
constexpr double kMaxSeconds = kMaxOptionSeconds;
constexpr double kMaxCount = 4.0e18;

std::deque<OptionSpec>& table() {
  static std::deque<OptionSpec> table{
      {"time-limit", OptionType::Number, "wall-clock limit in seconds (default: the method's)", "", 0, kMaxSeconds,
       't'},
      {"max-iterations", OptionType::Integer,
       "stop after this many iterations (deterministic across machines; without --time-limit no time limit applies)",
       "", 0, kMaxCount},
      {"max-no-improvement", OptionType::Integer,
       "stop after this many iterations without a new best (without --time-limit no time limit applies)", "", 1,
       kMaxCount},
      {"seed", OptionType::Seed, "random seed (0 .. 2^64-1)", "1"},
      {"warm-start", OptionType::Path, "starting plan / first incumbent (solution JSON)", ""},
      {"neighbours", OptionType::Integer, "granular neighbourhood size", "20", 1, 10000},
      {"allow-unassigned", OptionType::Flag,
       "when no plan serves everybody: the plan serving the most users found (status partial, exit 1), its "
       "unassigned users, and per user the least relaxation that admits them",
       ""},
      {"no-warm-start", OptionType::Flag, "do not start from the insertion heuristic", ""},
      {"threads", OptionType::Integer,
       "threads (milp, exact: CBC's; model: LibTorch's; hgs: islands that exchange their best, docs/SEARCH.md)", "1", 1,
       256},
      {"log-level", OptionType::Integer, "0 silent, 1 CBC log, 2 with Clp", "0", 0, 2},
      {"export", OptionType::Path, "write the model as MPS to this file", ""},
      {"export-lp", OptionType::Path, "write the model as LP to this file", ""},
      {"use-all-vehicles", OptionType::Flag, "the paper's form: every vehicle used exactly once", ""},
      {"tight-big-m", OptionType::Flag, "smallest valid big-M per constraint", ""},
      {"strengthen", OptionType::Flag,
       "milp: add aggregated stay rows per user (valid, a much higher LP bound; not the paper's model as written)", ""},
      // Above 1e5 minutes CBC's tolerances times M exceed the time tolerance and
      // its optimality and infeasibility claims become wrong (measured: 1e10
      // called a feasible day infeasible); milp::kMaxBigM.
      {"population", OptionType::Integer, "population size (and population x users at most 2e7)", "200", 2, 100000},
      {"generations", OptionType::Integer, "generations", "400", 1, kMaxCount},
      {"evaluations", OptionType::Integer, "plan evaluations in all (the initial population counts)", "80000", 1,
       kMaxCount},
      {"runs", OptionType::Integer, "independent runs (seeds seed..seed+K-1); the best feasible plan is reported", "1",
       1, 1000},
      {"front", OptionType::Path,
       "write the non-dominated feasible plans (MeanOT, MaxOT, plan) here: JSON for *.json, else CSV", ""},
      {"max-routes", OptionType::Integer,
       "enumerate at most this many routes (memory); beyond: no proof, column generation's bound", "5000000", 1, 1e9},
      {"bound-only", OptionType::Flag,
       "exact: no enumeration; the search's plan and column generation's lower bound (days too large to prove)", ""},
      {"search-time", OptionType::Number, "seconds of search for the upper bound that caps the routes", "1", 0,
       kMaxSeconds},
      {"big-m", OptionType::Number, "the big-M constant in minutes (raised when too small for the day)", "300", 1, 1e5},
  };
  return table;
}

bool same_declaration(const OptionSpec& a, const OptionSpec& b) {
  return a.name == b.name && a.type == b.type && a.help == b.help && a.default_text == b.default_text &&
         a.min == b.min && a.max == b.max && a.short_name == b.short_name;
}
}  // namespace

const std::deque<OptionSpec>& option_table() { return table(); }

const OptionSpec* find_option(const std::string& name) {
  for (const OptionSpec& s : option_table())
    if (s.name == name) return &s;
  return nullptr;
}

namespace {
std::vector<MethodInfo>& method_list() {
  static std::vector<MethodInfo> list{search_method(),    hgs_method(),   milp_method(), exact_method(),
                                      insertion_method(), nsga2_method(), moead_method()};
  return list;
}
}  // namespace

const std::vector<MethodInfo>& methods() { return method_list(); }

void register_method(MethodInfo method) {
  for (const MethodInfo& m : method_list())
    if (m.name == method.name) throw InternalError("method \"" + method.name + "\" registered twice");
  for (const OptionSpec& spec : method.declares) {  // all checked before any is added
    const OptionSpec* known = find_option(spec.name);
    if (known && !same_declaration(*known, spec))
      throw InternalError("option \"" + spec.name + "\" of method " + method.name + " is declared otherwise already");
  }
  for (const OptionSpec& spec : method.declares)
    if (!find_option(spec.name)) table().push_back(spec);
  method_list().push_back(std::move(method));
}

const MethodInfo& find_method(const std::string& name) {
  std::string known;
  for (const MethodInfo& m : methods()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw InputError("--method", "unknown method \"" + name + "\" (" + known + ")");
}

}  // namespace nctd::engine
