#pragma once
// Route segments that merge in O(1) (docs/ARCHITECTURE.md point 2, after PyVRP's
// DurationSegment / LoadSegment). A Segment summarises a run of consecutive
// users so that any insertion, removal or exchange is scored by merging
// before(i) + [new nodes] + after(j) without touching the route.
//
// The timed part is core's RouteSegment (core/route_segment.h: the fields,
// their meaning, the merge RouteSegment::append and the figures
// route_timing/route_figures), the project's one segment kernel, shared with
// the evaluator and insertion. The search adds what it needs on top: the
// incompatible pairs on board as pair-side bitsets (PairBits below), a
// precomputed may-follow filter, and compact copies of the facility legs and
// of the arc rule, which its hot loops read instead of the instance's
// matrices.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/route_rules.h"
#include "core/route_segment.h"
#include "search/trip_slots.h"

namespace nctd::search {

// Bitset words per pair side: pairs 0..255 are tracked exactly. Instances
// with more incompatible pairs fold pair p onto bit p % 256, which can only
// report a conflict that is not there (never miss one): moves get rejected
// conservatively, and nctd::evaluate still judges every final plan.
inline constexpr int kPairWords = 4;
inline constexpr int kPairBits = 64 * kPairWords;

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

struct Segment : RouteSegment {
  int conflicts = 0;  // incompatible pairs riding together
  PairBits pairs;
  bool operator==(const Segment&) const = default;
};

// Builds and merges segments for one instance.
class SegmentModel {
 public:
  // Route costs with the instance's own weights, or with the given objective.
  explicit SegmentModel(const Instance& inst);
  SegmentModel(const Instance& inst, const Objective& objective);
  // inst: a day of trip slots (trip_slots_day); its vehicles are the slots of `trips`.
  SegmentModel(const Instance& inst, const Objective& objective, TripLayout trips);

  const Instance& instance() const { return inst_; }
  const Objective& objective() const { return objective_; }
  const Segment& node(int user) const { return nodes_[user]; }

  // The segment of a followed by b (a's last user drives straight to b's first).
  Segment merge(const Segment& a, const Segment& b) const;
  // a = merge(a, b) in place (no copy of a: the fold of hot loops).
  void append(Segment& a, const Segment& b) const {
    if (b.empty()) return;
    if (a.empty()) {
      a = b;
      return;
    }
    if (has_pairs_) {
      a.conflicts += b.conflicts + a.pairs.cross_conflicts(b.pairs);
      a.pairs.add(b.pairs);
    }
    a.RouteSegment::append(b, inst_.travel(a.last, b.first), arc_allowed(a.last, b.first));
  }
  // The same without the pairs: bit for bit the RouteSegment of merge(a, b).
  // Hot loops that know the travel time and that the arc is allowed call
  // acc.append(b, edge, true) directly, which gives the same bits.
  RouteSegment merge_core(const RouteSegment& a, const RouteSegment& b) const;
  // Convenience: the segment of a sequence of users, merged left to right.
  Segment of(const int* users, size_t count) const;
  template <class Range>
  Segment of(const Range& users) const {
    return of(users.data(), users.size());
  }

  // core's route_timing, with the compact facility legs (timing_feasible:
  // window, arrival, visiting, and the shift of `vehicle` when given; pairs
  // and seats are checked apart; ot unset).
  RouteFigures timing(const RouteSegment& s, int vehicle = -1) const {
    return route_timing(s, from_facility_[s.first], to_facility_[s.last], beta_, inst_.shift(vehicle));
  }
  // The same within given bounds (a trip slot's, search_state.h).
  RouteFigures timing(const RouteSegment& s, const VehicleShift& bounds) const {
    return route_timing(s, from_facility_[s.first], to_facility_[s.last], beta_, bounds);
  }
  // Whether routes have time bounds beyond their windows: vehicle shifts, or trip slots.
  bool has_shifts() const { return inst_.has_shifts() || trips_.trips > 1; }
  // The trip slots' layout (trips == 1: one trip per vehicle, each slot a vehicle).
  const TripLayout& trips() const { return trips_; }
  bool has_trips() const { return trips_.trips > 1; }
  double beta() const { return beta_; }
  // The OT of a route that keeps its timing rules: from its timing figures,
  // bit for bit core's route_figures; with a deviation weight (SPEC §8) the
  // route's users are needed too (core's route_cost).
  bool prices_deviation() const { return objective_.prices_deviation(); }
  double cost(const RouteFigures& timing, std::span<const int> users, int vehicle = -1) const {
    return objective_.prices_deviation() ? route_cost(inst_, objective_, users, timing, inst_.shift(vehicle))
                                         : objective_.route_cost(timing.travel, timing.stay, 0);
  }
  // core's route_figures (an objective that prices deviation is refused:
  // InternalError; the overload below takes the users too).
  RouteFigures figures(const RouteSegment& s) const {
    return route_figures(objective_, s, from_facility_[s.first], to_facility_[s.last], beta_);
  }
  // Timing figures and cost of a route given by its segment and users.
  RouteFigures figures(const RouteSegment& s, std::span<const int> users, int vehicle = -1) const {
    RouteFigures f = timing(s, vehicle);
    if (!s.empty()) f.ot = cost(f, users, vehicle);
    return f;
  }
  // Feasible apart from seats: timing (within the vehicle's shift when given) and no incompatible pair on board.
  bool feasible(const Segment& s, int vehicle = -1) const {
    return s.conflicts == 0 && timing(s, vehicle).timing_feasible;
  }
  bool has_pairs() const { return has_pairs_; }              // the instance has incompatible pairs
  double leg_out(int u) const { return from_facility_[u]; }  // travel(0, u)
  double leg_back(int u) const { return to_facility_[u]; }   // travel(u, 0)

  // A necessary condition, precomputed for every ordered pair: false when no
  // feasible route can have y right after x (the arc breaks the visiting
  // restriction, the two are incompatible, or the two alone are already late:
  // time warp only grows with what is merged around them). A cheap first
  // filter for moves; the merge decides the rest.
  bool may_follow(int x, int y) const {
    const size_t bit = static_cast<size_t>(x) * inst_.num_nodes() + y;
    return (follow_[bit / 64] >> (bit % 64)) & 1;
  }
  // Seats of the segment fit vehicle k (core's seat rule).
  bool fits(const RouteSegment& s, int vehicle) const { return seats_fit(inst_, s.seats, vehicle); }

 private:
  const Instance& inst_;
  Objective objective_;
  std::vector<Segment> nodes_;  // index 0 unused (the facility)
  bool has_pairs_ = false;
  double beta_ = 0;
  std::vector<double> from_facility_, to_facility_;  // travel(0, u) and travel(u, 0), compact
  std::vector<uint64_t> follow_;                     // may_follow bits, row x, column y
  TripLayout trips_;
  std::vector<uint64_t> arcs_;  // Instance::arc_allowed as bits: 1/8 of the memory, mostly in cache
  bool arc_allowed(int x, int y) const {
    const size_t bit = static_cast<size_t>(x) * inst_.num_nodes() + y;
    return (arcs_[bit / 64] >> (bit % 64)) & 1;
  }
};

}  // namespace nctd::search
