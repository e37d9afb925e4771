#include "search/hgs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <thread>

#include "core/evaluator.h"
#include "core/rng.h"
#include "search/crossover.h"
#include "search/insertion.h"
#include "search/neighbours.h"
#include "search/penalised_ls.h"
#include "search/penalised_state.h"

namespace nctd::search {

namespace {

Solution to_solution(const Individual& ind) {
  Solution sol;
  for (int k = 0; k < static_cast<int>(ind.routes.size()); ++k)
    if (!ind.routes[k].empty()) sol.routes.emplace_back(k, ind.routes[k]);
  return sol;
}

// The penalty weights and the feasibility of the last educated plans, per kind of rule.
class PenaltyControl {
 public:
  PenaltyControl(const Penalties& start, double target) : p_(start), target_(target) {}
  const Penalties& penalties() const { return p_; }
  // Records an educated plan; true when the weights changed (every 100 plans).
  bool record(const Violations& v) {
    history_[0].push_back(v.time == 0);
    history_[1].push_back(v.seats == 0);
    history_[2].push_back(v.pairs == 0);
    if (++since_update_ < kWindow) return false;
    since_update_ = 0;
    double* weights[3] = {&p_.time, &p_.seats, &p_.pairs};
    for (int r = 0; r < 3; ++r) {
      const double share =
          static_cast<double>(std::count(history_[r].begin(), history_[r].end(), true)) / history_[r].size();
      if (share < target_ - 0.05) *weights[r] = std::min(*weights[r] * 1.2, kMax);
      if (share > target_ + 0.05) *weights[r] = std::max(*weights[r] * 0.85, kMin);
      history_[r].clear();
    }
    return true;
  }

 private:
  static constexpr int kWindow = 100;
  static constexpr double kMin = 1e-3, kMax = 1e5;
  Penalties p_;
  double target_;
  std::array<std::deque<bool>, 3> history_;
  int since_update_ = 0;
};

// One whole search: its population, penalty control and best plan (see hgs.h).
class Island {
 public:
  Island(const Instance& inst, const Objective& objective, const SegmentModel& model, const Neighbours& nb,
         const PopulationSearchOptions& opt, uint64_t seed, std::function<bool()> should_stop,
         std::vector<Solution> given, RoutePoolSolver* route_pool = nullptr, StopToken* stop = nullptr)
      : inst_(inst),
        objective_(objective),
        nb_(nb),
        opt_(opt),
        should_stop_(std::move(should_stop)),
        rng_(seed),
        control_(start_penalties(inst, objective), opt.target_feasible),
        state_(model, control_.penalties()),
        ls_(nb),
        pop_(opt.population),
        given_(std::move(given)),
        route_pool_(route_pool),
        stop_(stop) {
    random_left_ = initial_size();
    ls_.set_on_feasible([this] { note_passed(); });
  }
  Island(const Island&) = delete;  // the descent's hook holds `this`
  Island& operator=(const Island&) = delete;

  // One iteration: the next plan of the first population (the given ones,
  // then random ones) or a child, educated and added; true on a new best.
  bool step() {
    if (next_given_ < given_.size()) {
      load_plan(given_[next_given_++]);
    } else if (random_left_ > 0) {
      --random_left_;
      random_plan();
    } else {
      // Parents are copied: adding the child may remove them from the population.
      const Individual a = pop_.select(rng_);
      const Individual b = pop_.select(rng_);
      state_.load(selective_route_exchange(inst_, a, b, rng_, missing_, opt_.max_exchanged_routes), true);
      rng_.shuffle(missing_);
      insert_missing(state_, nb_, missing_);
      // The child differs from parent a in some routes: their users and
      // those users' neighbours are what the descent must test first.
      start_.clear();
      for (int k = 0; k < state_.num_slots(); ++k)
        if (state_.users(k) != a.routes[k]) add_with_neighbours(state_.users(k));
      improved_start_ = true;
    }
    const bool improved = educate(improved_start_ ? &start_ : nullptr);
    improved_start_ = false;
    ++iterations_;
    if (improved) last_improvement_ = iterations_;
    if (random_left_ == 0 && next_given_ == given_.size() && iterations_ - last_improvement_ > opt_.restart_after) {
      pop_.clear();  // a new first population of random plans; the best is kept apart
      random_left_ = initial_size();
      last_improvement_ = iterations_;
    }
    if (route_pool_ && best_ && iterations_ - last_improvement_ >= opt_.recombine_after &&
        iterations_ - last_recombined_ >= opt_.recombine_after && route_pool_->size() > pooled_at_last_)
      recombine();
    return improved;
  }

