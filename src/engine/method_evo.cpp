// The paper's evolutionary baselines (evo/evolution.h) as registered methods,
// nsga2 and moead: --runs K independent runs (seeds seed .. seed+K-1, the
// paper's best-of-K protocol) report the best feasible plan by the SPEC
// objective; --front FILE writes the feasible plans of all runs' final
// populations that no other one dominates in (MeanOT, MaxOT), for a user who
// picks a trade-off: JSON when FILE ends in .json (each entry a solution file
// `nctd evaluate` reads), else CSV. Empty (a header, or no entries) when no
// run found a feasible plan.
#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/registry.h"
#include "evo/evolution.h"
#include "io/files.h"
#include "io/solution_json.h"

namespace nctd::engine {

namespace {

// Every member holds a tour of all users, and NSGA-II up to four populations at once (the population, parents
// and children, the next one): 2e7 genes are 80 MB per population, about the size of the largest day's own
// tables. With --population's own range [2, 100000] this allows the whole range up to 200 users (issue 31).
constexpr long long kMaxGenes = 20'000'000;

std::string plan_text(const Instance& inst, const Solution& plan) {
  std::string s;
  for (const Route& r : plan.routes) {
    s += (s.empty() ? "" : ";") + inst.vehicle_id(r.vehicle) + ":";
    for (size_t k = 0; k < r.users.size(); ++k) s += (k ? " " : "") + inst.user_id(r.users[k]);
  }
  return s;
}

// A CSV field (RFC 4180): quoted when it holds a comma, quote or line break (user ids may).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::string front_text(const Instance& inst, const Objective& objective, const std::string& method,
                       const std::vector<evo::Member>& front, bool json) {
  if (json) {
    nlohmann::json plans = nlohmann::json::array();
    for (const evo::Member& m : front) {
      Solution plan = evo::decode_genome(inst, objective, m.genome);
      plan.method = method;
      plans.push_back(io::solution_to_json(inst, plan, evaluate(inst, plan, objective)));
    }
    return nlohmann::json{{"format", "nctd-front/1"}, {"instance", inst.name()}, {"plans", plans}}.dump(2) + "\n";
  }
  std::string s = "mean_ot,max_ot,objective,plan\n";
  for (const evo::Member& m : front)
    s += fmt::format("{:.6f},{:.6f},{:.6f},{}\n", m.fitness.mean_ot, m.fitness.max_ot, m.fitness.objective,
                     csv_field(plan_text(inst, evo::decode_genome(inst, objective, m.genome))));
  return s;
}

bool is_json_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".json";
}

MethodInfo evolution_method(const std::string& name, bool nsga2) {
  MethodInfo m;
  m.name = name;
  m.summary = nsga2 ? "NSGA-II with Deb's feasibility rule (the paper's baseline; population 200, 400 generations)"
                    : "MOEA/D, Tchebycheff, with Deb's feasibility rule (the paper's baseline; 80,000 evaluations)";
  m.options = {"time-limit", "seed", "population", nsga2 ? "generations" : "evaluations", "runs", "front"};
  m.run = [nsga2, name](const MethodContext& c) {
    evo::EvolutionOptions o;
    o.population = static_cast<int>(c.options.integer("population", o.population));
    const long long users = std::max(1, c.instance.num_users());
    if (static_cast<long long>(o.population) * users > kMaxGenes)
      throw InputError("--population", "population x users must be at most " + std::to_string(kMaxGenes) +
                                           " (each member holds a tour of all users): got " +
                                           std::to_string(o.population) + " x " + std::to_string(users) + "; at most " +
                                           std::to_string(kMaxGenes / users) + " for this day");
    o.generations = c.options.integer("generations", o.generations);
    o.evaluations = c.options.integer("evaluations", o.evaluations);
    o.objective = c.objective;
    o.on_progress = c.progress;
    const long runs = c.options.integer("runs", 1);
    MethodOutcome out;
    std::optional<evo::Member> best;
    std::vector<evo::Member> front;  // of every run so far, for --front
    long generations = 0, runs_done = 0;
    for (long run = 0; run < runs && !c.stop.stop_requested(); ++run, ++runs_done) {
      o.seed = c.seed + static_cast<uint64_t>(run);
      evo::EvolutionResult r = nsga2 ? evo::run_nsga2(c.instance, o, c.stop) : evo::run_moead(c.instance, o, c.stop);
      generations += r.generations;
      const std::optional<evo::Member> b = evo::best_feasible(r.population);
      if (b && (!best || b->fitness.objective < best->fitness.objective)) best = b;
      if (c.options.given("front")) {
        // The front of all runs is the front of (the front so far + this run): memory stays one population
        // (all final populations were kept: --runs 1000 x a large population).
        front.insert(front.end(), std::make_move_iterator(r.population.begin()),
                     std::make_move_iterator(r.population.end()));
        front = evo::feasible_front(front);
      }
    }
    out.iterations = generations;
    if (runs_done < runs)
      out.notes.push_back("stopped after " + std::to_string(runs_done) + " of " + std::to_string(runs) +
                          " runs (the time limit covers all runs)");
    if (c.options.given("front"))
      io::write_text_file_atomic(c.options.path("front"), front_text(c.instance, c.objective, name, front,
                                                                     is_json_name(c.options.path("front"))));
    if (best) {
      out.plan = evo::decode_genome(c.instance, c.objective, best->genome);
      out.status = Status::Feasible;
    } else {
      out.notes.push_back("no feasible member in the final population of any run (Viol.)");
    }
    return out;
  };
  return m;
}

}  // namespace

MethodInfo nsga2_method() { return evolution_method("nsga2", true); }
MethodInfo moead_method() { return evolution_method("moead", false); }

}  // namespace nctd::engine
