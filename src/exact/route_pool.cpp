#include "exact/route_pool.h"

#include <algorithm>
#include <unordered_map>

#include "core/errors.h"
#include "core/route_segment.h"
#include "core/tolerance.h"

namespace nctd::exact {

bool triangle_inequality_holds(const Instance& inst) {
  const int n = inst.num_users();
  for (int u = 1; u <= n; ++u)
    for (int v = 1; v <= n; ++v)
      if (u != v && inst.travel(u, v) + inst.travel(v, 0) < inst.travel(u, 0) - kTimeEps) return false;
  return true;
}

namespace {

class Enumerator {
 public:
  Enumerator(const Instance& inst, const Objective& objective, const EnumerationLimits& limits, StopToken& stop,
             RoutePool& pool)
      : inst_(inst), objective_(objective), limits_(limits), stop_(stop), pool_(pool) {
    for (int v = 0; v < inst.num_vehicles(); ++v) capacities_.push_back(capacity_of(inst, v));
    pair_mask_.assign(inst.num_users() + 1, 0);
    for (int u = 1; u <= inst.num_users(); ++u)
      for (int other : inst.incompatible_with(u)) pair_mask_[u] |= bit(other);
  }

  void run() {
    for (int u = 1; u <= inst_.num_users() && !stopped_; ++u) {
      order_.assign(1, u);
      extend(segment_of(inst_, u), bit(u));
    }
  }

 private:
  static UserMask bit(int user) { return UserMask{1} << (user - 1); }

  bool fits_some_vehicle(const SeatCount& need) const {
    for (const SeatCount& c : capacities_)
      if (seats_fit(need, c)) return true;
    return false;
  }

  // order_ holds the sequence whose segment is seg; it keeps the windows, arcs, pairs and seats.
  void extend(const RouteSegment& seg, UserMask users) {
    if ((++pool_.sequences & 1023) == 0 && stop_.stop_requested()) stopped_ = true;
    if (stopped_) return;
    const RouteFigures f = route_figures(inst_, objective_, seg);
    const bool arrives = f.timing_feasible;  // windows hold; arrival (and visiting, always held here)
    if (arrives && f.ot <= limits_.ot_cap) record(users, f.ot, seg.seats);
    // With the triangle inequality neither a late return nor the OT can get better by appending users.
    if (pool_.triangle && (!arrives || f.ot > limits_.ot_cap)) return;
    const int last = order_.back();
    for (int v = 1; v <= inst_.num_users(); ++v) {
      if ((users & bit(v)) || (pair_mask_[v] & users) || !inst_.arc_allowed(last, v)) continue;
      RouteSegment next = seg;
      append_user(inst_, next, v);
      if (next.time_warp > kTimeEps || !fits_some_vehicle(next.seats)) continue;
      order_.push_back(v);
      extend(next, users | bit(v));
      order_.pop_back();
      if (stopped_) return;
    }
  }

  void record(UserMask users, double ot, const SeatCount& seats) {
    const auto [it, inserted] = index_.try_emplace(users, pool_.routes.size());
    if (inserted) {
      if (pool_.routes.size() >= limits_.max_routes) {
        index_.erase(it);
        stopped_ = true;
        return;
      }
      pool_.routes.push_back({users, order_, ot, seats});
      return;
    }
    PoolRoute& r = pool_.routes[it->second];
    if (ot < r.ot) {
      r.ot = ot;
      r.order = order_;
    }
  }

  const Instance& inst_;
  const Objective& objective_;
  const EnumerationLimits& limits_;
  StopToken& stop_;
  RoutePool& pool_;
  std::vector<SeatCount> capacities_;
  std::vector<UserMask> pair_mask_;
  std::vector<int> order_;
  std::unordered_map<UserMask, size_t> index_;
  bool stopped_ = false;

 public:
  bool stopped() const { return stopped_; }
};

}  // namespace

RoutePool enumerate_routes(const Instance& inst, const Objective& objective, const EnumerationLimits& limits,
                           StopToken& stop) {
  if (inst.num_users() > kMaxUsers)
    throw InputError("users", "the exact method enumerates routes as 64-bit user sets: at most " +
                                  std::to_string(kMaxUsers) + " users, this day has " +
                                  std::to_string(inst.num_users()));
  RoutePool pool;
  pool.triangle = triangle_inequality_holds(inst);
  Enumerator e(inst, objective, limits, stop, pool);
  e.run();
  pool.complete = !e.stopped();
  return pool;
}

void apply_cap(RoutePool& pool, double cap) {
  pool.routes.erase(
      std::remove_if(pool.routes.begin(), pool.routes.end(), [cap](const PoolRoute& r) { return r.ot > cap; }),
      pool.routes.end());
}

}  // namespace nctd::exact
