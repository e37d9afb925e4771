#pragma once
// The order-free route rules of SPEC §2, in one place: seat counting (one
// count for wheelchair seats and one for normal seats, in 64 bits so that no
// sum of validated seats can overflow) and the one rule for which unused
// vehicle takes a new route. The evaluator, the segments, insertion, repair
// and diagnosis all use these; the timed rules (window, arrival, visiting)
// live in the schedule and the segments, the incompatible pairs in
// core/pairs.h.
#include <cstdint>
#include <span>
#include <tuple>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd {

// Largest seat count a user (with companions) or a vehicle (per kind) may
// have; Instance rejects more. Far above any real minibus, and small enough
// that int64 sums over any number of users stay exact.
inline constexpr int kMaxSeats = 10000;

// A load's seats, and (SPEC §8 Locks) the vehicles its users are fixed to:
// for a load, `pinned` users fixed to vehicles with tags (index + 1) summing
// to pin_sum, their squares to pin_sq, so that the users of a load agree on
// one vehicle exactly when pin_sum^2 == pinned * pin_sq (all tags equal), and
// the sums still subtract when a user leaves. For a vehicle's capacity,
// vehicle_tag is its tag on a day with fixed users (0 otherwise, and for a
// bound over the whole fleet: any vehicle).
struct SeatCount {
  int64_t wheelchair = 0;  // seats taken by wheelchair users
  int64_t normal = 0;      // seats taken by walking users
  int64_t pinned = 0, pin_sum = 0, pin_sq = 0;
  int64_t vehicle_tag = 0;
  SeatCount& operator+=(const SeatCount& o) {
    wheelchair += o.wheelchair;
    normal += o.normal;
    pinned += o.pinned;
    pin_sum += o.pin_sum;
    pin_sq += o.pin_sq;
    return *this;
  }
  SeatCount& operator-=(const SeatCount& o) {
    wheelchair -= o.wheelchair;
    normal -= o.normal;
    pinned -= o.pinned;
    pin_sum -= o.pin_sum;
    pin_sq -= o.pin_sq;
    return *this;
  }
  friend SeatCount operator+(SeatCount a, const SeatCount& b) { return a += b; }
  friend SeatCount operator-(SeatCount a, const SeatCount& b) { return a -= b; }
  bool operator==(const SeatCount&) const = default;
};

// The two seat kinds of a SeatCount in one word, wheelchair seats in the
// high 32 bits and normal seats in the low 32, for the search's hot loops:
// adding or removing users is one integer add or subtract, and the kind test
// of seats_fit one subtract and mask. Exact while both kinds stay in
// [0, 2^31): any load of at most 214,748 users (kMaxSeats each) or of a few
// routes, each within one vehicle's seats. It leaves out the fixed vehicles
// (SPEC §8 Locks), which callers check apart.
struct SeatKinds {
  uint64_t bits = 0;
  static SeatKinds of(const SeatCount& s) {
    return {(static_cast<uint64_t>(s.wheelchair) << 32) | static_cast<uint64_t>(s.normal)};
  }
  int64_t wheelchair() const { return static_cast<int64_t>(bits >> 32); }
  int64_t normal() const { return static_cast<int64_t>(bits & 0xffffffffu); }
  SeatKinds& operator+=(SeatKinds o) {
    bits += o.bits;
    return *this;
  }
  SeatKinds& operator-=(SeatKinds o) {  // o must be part of this load: no kind goes negative
    bits -= o.bits;
    return *this;
  }
  friend SeatKinds operator+(SeatKinds a, SeatKinds b) { return a += b; }
  friend SeatKinds operator-(SeatKinds a, SeatKinds b) { return a -= b; }
  bool operator==(const SeatKinds&) const = default;
  // Each kind of this load fits the same kind of `capacity` (seats_fit's
  // kind test): with a guard bit above each kind, capacity - need borrows
  // from a kind's guard exactly when that kind does not fit.
  bool fits(SeatKinds capacity) const {
    constexpr uint64_t kGuards = 0x8000000080000000u;
    return (((capacity.bits | kGuards) - bits) & kGuards) == kGuards;
  }
};

// Seats user i takes: `seats` of its kind.
inline SeatCount seats_of(const Instance& inst, int user) {
  SeatCount s;
  (inst.wheelchair(user) ? s.wheelchair : s.normal) = inst.seats(user);
  if (const int k = inst.fixed_vehicle(user); k >= 0) {
    s.pinned = 1;
    s.pin_sum = k + 1;
    s.pin_sq = int64_t{k + 1} * (k + 1);
  }
  return s;
}
SeatCount seats_of(const Instance& inst, std::span<const int> users);

// Seats vehicle k has, per kind.
inline SeatCount capacity_of(const Instance& inst, int vehicle) {
  SeatCount c{inst.wheelchair_seats(vehicle), inst.normal_seats(vehicle)};
  if (inst.has_fixed_vehicles()) c.vehicle_tag = vehicle + 1;
  return c;
}
// Whether the load's fixed users (if any) are all fixed to the vehicle with this capacity.
inline bool pins_fit(const SeatCount& need, const SeatCount& capacity) {
  if (need.pinned == 0 || capacity.vehicle_tag == 0) return true;
  const int64_t tag = capacity.vehicle_tag;
  return need.pin_sum == need.pinned * tag && need.pin_sq == need.pinned * tag * tag;
}
// The one seat rule: `need` fits `capacity` kind by kind, and its fixed users
// are fixed to that vehicle. Callers that keep compact copies of the
// capacities (the search) use this form.
inline bool seats_fit(const SeatCount& need, const SeatCount& capacity) {
  return need.wheelchair <= capacity.wheelchair && need.normal <= capacity.normal && pins_fit(need, capacity);
}
inline bool seats_fit(const Instance& inst, const SeatCount& need, int vehicle) {
  return seats_fit(need, capacity_of(inst, vehicle));
}

// Preference among unused vehicles for a new route needing `need` (smaller
// is better): a route without wheelchair users takes the vehicle with the
// fewest wheelchair seats (keeps them free for wheelchair users), then the
// fewest seats in all, then the lowest index. Only vehicles where
// seats_fit holds are candidates.
inline std::tuple<int, int64_t, int> free_vehicle_preference(const Instance& inst, const SeatCount& need, int vehicle) {
  const int spare_wheelchair = need.wheelchair == 0 ? inst.wheelchair_seats(vehicle) : 0;
  return {spare_wheelchair, int64_t{inst.wheelchair_seats(vehicle)} + inst.normal_seats(vehicle), vehicle};
}

// The preferred vehicle among those is_free(k) says are unused that seat
// `need`, or kNoVehicle.
template <class IsFree>
int pick_free_vehicle(const Instance& inst, const SeatCount& need, IsFree is_free) {
  int best = kNoVehicle;
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (is_free(k) && seats_fit(inst, need, k) &&
        (best == kNoVehicle || free_vehicle_preference(inst, need, k) < free_vehicle_preference(inst, need, best)))
      best = k;
  return best;
}

}  // namespace nctd
