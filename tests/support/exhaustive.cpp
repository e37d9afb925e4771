#include "support/exhaustive.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/evaluator.h"
#include "core/tolerance.h"

namespace nctd::testing {

namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

// Best order of each user subset on each vehicle: with routes fixed to
// vehicles the objective (w_mean*mean + w_max*max of OT) grows with every
// OT_k, so each route is best on its own at its cheapest feasible order.
struct BestOrders {
  int n, k;
  std::vector<double> ot;               // [mask * k + v], kNone if no feasible order
  std::vector<std::vector<int>> order;  // same index

  BestOrders(const Instance& inst) : n(inst.num_users()), k(inst.num_vehicles()) {
    const size_t masks = size_t{1} << n;
    ot.assign(masks * k, kNone);
    order.resize(masks * k);
    for (size_t mask = 1; mask < masks; ++mask) {
      std::vector<int> users;
      for (int u = 1; u <= n; ++u)
        if (mask >> (u - 1) & 1) users.push_back(u);
      do {  // all orders, lexicographic from sorted: deterministic ties
        for (int v = 0; v < k; ++v) {
          if (!route_feasible(inst, v, users)) continue;
          Solution alone;  // scored by the evaluator, so drop-off days are scored as such
          alone.routes = {Route(v, users)};
          const double cost = evaluate(inst, alone).routes[0].ot;
          if (cost < ot[mask * k + v] - kTimeEps) {
            ot[mask * k + v] = cost;
            order[mask * k + v] = users;
          }
        }
      } while (std::next_permutation(users.begin(), users.end()));
    }
  }
};

}  // namespace

ExhaustiveResult solve_exhaustive(const Instance& inst, bool use_all_vehicles) {
  const int n = inst.num_users(), K = inst.num_vehicles();
  if (n > 6) throw std::invalid_argument("solve_exhaustive handles at most 6 users");
  const BestOrders best(inst);
  ExhaustiveResult res;
  res.objective = kNone;

  // Set partitions by restricted growth strings: block[u] <= 1 + max earlier block.
  std::vector<int> block(n + 1, 0);
  std::vector<int> vehicle_of_block;
  std::vector<bool> vehicle_taken(K, false);

  auto score_assignment = [&](int blocks) {
    Solution sol;
    for (int b = 0; b < blocks; ++b) {
      size_t mask = 0;
      for (int u = 1; u <= n; ++u)
        if (block[u] == b) mask |= size_t{1} << (u - 1);
      const size_t idx = mask * K + vehicle_of_block[b];
      if (best.ot[idx] == kNone) return;  // this route cannot be driven by that vehicle
      sol.routes.push_back({vehicle_of_block[b], best.order[idx]});
    }
    ++res.plans_scored;
    const Evaluation ev = evaluate(inst, sol);
    if (!ev.feasible) throw std::logic_error("exhaustive: a plan of feasible routes is infeasible");
    if (ev.objective < res.objective - kTimeEps) {
      res.objective = ev.objective;
      res.best = std::move(sol);
    }
  };
  // Injective maps blocks -> vehicles.
  std::function<void(int, int)> assign = [&](int b, int blocks) {
    if (b == blocks) return score_assignment(blocks);
    for (int v = 0; v < K; ++v) {
      if (vehicle_taken[v]) continue;
      vehicle_taken[v] = true;
      vehicle_of_block[b] = v;
      assign(b + 1, blocks);
      vehicle_taken[v] = false;
    }
  };
  std::function<void(int, int)> partition = [&](int u, int blocks) {
    if (u > n) {
      if (blocks > K || (use_all_vehicles && blocks != K)) return;
      vehicle_of_block.assign(blocks, -1);
      assign(0, blocks);
      return;
    }
    for (int b = 0; b <= blocks && b < K; ++b) {
      block[u] = b;
      partition(u + 1, std::max(blocks, b + 1));
    }
  };
  partition(1, 0);
  if (!res.best) res.objective = 0;
  return res;
}

ExhaustiveResult solve_exhaustive_trips(const Instance& inst) {
  const int n = inst.num_users(), K = inst.num_vehicles(), T = inst.max_trips();
  if (n > 5) throw std::invalid_argument("solve_exhaustive_trips handles at most 5 users");
  ExhaustiveResult res;
  res.objective = kNone;
  std::vector<int> block(n + 1, 0);
  std::vector<std::vector<int>> blocks;
  std::vector<int> vehicle_of_block, trips_of_vehicle(K, 0);

  // Every order of every block (feasible alone on its vehicle), then every order of each vehicle's trips.
  auto score_orders = [&]() {
    const size_t count = blocks.size();
    std::vector<std::vector<std::vector<int>>> orders(count);
    for (size_t b = 0; b < count; ++b) {
      std::vector<int> users = blocks[b];
      do
        if (route_feasible(inst, vehicle_of_block[b], users)) orders[b].push_back(users);
      while (std::next_permutation(users.begin(), users.end()));
      if (orders[b].empty()) return;
    }
    std::vector<size_t> pick(count, 0);
    std::function<void(size_t)> choose = [&](size_t b) {
      if (b < count) {
        for (pick[b] = 0; pick[b] < orders[b].size(); ++pick[b]) choose(b + 1);
        return;
      }
      // Each vehicle's blocks in every trip order: permutations of the block indices, grouped by vehicle.
      std::vector<int> idx(count);
      for (size_t i = 0; i < count; ++i) idx[i] = static_cast<int>(i);
      std::sort(idx.begin(), idx.end(), [&](int x, int y) {
        return vehicle_of_block[x] != vehicle_of_block[y] ? vehicle_of_block[x] < vehicle_of_block[y] : x < y;
      });
      std::function<void(size_t)> permute_trips = [&](size_t from) {
        if (from == count) {
          Solution sol;
          for (int b : idx) sol.routes.push_back({vehicle_of_block[b], orders[b][pick[b]]});
          ++res.plans_scored;
          const Evaluation ev = evaluate(inst, sol);
          if (ev.feasible && ev.objective < res.objective - kTimeEps) {
            res.objective = ev.objective;
            res.best = std::move(sol);
          }
          return;
        }
        size_t to = from;  // [from, to): one vehicle's blocks
        while (to < count && vehicle_of_block[idx[to]] == vehicle_of_block[idx[from]]) ++to;
        std::sort(idx.begin() + from, idx.begin() + to);
        do permute_trips(to);
        while (std::next_permutation(idx.begin() + from, idx.begin() + to));
      };
      permute_trips(0);
    };
    choose(0);
  };
  std::function<void(size_t)> assign = [&](size_t b) {
    if (b == blocks.size()) return score_orders();
    for (int v = 0; v < K; ++v) {
      if (trips_of_vehicle[v] == T) continue;
      ++trips_of_vehicle[v];
      vehicle_of_block[b] = v;
      assign(b + 1);
      --trips_of_vehicle[v];
    }
  };
  std::function<void(int, int)> partition = [&](int u, int count) {
    if (u > n) {
      if (count > K * T) return;
      blocks.assign(count, {});
      for (int w = 1; w <= n; ++w) blocks[block[w]].push_back(w);
      vehicle_of_block.assign(count, -1);
      assign(0);
      return;
    }
    for (int b = 0; b <= count && b < K * T; ++b) {
      block[u] = b;
      partition(u + 1, std::max(count, b + 1));
    }
  };
  partition(1, 0);
  if (!res.best) res.objective = 0;
  return res;
}

}  // namespace nctd::testing
