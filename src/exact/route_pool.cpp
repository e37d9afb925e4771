#include "exact/route_pool.h"

#include <algorithm>
#include <unordered_map>

#include "core/errors.h"
#include "core/pairs.h"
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

// Depth-first over the sequences (for_each_sequence).
class SequenceTree {
 public:
  SequenceTree(const Instance& inst, const Objective& objective, SequenceVisitor& visitor, StopToken& stop,
               long& sequences)
      : inst_(inst), objective_(objective), visitor_(visitor), stop_(stop), sequences_(sequences) {
    for (int v = 0; v < inst.num_vehicles(); ++v) capacities_.push_back(capacity_of(inst, v));
    pair_mask_ = partner_masks<UserMask>(inst, user_bit);
  }

  bool run(int first_user) {
    const int n = inst_.num_users();
    for (int k = 0; k < n && !stopped_; ++k) {
      const int u = 1 + (first_user - 1 + k) % n;
      order_.assign(1, u);
      const RouteSegment seg = segment_of(inst_, u);
      if (fits_some_vehicle(seg.seats)) extend(seg, user_bit(u));
    }
    return !stopped_;
  }

 private:
  bool fits_some_vehicle(const SeatCount& need) const {
    for (const SeatCount& c : capacities_)
      if (seats_fit(need, c)) return true;
    return false;
  }

  // order_ holds the sequence whose segment is seg; it keeps the windows, arcs, pairs and seats.
  void extend(const RouteSegment& seg, UserMask users) {
    if ((++sequences_ & 1023) == 0 && stop_.stop_requested()) stopped_ = true;
    if (stopped_) return;
    const Visit visit = visitor_.visit(order_, users, seg, route_figures(inst_, objective_, seg));
    if (visit == Visit::Stop) stopped_ = true;
    if (visit != Visit::Extend) return;
    const int last = order_.back();
    for (int v = 1; v <= inst_.num_users(); ++v) {
      if ((users & user_bit(v)) || (pair_mask_[v] & users) || !inst_.arc_allowed(last, v)) continue;
      RouteSegment next = seg;
      append_user(inst_, next, v);
      if (next.time_warp > kTimeEps || !fits_some_vehicle(next.seats)) continue;
      order_.push_back(v);
      extend(next, users | user_bit(v));
      order_.pop_back();
      if (stopped_) return;
    }
  }

  const Instance& inst_;
  const Objective& objective_;
  SequenceVisitor& visitor_;
  StopToken& stop_;
  long& sequences_;
  std::vector<SeatCount> capacities_;
  std::vector<UserMask> pair_mask_;
  std::vector<int> order_;
  bool stopped_ = false;
};

// Every route within the cap, the least-OT order of each user set.
class Enumerator : public SequenceVisitor {
 public:
  Enumerator(const EnumerationLimits& limits, RoutePool& pool) : limits_(limits), pool_(pool) {}

  Visit visit(const std::vector<int>& order, UserMask users, const RouteSegment& seg, const RouteFigures& f) override {
    const bool arrives = f.timing_feasible;  // windows hold; arrival (and visiting, always held here)
    if (arrives && f.ot <= limits_.ot_cap && !record(order, users, f.ot, seg.seats)) return Visit::Stop;
    // With the triangle inequality neither a late return nor the OT can get better by appending users.
    if (pool_.triangle && (!arrives || f.ot > limits_.ot_cap)) return Visit::Prune;
    return Visit::Extend;
  }

 private:
  // false: the pool is full.
  bool record(const std::vector<int>& order, UserMask users, double ot, const SeatCount& seats) {
    const auto [it, inserted] = index_.try_emplace(users, pool_.routes.size());
    if (inserted) {
      if (pool_.routes.size() >= limits_.max_routes) {
        index_.erase(it);
        return false;
      }
      pool_.routes.push_back({users, order, ot, seats});
      return true;
    }
    PoolRoute& r = pool_.routes[it->second];
    if (ot < r.ot) {
      r.ot = ot;
      r.order = order;
    }
    return true;
  }

  const EnumerationLimits& limits_;
  RoutePool& pool_;
  std::unordered_map<UserMask, size_t> index_;
};

}  // namespace

bool for_each_sequence(const Instance& inst, const Objective& objective, SequenceVisitor& visitor, StopToken& stop,
                       long& sequences, int first_user) {
  if (inst.num_users() == 0) return true;
  SequenceTree tree(inst, objective, visitor, stop, sequences);
  return tree.run(first_user);
}

RoutePool enumerate_routes(const Instance& inst, const Objective& objective, const EnumerationLimits& limits,
                           StopToken& stop) {
  if (inst.num_users() > kMaxUsers)
    throw InputError("users", "the exact method enumerates routes as 64-bit user sets: at most " +
                                  std::to_string(kMaxUsers) + " users, this day has " +
                                  std::to_string(inst.num_users()));
  RoutePool pool;
  pool.triangle = triangle_inequality_holds(inst);
  Enumerator e(limits, pool);
  pool.complete = for_each_sequence(inst, objective, e, stop, pool.sequences);
  return pool;
}

void apply_cap(RoutePool& pool, double cap) {
  pool.routes.erase(
      std::remove_if(pool.routes.begin(), pool.routes.end(), [cap](const PoolRoute& r) { return r.ot > cap; }),
      pool.routes.end());
}

}  // namespace nctd::exact
