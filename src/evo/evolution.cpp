#include "evo/evolution.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/rng.h"

namespace nctd::evo {

std::vector<std::vector<int>> non_dominated_fronts(const std::vector<Fitness>& f, StopToken* stop) {
  const int n = static_cast<int>(f.size());
  std::vector<std::vector<int>> dominated(n);  // whom i dominates
  std::vector<int> count(n, 0);                // how many dominate i
  std::vector<std::vector<int>> fronts(1);
  for (int i = 0; i < n; ++i) {
    // O(n^2): a population of 10,000 sorts 20,000 members, about 0.2 s, so the stop is polled per row.
    if (stop && stop->stop_requested()) return {};
    for (int j = i + 1; j < n; ++j) {
      if (constrained_dominates(f[i], f[j])) {
        dominated[i].push_back(j);
        ++count[j];
      } else if (constrained_dominates(f[j], f[i])) {
        dominated[j].push_back(i);
        ++count[i];
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (count[i] == 0) fronts[0].push_back(i);
  while (!fronts.back().empty()) {
    std::vector<int> next;
    for (int i : fronts.back())
      for (int j : dominated[i])
        if (--count[j] == 0) next.push_back(j);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(next));
  }
  fronts.pop_back();
  return fronts;
}

std::vector<double> crowding_distance(const std::vector<Fitness>& f, const std::vector<int>& front) {
  const size_t m = front.size();
  std::vector<double> d(m, 0);
  if (m <= 2) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    return d;
  }
  for (int objective = 0; objective < 2; ++objective) {
    auto value = [&](size_t k) { return objective == 0 ? f[front[k]].mean_ot : f[front[k]].max_ot; };
    std::vector<size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return value(a) < value(b); });
    const double span = value(order.back()) - value(order.front());
    d[order.front()] = d[order.back()] = std::numeric_limits<double>::infinity();
    if (span <= 0) continue;
    for (size_t k = 1; k + 1 < m; ++k) d[order[k]] += (value(order[k + 1]) - value(order[k - 1])) / span;
  }
  return d;
}

namespace {

Genome offspring(const Genome& a, const Genome& b, Rng& rng) {
  Genome child = rng.bernoulli(0.9) ? order_crossover(a, b, rng) : a;
  mutate(child, rng);
  return child;
}

void report(const EvolutionOptions& o, StopToken& stop, const std::vector<Member>& pop, long generations) {
  if (!o.on_progress) return;
  const std::optional<Member> best = best_feasible(pop);
  ProgressEvent e;
  e.seconds = stop.elapsed_s();
  e.iteration = generations;  // as the summary line counts them
  if (best) e.objective = best->fitness.objective;
  o.on_progress(e);
}

// Stops early (fewer members) when the token trips: the set-up of a large population took minutes and
// ignored SIGTERM (issue 31).
std::vector<Member> initial_population(const Instance& inst, const EvolutionOptions& o, Rng& rng, StopToken& stop) {
  std::vector<Member> pop;
  pop.reserve(static_cast<size_t>(o.population));
  for (int i = 0; i < o.population && !stop.stop_requested(); ++i) {
    Genome g = random_genome(inst, rng);
    pop.push_back({g, score(inst, g, o.objective)});
  }
  return pop;
}

}  // namespace

EvolutionResult run_nsga2(const Instance& inst, const EvolutionOptions& o, StopToken& stop) {
  Rng rng(o.seed);
  EvolutionResult r;
  std::vector<Member> pop = initial_population(inst, o, rng, stop);
  r.evaluations = static_cast<long>(pop.size());
  const size_t size = pop.size();
  // A stop within a generation drops that generation (its sort or its children), keeping the last whole one.
  for (long gen = 0; gen < o.generations && !stop.stop_requested(); ++gen) {
    // Rank and crowding of the current population, for the tournaments.
    std::vector<Fitness> f;
    for (const Member& m : pop) f.push_back(m.fitness);
    std::vector<int> rank(size);
    std::vector<double> crowd(size);
    const auto fronts = non_dominated_fronts(f, &stop);
    if (fronts.empty()) break;  // stopped
    for (size_t k = 0; k < fronts.size(); ++k) {
      const std::vector<double> d = crowding_distance(f, fronts[k]);
      for (size_t i = 0; i < fronts[k].size(); ++i) {
        rank[fronts[k][i]] = static_cast<int>(k);
        crowd[fronts[k][i]] = d[i];
      }
    }
    auto tournament = [&]() -> const Genome& {
      const size_t a = rng.below(size), b = rng.below(size);
      if (rank[a] != rank[b]) return pop[rank[a] < rank[b] ? a : b].genome;
      return pop[crowd[a] >= crowd[b] ? a : b].genome;
    };
    std::vector<Member> all = pop;
    for (size_t c = 0; c < size && !stop.stop_requested(); ++c) {
      const Genome& a = tournament();
      const Genome& b = tournament();
      Genome child = offspring(a, b, rng);
      Fitness cf = score(inst, child, o.objective);
      all.push_back({std::move(child), cf});
    }
    r.evaluations += static_cast<long>(all.size() - size);
    if (all.size() < 2 * size) break;  // stopped
    // (mu + lambda) survival: whole fronts, then the last by crowding.
    std::vector<Fitness> fa;
    for (const Member& m : all) fa.push_back(m.fitness);
    const auto all_fronts = non_dominated_fronts(fa, &stop);
    if (all_fronts.empty()) break;  // stopped
    std::vector<Member> next;
    for (const std::vector<int>& front : all_fronts) {
      if (next.size() + front.size() <= size) {
        for (int i : front) next.push_back(all[i]);
        continue;
      }
      const std::vector<double> d = crowding_distance(fa, front);
      std::vector<size_t> order(front.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return d[x] > d[y]; });
      for (size_t k = 0; next.size() < size; ++k) next.push_back(all[front[order[k]]]);
      break;
    }
    pop = std::move(next);
    ++r.generations;
    report(o, stop, pop, r.generations);
    if (stop.after_iteration(false)) break;
  }
  r.population = std::move(pop);
  return r;
}

