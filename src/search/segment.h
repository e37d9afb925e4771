#pragma once
// Route segments that merge in O(1) (ARCHITECTURE.md point 2, after PyVRP's
// DurationSegment / LoadSegment). A Segment summarises a run of consecutive
// users so that any insertion, removal or exchange is scored by merging
// before(i) + [new nodes] + after(j) without touching the route.
//
// Time semantics (SPEC §3): the vehicle leaves the facility in time, so a
// route's schedule starts at its first pickup. A segment covers the span from
// its first pickup to the end of its last task:
//   duration        minimal length of that span (tasks + inner travel + the
//                   least waiting the windows force);
//   earliest_start  earliest first pickup that needs no extra waiting;
//   latest_start    latest first pickup that makes no user late;
//   time_warp       PyVRP's time warp: 0 exactly when the windows can all be
//                   met (core's window_excess is then 0 too); otherwise a
//                   positive measure of lateness (not equal to window_excess).
// For a feasible route this gives, exactly as core's min_wait_schedule:
//   stay   = duration - inner travel   (tasks + minimal waiting)
//   return = earliest_start + duration + c(last, 0)   (earliest return)
// The rest is additive: seats of each kind, forbidden consecutive arcs
// (visiting restriction, Instance::arc_allowed), the minimum arrive_by on board,
// and incompatible pairs on board (pair-side bitsets, see PairIndex).
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"

namespace nctd {

// Bitset words per pair side: pairs 0..255 are tracked exactly. Instances
// with more incompatible pairs fold pair p onto bit p % 256, which can only
// report a conflict that is not there (never miss one): moves get rejected
// conservatively, and nctd::evaluate still judges every final plan.
inline constexpr int kPairWords = 4;
inline constexpr int kPairBits = 64 * kPairWords;

// Everything but the incompatible pairs: what scoring a move checks first
// (seats, time, visiting restriction), cheap to fold without the bitsets.
struct SegmentCore {
  int first = 0;  // first user (0: empty segment)
  int last = 0;   // last user
  int size = 0;   // number of users
  double travel = 0;  // sum of travel between consecutive users inside
  double duration = 0;
  double time_warp = 0;
  double earliest_start = 0;
  double latest_start = 0;
  double min_arrive_by = std::numeric_limits<double>::infinity();
  int wheelchair_seats = 0;  // seats taken by wheelchair users
  int normal_seats = 0;      // seats taken by walking users
  int forbidden_arcs = 0;    // consecutive pairs that break the visiting restriction

  bool empty() const { return size == 0; }
  bool operator==(const SegmentCore&) const = default;
};

// Pair p: bit p % kPairBits set in side_a where its first user rides, in
// side_b where its second does.
struct PairBits {
  std::array<uint64_t, kPairWords> side_a{}, side_b{};
  bool operator==(const PairBits&) const = default;
  void add(const PairBits& o) {
    for (int w = 0; w < kPairWords; ++w) {
      side_a[w] |= o.side_a[w];
      side_b[w] |= o.side_b[w];
    }
  }
  // Incompatible pairs with one user here and the other in o.
  int cross_conflicts(const PairBits& o) const;
  bool any_cross(const PairBits& o) const;
};

struct Segment : SegmentCore {
  int conflicts = 0;  // incompatible pairs riding together
  PairBits pairs;
  bool operator==(const Segment&) const = default;
};

// A route's figures derived from the segment of all its users.
struct RouteFigures {
  double travel = 0;       // facility legs included
  double stay = 0;         // tasks + minimal waiting
  double ot = 0;           // w_t * travel + w_s * stay; 0 for an empty route
  double return_time = 0;  // earliest return to the facility
  bool feasible = true;    // window, arrival, visiting, incompatibility (not capacity)
};

// Builds and merges segments for one instance.
class SegmentModel {
 public:
  // Route costs with the instance's own weights, or with the given objective.
  explicit SegmentModel(const Instance& inst);
  SegmentModel(const Instance& inst, const Objective& objective);