  const std::optional<Individual>& best() const { return best_; }
  long iterations() const { return iterations_; }
  // Another island's best: joins the population, and becomes this island's best.
  void receive(const Individual& ind) {
    if (route_pool_)  // the pool's warm start is the best plan (consider_best)
      for (const std::vector<int>& r : ind.routes) route_pool_->add(r);
    Individual copy = ind;
    copy.reprice(control_.penalties());
    pop_.add(copy);
    best_ = std::move(copy);
  }

 private:
  int initial_size() const { return opt_.initial_size > 0 ? opt_.initial_size : 4 * opt_.population.mu; }
  // A seat over or a pair together weighs a typical facility leg; a minute
  // late, a minute of cost. With a cost per vehicle (the VRPTW literature's
  // fewer vehicles first, docs/VRPTW.md) a route's users can be pushed into
  // the others at the price of the breaks they cause, so the weights start
  // where the saved vehicle pays for a day's span of lateness, a vehicle's
  // seats over or one pair together; the control adapts from there.
  static Penalties start_penalties(const Instance& inst, const Objective& objective) {
    double mean_leg = 0;
    for (int u = 1; u <= inst.num_users(); ++u) mean_leg += inst.travel(0, u) / inst.num_users();
    const double vehicle = objective.sum_weight(inst.num_vehicles()) * objective.weights().vehicle;
    int64_t most_seats = 1;
    for (int k = 0; k < inst.num_vehicles(); ++k)
      most_seats = std::max<int64_t>({most_seats, inst.wheelchair_seats(k), inst.normal_seats(k)});
    const double span = std::max(1.0, inst.day_end() - inst.day_start());
    Penalties p;
    p.time = std::max(1.0, vehicle / span);
    p.seats = std::max({1.0, mean_leg, vehicle / static_cast<double>(most_seats)});
    p.pairs = std::max({1.0, mean_leg, vehicle});
    return p;
  }
  static bool beats(double objective, const std::optional<Individual>& than) {
    return !than || objective < than->objective - kImproveEps * (1 + std::fabs(than->objective));
  }
  // The plan becomes the best when it breaks nothing, beats the best and the
  // evaluator finds it feasible; true then.
  bool consider_best(Individual ind) {
    if (!ind.feasible || !beats(ind.objective, best_)) return false;
    if (!evaluate(inst_, to_solution(ind), objective_).feasible) return false;
    if (route_pool_)  // the pool's warm start is the best plan: its routes must be pooled
      for (const std::vector<int>& r : ind.routes) route_pool_->add(r);
    best_ = std::move(ind);
    return true;
  }
  // The pool's best plan, educated at the next step (as a given plan). The
  // time is the run's: the share of what is left, at most recombine_max_s.
  void recombine() {
    last_recombined_ = iterations_;
    pooled_at_last_ = route_pool_->size();
    StopLimits limits;
    limits.time_limit_s = std::min(opt_.recombine_max_s, opt_.recombine_share * stop_->remaining_s());
    StopToken inner(limits, stop_->interrupt());
    if (std::optional<Solution> plan = route_pool_->solve(to_solution(*best_), inner))
      given_.push_back(std::move(*plan));
  }
  // A feasible plan the descent passes (set_on_feasible): the best of them is
  // kept aside, O(N), and judged by the evaluator once the descent ends
  // (flush_passed), not at every move: on a first descent from a feasible
  // construction nearly every move would be a new best.
  void note_passed() {
    if (beats(state_.objective(), best_) && beats(state_.objective(), passed_)) passed_ = Individual::of(state_);
  }
  void flush_passed() {
    if (passed_) found_in_descent_ |= consider_best(std::move(*passed_));
    passed_.reset();
  }
  // Adds the state's plan; true when it is a new best.
  bool keep() {
    if (route_pool_)
      for (int k = 0; k < state_.num_slots(); ++k)
        if (state_.size(k) > 0 && state_.violations(k).none()) route_pool_->add(state_.users(k));
    Individual ind = Individual::of(state_);
    const bool improved = consider_best(ind);
    pop_.add(ind);
    return improved;
  }
  void add_with_neighbours(const std::vector<int>& users) {
    for (int u : users) {
      start_.push_back(u);
      for (int v : nb_.of(u)) start_.push_back(v);
    }
  }
  // Educates the state's plan (testing `start` first, all users when null),
  // adds it, repairs it when it breaks a rule.
  bool educate(const std::vector<int>* start) {
    found_in_descent_ = false;
    ls_.run(state_, rng_, should_stop_, start);
    flush_passed();
    if (control_.record(state_.violations())) {
      pop_.reprice(control_.penalties());
      state_.set_penalties(control_.penalties());
    }
    bool improved = keep();
    if (!state_.feasible() && rng_.bernoulli(opt_.repair_probability)) {
      Penalties strong = control_.penalties();
      strong.time *= 10, strong.seats *= 10, strong.pairs *= 10;
      state_.set_penalties(strong);
      // Higher weights change only the moves of the routes that break a rule.
      start_.clear();
      for (int k = 0; k < state_.num_slots(); ++k)
        if (!state_.violations(k).none()) add_with_neighbours(state_.users(k));
      ls_.run(state_, rng_, should_stop_, &start_);
      flush_passed();
      state_.set_penalties(control_.penalties());
      if (state_.feasible()) improved |= keep();
    }
    return improved || found_in_descent_;
  }
  void random_plan() {
    const int n = inst_.num_users();
    state_.load(std::vector<std::vector<int>>(inst_.num_vehicles()), true);
    missing_.resize(n);
    for (int u = 1; u <= n; ++u) missing_[u - 1] = u;
    rng_.shuffle(missing_);
    insert_missing(state_, nb_, missing_);
  }
  // A given plan: its routes on their vehicles, the rest inserted.
  void load_plan(const Solution& sol) {
    const int n = inst_.num_users();
    std::vector<std::vector<int>> slots(inst_.num_vehicles());
    std::vector<char> placed(n + 1, 0);
    for (const Route& r : sol.routes) {
      if (r.vehicle < 0 || r.vehicle >= inst_.num_vehicles() || !slots[r.vehicle].empty()) continue;
      for (int u : r.users)
        if (u >= 1 && u <= n && !placed[u] && (inst_.fixed_vehicle(u) < 0 || inst_.fixed_vehicle(u) == r.vehicle)) {
          slots[r.vehicle].push_back(u);
          placed[u] = 1;
        }
    }
    state_.load(slots, true);
    missing_.clear();
    for (int u = 1; u <= n; ++u)
      if (!placed[u]) missing_.push_back(u);
    insert_missing(state_, nb_, missing_);
  }