EvolutionResult run_moead(const Instance& inst, const EvolutionOptions& o, StopToken& stop) {
  Rng rng(o.seed);
  EvolutionResult r;
  const int p = o.population;
  std::vector<std::vector<double>> lambda(p);
  for (int i = 0; i < p; ++i) {
    const double w = p == 1 ? 0.5 : static_cast<double>(i) / (p - 1);
    lambda[i] = {w, 1 - w};
  }
  const int t = std::clamp(o.neighbours, 1, p);
  std::vector<std::vector<int>> neighbourhood(p);
  for (int i = 0; i < p && !stop.stop_requested(); ++i) {
    // The weights lie on a line in index order, so the t nearest of weight i are among the indices within t
    // of it (the t-th nearest is at most t - 1 away, any index outside at least t + 1): sorting that window
    // as the whole population was sorted gives the same neighbours in the same order, in O(P t) rather than
    // O(P^2 log P) (population 20,000 took 32 s here, issue 31).
    const int lo = std::max(0, i - t), hi = std::min(p - 1, i + t);
    std::vector<int> idx(hi - lo + 1);
    std::iota(idx.begin(), idx.end(), lo);
    auto dist = [&](int j) { return std::hypot(lambda[i][0] - lambda[j][0], lambda[i][1] - lambda[j][1]); };
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return dist(a) < dist(b); });
    neighbourhood[i].assign(idx.begin(), idx.begin() + t);
  }
  std::vector<Member> pop = initial_population(inst, o, rng, stop);
  r.evaluations = static_cast<long>(pop.size());
  if (static_cast<int>(pop.size()) < p) {  // stopped during the set-up: the members scored so far
    r.population = std::move(pop);
    return r;
  }
  std::vector<double> ideal{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  auto update_ideal = [&](const Fitness& f) {
    // From feasible plans only: a violator leaves users out, and its low OT would pull the ideal point below
    // every plan that serves them all (Tchebycheff values only ever compare feasible plans, Deb's rule).
    if (!f.feasible()) return;
    ideal[0] = std::min(ideal[0], f.mean_ot);
    ideal[1] = std::min(ideal[1], f.max_ot);
  };
  for (const Member& m : pop) update_ideal(m.fitness);
  while (r.evaluations < o.evaluations && !stop.stop_requested()) {
    for (int i = 0; i < p && r.evaluations < o.evaluations && !stop.stop_requested(); ++i) {
      const std::vector<int>& b = neighbourhood[i];
      const Genome& x = pop[b[rng.below(b.size())]].genome;
      const Genome& y = pop[b[rng.below(b.size())]].genome;
      Genome child = offspring(x, y, rng);
      const Fitness cf = score(inst, child, o.objective);
      ++r.evaluations;
      update_ideal(cf);
      for (int j : b)
        if (deb_better(cf, tchebycheff(cf, lambda[j], ideal), pop[j].fitness,
                       tchebycheff(pop[j].fitness, lambda[j], ideal)))
          pop[j] = {child, cf};
    }
    ++r.generations;
    report(o, stop, pop, r.generations);
    if (stop.after_iteration(false)) break;
  }
  r.population = std::move(pop);
  return r;
}

std::optional<Member> best_feasible(const std::vector<Member>& pop) {
  std::optional<Member> best;
  for (const Member& m : pop)
    if (m.fitness.feasible() && (!best || m.fitness.objective < best->fitness.objective)) best = m;
  return best;
}

std::vector<Member> feasible_front(const std::vector<Member>& pop) {
  // Sorted by (MeanOT, MaxOT), a member is on the front exactly when its MaxOT is below every earlier one's;
  // O(n log n) (the pairwise test was quadratic in population x runs). The stable sort keeps the first of
  // equal points, as before.
  std::vector<const Member*> feasible;
  for (const Member& m : pop)
    if (m.fitness.feasible()) feasible.push_back(&m);
  std::stable_sort(feasible.begin(), feasible.end(), [](const Member* a, const Member* b) {
    return a->fitness.mean_ot != b->fitness.mean_ot ? a->fitness.mean_ot < b->fitness.mean_ot
                                                    : a->fitness.max_ot < b->fitness.max_ot;
  });
  std::vector<Member> front;
  double lowest_max = std::numeric_limits<double>::infinity();
  for (const Member* m : feasible) {
    if (!(m->fitness.max_ot < lowest_max)) continue;  // dominated by (or equal to) an earlier point
    lowest_max = m->fitness.max_ot;
    front.push_back(*m);
  }
  return front;
}

}  // namespace nctd::evo