  const Instance& instance() const { return inst_; }
  const Objective& objective() const { return objective_; }
  const Segment& node(int user) const { return nodes_[user]; }

  // The segment of a followed by b (a's last user drives straight to b's first).
  Segment merge(const Segment& a, const Segment& b) const;
  // The same without the pairs: bit for bit the core of merge(a, b).
  SegmentCore merge_core(const SegmentCore& a, const SegmentCore& b) const;
  // acc becomes acc followed by b, where edge is the travel from acc's last
  // user to b's first and the arc between them is known to be allowed (hot
  // loops know both): bit for bit merge_core(acc, b) then, without reading
  // the instance's matrices.
  static void append(SegmentCore& acc, const SegmentCore& b, double edge);
  // Convenience: the segment of a sequence of users, merged left to right.
  Segment of(const int* users, size_t count) const;
  template <class Range>
  Segment of(const Range& users) const { return of(users.data(), users.size()); }

  RouteFigures figures(const Segment& s) const;
  // figures() of a segment known to hold no incompatible pair (feasible does
  // not look at pairs).
  RouteFigures figures_without_pairs(const SegmentCore& s) const;
  bool has_pairs() const { return has_pairs_; }  // the instance has incompatible pairs

  // A necessary condition, precomputed for every ordered pair: false when no
  // feasible route can have y right after x (the arc breaks the visiting
  // restriction, the two are incompatible, or the two alone are already late:
  // time warp only grows with what is merged around them). A cheap first
  // filter for moves; the merge decides the rest.
  bool may_follow(int x, int y) const {
    const size_t bit = static_cast<size_t>(x) * inst_.num_nodes() + y;
    return (follow_[bit / 64] >> (bit % 64)) & 1;
  }
  // Seats of the segment fit vehicle k.
  bool fits(const SegmentCore& s, int vehicle) const {
    return s.wheelchair_seats <= inst_.wheelchair_seats(vehicle) && s.normal_seats <= inst_.normal_seats(vehicle);
  }

 private:
  const Instance& inst_;
  Objective objective_;
  std::vector<Segment> nodes_;  // index 0 unused (the facility)
  bool has_pairs_ = false;
  std::vector<double> from_facility_, to_facility_;  // travel(0, u) and travel(u, 0), compact
  std::vector<uint64_t> follow_;  // may_follow bits, row x, column y
  std::vector<uint64_t> arcs_;    // Instance::arc_allowed as bits: 1/8 of the memory, mostly in cache
  bool arc_allowed(int x, int y) const {
    const size_t bit = static_cast<size_t>(x) * inst_.num_nodes() + y;
    return (arcs_[bit / 64] >> (bit % 64)) & 1;
  }
};

inline void SegmentModel::append(SegmentCore& acc, const SegmentCore& b, double edge) {
  if (b.empty()) return;
  if (acc.empty()) {
    acc = b;
    return;
  }
  // PyVRP's DurationSegment::merge, with service (task) inside the duration.
  // Every right-hand side reads acc's fields as they were before the merge.
  const double at_second = acc.duration - acc.time_warp + edge;
  const double diff_wait = std::max(b.earliest_start - at_second - acc.latest_start, 0.0);
  const double diff_warp = std::max(acc.earliest_start + at_second - b.latest_start, 0.0);
  const double earliest = std::max(b.earliest_start - at_second, acc.earliest_start) - diff_wait;
  const double latest = std::min(b.latest_start - at_second, acc.latest_start) + diff_warp;
  acc.last = b.last;
  acc.size += b.size;
  acc.travel = acc.travel + edge + b.travel;
  acc.duration = acc.duration + b.duration + edge + diff_wait;
  acc.time_warp = acc.time_warp + b.time_warp + diff_warp;
  acc.earliest_start = earliest;
  acc.latest_start = latest;
  acc.min_arrive_by = std::min(acc.min_arrive_by, b.min_arrive_by);
  acc.wheelchair_seats += b.wheelchair_seats;
  acc.normal_seats += b.normal_seats;
  acc.forbidden_arcs += b.forbidden_arcs;
}

}  // namespace nctd
