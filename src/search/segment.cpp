#include "search/segment.h"

#include <bit>

#include "core/errors.h"
#include "core/pairs.h"
#include "core/tolerance.h"

namespace nctd::search {

int PairBits::cross_conflicts(const PairBits& o) const {
  int n = 0;
  for (int w = 0; w < kPairWords; ++w)  // mostly zero words: skip the popcount
    if (const uint64_t x = (side_a[w] & o.side_b[w]) | (side_b[w] & o.side_a[w])) n += std::popcount(x);
  return n;
}

bool PairBits::any_cross(const PairBits& o) const {
  uint64_t x = 0;
  for (int w = 0; w < kPairWords; ++w) x |= (side_a[w] & o.side_b[w]) | (side_b[w] & o.side_a[w]);
  return x != 0;
}

SegmentModel::SegmentModel(const Instance& inst) : SegmentModel(inst, Objective::of(inst)) {}

SegmentModel::SegmentModel(const Instance& inst, const Objective& objective, TripLayout trips)
    : SegmentModel(inst, objective) {
  if (trips.trips > 1 && static_cast<int>(trips.shifts.size()) * trips.trips != inst.num_vehicles())
    throw InternalError("SegmentModel: " + std::to_string(inst.num_vehicles()) + " slots for " +
                        std::to_string(trips.shifts.size()) + " vehicles of " + std::to_string(trips.trips) + " trips");
  trips_ = std::move(trips);
}

SegmentModel::SegmentModel(const Instance& inst, const Objective& objective)
    : inst_(inst), objective_(objective), nodes_(inst.num_nodes()) {
  inst.require_pickup_form("the search's segment model");
  for (int u = 1; u <= inst.num_users(); ++u) static_cast<RouteSegment&>(nodes_[u]) = segment_of(inst, u);
  beta_ = inst.params().beta;
  // Number each incompatible pair {i < j} once; i sets side_a, j sets side_b.
  int pair = 0;
  for (const auto& [i, j] : numbered_pairs(inst)) {
    const int bit = pair++ % kPairBits;
    nodes_[i].pairs.side_a[bit / 64] |= uint64_t{1} << (bit % 64);
    nodes_[j].pairs.side_b[bit / 64] |= uint64_t{1} << (bit % 64);
  }
  has_pairs_ = pair > 0;
  // The margin keeps the filter a necessary condition whatever the rounding
  // of longer merges (their errors are some 1e-12 minutes).
  constexpr double kMargin = 1e-7;
  const size_t nodes = inst.num_nodes();
  from_facility_.resize(nodes);
  to_facility_.resize(nodes);
  for (int u = 0; u < inst.num_nodes(); ++u) {
    from_facility_[u] = inst.travel(0, u);
    to_facility_[u] = inst.travel(u, 0);
  }
  arcs_.assign((nodes * nodes + 63) / 64, 0);
  for (size_t x = 0; x < nodes; ++x)
    for (size_t y = 0; y < nodes; ++y)
      if (inst.arc_allowed(static_cast<int>(x), static_cast<int>(y)))
        arcs_[(x * nodes + y) / 64] |= uint64_t{1} << ((x * nodes + y) % 64);
  follow_.assign((nodes * nodes + 63) / 64, 0);
  for (int x = 1; x <= inst.num_users(); ++x)
    for (int y = 1; y <= inst.num_users(); ++y) {
      if (x == y || !inst.arc_allowed(x, y) || conflicts(inst, x, y)) continue;
      if (merge_core(nodes_[x], nodes_[y]).time_warp > kTimeEps + kMargin) continue;
      const size_t bit = static_cast<size_t>(x) * nodes + y;
      follow_[bit / 64] |= uint64_t{1} << (bit % 64);
    }
}

Segment SegmentModel::merge(const Segment& a, const Segment& b) const {
  if (a.empty()) return b;
  if (b.empty()) return a;
  Segment s;
  static_cast<RouteSegment&>(s) = merge_core(a, b);
  s.conflicts = a.conflicts + b.conflicts + a.pairs.cross_conflicts(b.pairs);
  s.pairs = a.pairs;
  s.pairs.add(b.pairs);
  return s;
}

RouteSegment SegmentModel::merge_core(const RouteSegment& a, const RouteSegment& b) const {
  if (a.empty()) return b;
  if (b.empty()) return a;
  RouteSegment s = a;
  s.append(b, inst_.travel(a.last, b.first), arc_allowed(a.last, b.first));
  return s;
}

Segment SegmentModel::of(const int* users, size_t count) const {
  Segment s;
  for (size_t i = 0; i < count; ++i) s = merge(s, nodes_[users[i]]);
  return s;
}

}  // namespace nctd::search
