#include "learn/features.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "io/travel_providers.h"

namespace nctd::learn {

namespace {

Point location_of(const Instance& inst, int node) {
  return node == 0 ? *inst.spec().facility : *inst.user(node).location;
}

}  // namespace

Features node_features(const Instance& inst) {
  if (inst.coords() == CoordKind::None)
    throw InputError("users",
                     "the learned policy needs coordinates (lat/lng or x/y); this day gives travel_minutes only");
  const int nodes = inst.num_nodes();
  Features f;
  f.num_nodes = nodes;
  f.node.assign(static_cast<size_t>(nodes) * Features::kPerNode, 0.0f);
  f.incompatible.assign(static_cast<size_t>(nodes) * nodes, 0.0f);

  // The minimum corner and the extents (paper sec. 5.2).
  Point lo = location_of(inst, 0), hi = lo;
  for (int i = 1; i < nodes; ++i) {
    const Point p = location_of(inst, i);
    lo = {std::min(lo.a, p.a), std::min(lo.b, p.b)};
    hi = {std::max(hi.a, p.a), std::max(hi.b, p.b)};
  }
  const CoordKind kind = inst.coords();
  // a: latitude or x (north-south for lat/lng), b: longitude or y.
  const double extent_b = io::point_distance_km(kind, lo, {lo.a, hi.b});
  const double extent_a = io::point_distance_km(kind, lo, {hi.a, lo.b});
  f.extent_km = std::max(extent_a, extent_b);
  f.day_start = inst.day_start();
  f.horizon = inst.day_end() - inst.day_start();
  if (!(f.horizon > 0)) f.horizon = 1;  // one instant: any scale will do

  for (int i = 0; i < nodes; ++i) {
    const Point p = location_of(inst, i);
    // For lat/lng the paper's x is east-west (along the longitude), y
    // north-south; for x/y days a is x and b is y.
    const double along_b = io::point_distance_km(kind, p, {p.a, lo.b});
    const double along_a = io::point_distance_km(kind, p, {lo.a, p.b});
    const double x = kind == CoordKind::LatLng ? along_b : along_a;
    const double y = kind == CoordKind::LatLng ? along_a : along_b;
    float* row = &f.node[static_cast<size_t>(i) * Features::kPerNode];
    row[0] = f.extent_km > 0 ? static_cast<float>(x / f.extent_km) : 0.0f;
    row[1] = f.extent_km > 0 ? static_cast<float>(y / f.extent_km) : 0.0f;
    if (i == 0) continue;
    row[2] = inst.wheelchair(i) ? 1.0f : 0.0f;
    row[3] = static_cast<float>(f.scaled_time(inst.requested(i)));
    row[4] = static_cast<float>(f.scaled_time(inst.arrive_by(i)));
    row[5] = static_cast<float>(inst.task(i) / f.horizon);
    for (int j : inst.incompatible_with(i)) f.incompatible[static_cast<size_t>(i) * nodes + j] = 1.0f;
  }
  return f;
}

DecodeContext decode_context(const Features& f, const DecodeState& s) {
  DecodeContext c;
  c.values[0] = static_cast<float>(s.wheelchair_share());
  c.values[1] = static_cast<float>(s.normal_share());
  c.values[2] = static_cast<float>(f.scaled_time(s.current_time()));
  c.values[3] = static_cast<float>(s.vehicles_left_share());
  c.values[4] = static_cast<float>(s.vehicle_sufficiency());
  const Instance& inst = s.instance();
  const double slack = std::isfinite(s.deadline()) ? (s.deadline() - s.current_time()) / f.horizon : 1.0;
  c.values[5] = static_cast<float>(std::clamp(slack, -1.0, 1.0));
  int most_wheel = 0, most_normal = 0;
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    most_wheel = std::max(most_wheel, inst.wheelchair_seats(k));
    most_normal = std::max(most_normal, inst.normal_seats(k));
  }
  const bool within_fleet = s.route_index() < inst.num_vehicles();
  if (within_fleet && most_wheel > 0)
    c.values[6] = static_cast<float>(double(inst.wheelchair_seats(s.vehicle())) / most_wheel);
  if (within_fleet && most_normal > 0)
    c.values[7] = static_cast<float>(double(inst.normal_seats(s.vehicle())) / most_normal);
  int seats_after = 0;
  for (int k = s.route_index() + 1; k < inst.num_vehicles(); ++k)
    seats_after += inst.wheelchair_seats(k) + inst.normal_seats(k);
  c.values[8] = s.route_index() + 1 >= inst.num_vehicles()
                    ? -1.0f
                    : static_cast<float>(std::tanh(double(seats_after) / std::max(1, s.users_left()) - 1.0));
  return c;
}

}  // namespace nctd::learn