  const Instance& inst_;
  const Objective& objective_;
  const Neighbours& nb_;
  const PopulationSearchOptions& opt_;
  std::function<bool()> should_stop_;
  Rng rng_;
  PenaltyControl control_;
  PenalisedState state_;
  PenalisedLocalSearch ls_;
  Population pop_;
  std::vector<Solution> given_;
  size_t next_given_ = 0;
  int random_left_ = 0;
  std::vector<int> missing_;
  std::vector<int> start_;  // users the next descent tests first
  bool improved_start_ = false;
  bool found_in_descent_ = false;     // a descent passed a new best (set_on_feasible)
  std::optional<Individual> passed_;  // the best feasible plan the running descent passed, unjudged
  std::optional<Individual> best_;
  long iterations_ = 0, last_improvement_ = 0;
  RoutePoolSolver* route_pool_;  // null: no recombination
  StopToken* stop_;              // the run's (with route_pool_)
  long last_recombined_ = 0;
  size_t pooled_at_last_ = 0;
};

}  // namespace

SearchResult solve_population_search(const Instance& inst, const PopulationSearchOptions& opt, StopToken& stop) {
  SearchResult result;
  const int n = inst.num_users();
  const Objective objective = opt.objective ? *opt.objective : Objective::of(inst);
  const SegmentModel model(inst, objective);
  if (n == 0 || inst.num_vehicles() == 0) {
    if (n == 0) {
      Solution sol;
      sol.method = "hgs";
      sol.seed = opt.seed;
      sol.status = Status::Feasible;
      result.best = std::move(sol);
      result.status = Status::Feasible;
    }
    result.seconds = stop.elapsed_s();
    return result;
  }
  const Neighbours nb(inst, opt.neighbours, opt.proximity);
  auto out_of_time = [&stop] { return stop.stop_requested(); };
  // The first population's given plans, the same for every island: the warm
  // start, then the construction (small days) or a short trajectory search.
  std::vector<Solution> given;
  if (opt.initial) given.push_back(*opt.initial);
  constexpr int kConstructUpTo = 300;  // construct_cheapest_insertion is O(N^2) route checks per order
  if (n <= std::min(kConstructUpTo, opt.trajectory_start_above))
    if (auto sol = construct_cheapest_insertion(inst)) given.push_back(std::move(*sol));
  if (n > opt.trajectory_start_above) {
    StopLimits limits;
    limits.time_limit_s = opt.trajectory_share * stop.remaining_s();
    limits.max_iterations = opt.trajectory_iterations_per_user * n;
    StopToken inner(limits, stop.interrupt());
    SearchOptions so;
    so.seed = opt.seed;
    so.objective = objective;
    so.initial = opt.initial;
    so.neighbours = opt.neighbours;
    if (auto plan = solve_search(inst, so, inner).best) given.push_back(std::move(*plan));
  }
  const int threads = std::max(1, opt.threads);
  std::vector<std::unique_ptr<Island>> islands;
  for (int t = 0; t < threads; ++t)
    islands.push_back(std::make_unique<Island>(inst, objective, model, nb, opt,
                                               t == 0 ? opt.seed : derived_seed(opt.seed, t), out_of_time, given,
                                               t == 0 ? opt.route_pool.get() : nullptr, &stop));
  long iteration = 0;
  const Individual* best = nullptr;
  double best_objective = std::numeric_limits<double>::infinity();  // of the best after the last epoch
  auto report = [&](bool improved) {
    if (!opt.on_progress) return;
    ProgressEvent e;
    e.seconds = stop.elapsed_s();
    e.iteration = iteration;
    e.objective = best ? best->objective : 0;
    e.unassigned = 0;
    e.improved = improved;
    opt.on_progress(e);
  };
  if (threads == 1) {
    Island& island = *islands[0];
    // The first iteration runs whatever the stop says: it educates the first
    // given plan (the construction), whose feasible start the descent keeps,
    // so that a run stopped at once (SIGTERM on a queued request) still answers.
    for (bool first = true; first || !stop.stop_requested(); first = false) {
      const bool improved = island.step();
      ++iteration;
      best = island.best() ? &*island.best() : nullptr;
      report(improved);
      if (stop.after_iteration(improved)) break;
    }
  } else {
    const long budget = stop.limits().max_iterations;
    std::vector<long> share(threads, -1);  // iterations each island may run (-1: no budget)
    if (budget >= 0)
      for (int t = 0; t < threads; ++t) share[t] = budget / threads + (t < budget % threads ? 1 : 0);
    if (budget >= 0) share[0] = std::max<long>(share[0], 1);  // as one thread: the first iteration always runs
    const long epoch = std::max<long>(1, opt.epoch);
    for (bool first = true; first || !stop.stop_requested(); first = false) {  // the first epoch's first step: as above
      std::vector<long> before(threads);
      std::vector<std::thread> workers;
      std::vector<std::exception_ptr> failures(threads);  // an error in an island ends the run, as with one
      for (int t = 0; t < threads; ++t) {
        before[t] = islands[t]->iterations();
        workers.emplace_back([&, t] {
          try {
            Island& island = *islands[t];
            for (long k = 0; k < epoch && (share[t] < 0 || island.iterations() < share[t]) &&
                             (island.iterations() == 0 || !stop.stop_requested());
                 ++k)
              island.step();
          } catch (...) {
            failures[t] = std::current_exception();
          }
        });
      }
      for (std::thread& w : workers) w.join();
      for (const std::exception_ptr& e : failures)
        if (e) std::rethrow_exception(e);
      // The best of all islands (the lowest wins ties) goes to every island that is worse.
      // Read from a copy: `best` points into an island, whose best the epoch may have overwritten.
      const double previous = best_objective;
      int leader = -1;
      for (int t = 0; t < threads; ++t)
        if (islands[t]->best() && (leader < 0 || islands[t]->best()->objective < islands[leader]->best()->objective))
          leader = t;
      bool improved = false;
      if (leader >= 0) {
        const Individual lead = *islands[leader]->best();
        for (int t = 0; t < threads; ++t)
          if (t != leader && (!islands[t]->best() || islands[t]->best()->objective > lead.objective))
            islands[t]->receive(lead);
        best = &*islands[leader]->best();
        improved = best->objective < previous - Objective::kCostEps;
        best_objective = best->objective;
      }
      long ran = 0;
      for (int t = 0; t < threads; ++t) ran += islands[t]->iterations() - before[t];
      iteration += ran;
      report(improved);
      bool done = ran == 0;
      for (long k = 0; k < ran; ++k) done |= stop.after_iteration(improved && k + 1 == ran);
      if (done) break;
    }
  }

  result.iterations = iteration;
  if (best) {
    Solution sol = to_solution(*best);
    sol.method = "hgs";
    sol.seed = opt.seed;
    sol.status = Status::Feasible;
    sol.stats["iterations"] = static_cast<double>(iteration);
    result.objective = evaluate(inst, sol, objective).objective;
    result.status = Status::Feasible;
    result.best = std::move(sol);
  }
  result.seconds = stop.elapsed_s();
  if (result.best) result.best->runtime_ms = result.seconds * 1000;
  return result;
}

}  // namespace nctd::search
