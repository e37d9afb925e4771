#include "search/search.h"

#include <algorithm>

#include "core/evaluator.h"
#include "core/rng.h"
#include "search/insertion.h"
#include "search/local_search.h"
#include "search/neighbours.h"
#include "search/repair.h"
#include "search/ruin_recreate.h"
#include "search/search_state.h"
#include "search/trip_slots.h"

namespace nctd::search {

namespace {

// (unassigned users, objective), compared lexicographically.
struct Score {
  int unassigned = 0;
  double objective = 0;
  static Score of(const SearchState& s) { return {static_cast<int>(s.unassigned().size()), s.objective()}; }
  bool better_than(const Score& o) const {
    if (unassigned != o.unassigned) return unassigned < o.unassigned;
    return objective < o.objective - Objective::kCostEps;
  }
};

std::vector<int> by_requested_time(const Instance& inst, std::vector<int> users) {
  std::stable_sort(users.begin(), users.end(), [&](int a, int b) { return inst.requested(a) < inst.requested(b); });
  return users;
}

// The starting plan: the given one (through Algorithm 3 when it has too many
// routes or routes without vehicle; infeasible routes are dropped by load),
// else the search's own recreate from empty, else, for small N where it is
// cheap, the cheapest-insertion construction when that covers more users.
void load_initial(const Instance& inst, const SearchOptions& opt, const Neighbours& nb, SearchState& s) {
  if (opt.initial) {
    std::vector<Route> routes = opt.initial->routes;
    const bool needs_repair = std::any_of(routes.begin(), routes.end(),
                                          [](const Route& r) { return r.vehicle == kNoVehicle && !r.users.empty(); });
    if (needs_repair || static_cast<int>(routes.size()) > inst.num_vehicles())
      routes = repair_vehicle_number(inst, std::move(routes)).routes;
    s.load(routes);
  } else {
    s.load({});
  }
  recreate(s, nb, by_requested_time(inst, s.unassigned()));
  constexpr int kConstructUpTo = 300;  // construct_cheapest_insertion is O(N^2) route checks per order
  if (!s.unassigned().empty() && !opt.initial && inst.num_users() <= kConstructUpTo)
    if (auto sol = construct_cheapest_insertion(inst)) {
      // On trip slots the construction knows no turnaround: load() drops the routes that break a chain, so their
      // users are recreated, and the construction is kept only when it then leaves fewer users out.
      const SearchState::Snapshot recreated = s.snapshot();
      const size_t before = s.unassigned().size();
      s.load(sol->routes);
      if (!s.unassigned().empty()) recreate(s, nb, by_requested_time(inst, s.unassigned()));
      if (s.unassigned().size() > before) s.restore(recreated);
    }
}

}  // namespace

SearchResult solve_search(const Instance& day, const SearchOptions& day_opt, StopToken& stop) {
  auto out_of_time = [&] { return stop.stop_requested(); };

  SearchResult result;
  const int n = day.num_users();
  Rng rng(day_opt.seed);
  const Objective objective = day_opt.objective ? *day_opt.objective : Objective::of(day);
  // Second trips (docs/PROBLEM.md "Multi-trip"): the search plans on a slot per vehicle and trip (trip_slots.h)
  // and every plan it reports is mapped back to the day and judged there. The mean's weight is scaled so that
  // the slots' mean (over T times the fleet) is the day's.
  const std::optional<Instance> slots_day =
      day.multi_trip() ? std::optional<Instance>(trip_slots_day(day)) : std::nullopt;
  const Instance& inst = slots_day ? *slots_day : day;
  const TripLayout layout = trip_layout(day);
  SearchOptions opt = day_opt;
  std::optional<SegmentModel> slot_model;
  if (slots_day) {
    Weights w = objective.weights();
    w.mean *= layout.trips;
    slot_model.emplace(inst, Objective(w), layout);
    if (opt.initial) opt.initial->routes = slot_routes(layout, opt.initial->routes);
  } else {
    slot_model.emplace(inst, objective);
  }
  const SegmentModel& model = *slot_model;
  const auto to_day = [&](std::vector<Route> routes) {
    return slots_day ? day_routes(layout, std::move(routes)) : routes;
  };
  const Neighbours nb(inst, opt.neighbours);
  LocalSearch ls(nb);

  SearchState current(model);
  load_initial(inst, opt, nb, current);
  ls.run(current, {}, out_of_time);

  // The best plan is kept as a snapshot (users per slot), taken only when a
  // new best is found; every iteration works on `current` in place and rolls
  // back through its undo log when the candidate is rejected.
  SearchState::Snapshot best = current.snapshot();
  Score best_score = Score::of(current), current_score = best_score;
  std::optional<Solution> best_feasible;
  auto record_best = [&] {
    if (best_score.unassigned == 0) {
      Solution sol;
      sol.routes = to_day(current.to_routes());                         // current is the best plan here
      if (evaluate(day, sol).feasible) best_feasible = std::move(sol);  // the evaluator has the last word
    }
  };
  auto report = [&](long iteration, bool improved) {
    if (!opt.on_progress) return;
    ProgressEvent e;
    e.seconds = stop.elapsed_s();
    e.iteration = iteration;
    e.objective = best_score.objective;
    e.unassigned = best_score.unassigned;
    e.improved = improved;
    opt.on_progress(e);
  };
  record_best();
  report(0, true);

  const int max_ruin = opt.max_ruin > 0 ? opt.max_ruin : std::min(n, std::max(3, std::min(40, n / 10)));
  long iteration = 0, last_improvement = 0;
  while (n > 0 && !out_of_time()) {
    ++iteration;
    // Share of the budget used once this iteration counts (as iteration / max).
    const double progress = stop.limits().max_iterations > 0
                                ? std::min(1.0, double(iteration) / double(stop.limits().max_iterations))
                                : stop.fraction_used();
    current.checkpoint();  // changed in place below, rolled back if rejected
    const int pick = rng.uniform_int(0, 3);
    const RuinKind kind = pick < 2 ? RuinKind::Neighbourhood : pick == 2 ? RuinKind::Random : RuinKind::Route;
    const int q = rng.uniform_int(1, max_ruin);
    std::vector<int> removed = ruin(current, nb, kind, q, rng);
    std::vector<int> order = current.unassigned();
    if (rng.bernoulli(0.5)) {
      order = by_requested_time(inst, std::move(order));
    } else {
      rng.shuffle(order);
    }
    std::vector<int> touched = recreate(current, nb, order);
    for (int u : removed)
      for (int v : nb.of(u))
        if (current.slot_of(v) >= 0) touched.push_back(v);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    ls.run(current, touched, out_of_time);

    const Score cand_score = Score::of(current);
    const double threshold = opt.start_threshold * (1 - progress) * std::abs(best_score.objective);
    const bool accept = cand_score.unassigned < current_score.unassigned ||
                        (cand_score.unassigned == current_score.unassigned &&
                         cand_score.objective < current_score.objective + threshold);
    if (accept) {
      current.commit();
      current_score = cand_score;
    } else {
      current.rollback();
    }
    const bool improved = current_score.better_than(best_score);
    if (improved) {
      best = current.snapshot();
      best_score = current_score;
      last_improvement = iteration;
      record_best();
    } else if (iteration - last_improvement > opt.restart_after) {
      current.restore(best);
      current_score = best_score;
      last_improvement = iteration;
    }
    report(iteration, improved);
    if (stop.after_iteration(improved)) break;
  }

  result.iterations = iteration;
  for (const auto& op : ls.operators()) result.moves_applied[op->name()] = op->counters.applied;
  result.unassigned = best_score.unassigned;
  if (best_feasible) {
    best_feasible->method = "search";
    best_feasible->seed = opt.seed;
    best_feasible->status = Status::Feasible;
    best_feasible->stats["iterations"] = static_cast<double>(iteration);
    result.objective = evaluate(day, *best_feasible, objective).objective;
    result.status = Status::Feasible;
  }
  if (!best_feasible && n > 0) {
    current.restore(best);
    Solution partial;
    partial.routes = to_day(current.to_routes());
    partial.method = "search";
    partial.seed = opt.seed;
    partial.status = Status::Partial;
    partial.stats["iterations"] = static_cast<double>(iteration);
    result.best_partial = std::move(partial);
  }
  result.seconds = stop.elapsed_s();
  if (best_feasible) best_feasible->runtime_ms = result.seconds * 1000;
  result.best = std::move(best_feasible);
  return result;
}

}  // namespace nctd::search
