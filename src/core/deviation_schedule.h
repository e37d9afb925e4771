#pragma once
// The schedule of a route when the objective prices deviation from the
// requested pickups (SPEC §8, weight w_dev; normative in docs/DEVIATION.md).
//
// SPEC §3 takes, for a sequence, the pickups that minimise waiting. With
// w_dev > 0 a route's cost is
//   OT_k = w_t * travel + w_s * stay + w_dev * sum_j |t_j - TS_j|,
// and the pickups are those that minimise it: waiting is traded against
// closeness to the requested times (a vehicle may wait so that the next user
// is fetched at the minute asked for, or leave later so that the first user
// is not fetched ten minutes early). Travel does not depend on the times, so
// this minimises w_s * waiting + w_dev * deviation over every schedule that
// keeps the route's rules (windows, the sequence, the arrival deadline and
// the ride limits).
//
// That is a small linear program on a chain; it is solved exactly by a
// dynamic program over convex piecewise-linear functions of each pickup
// time (the cost of the users up to j with j fetched at t). Ride limits
// couple every pickup with the last one. When the schedule without them keeps
// them it is the answer; otherwise the last pickup T is fixed in
// turn at each of the finitely many values an optimal vertex can take (an
// anchor -- a window bound, a requested time or the deadline -- plus the
// tasks and travel along a chain of tight rules, docs/DEVIATION.md), and the
// chain is solved for each. Ties go to the earliest last pickup, then to
// the latest earlier pickups, as in SPEC §3.
//
// The evaluator prints these pickups and the search scores its moves with
// the same function, so the two cannot disagree. Pick-up form only (drop-off
// days are mirrored first, core/dropoff.h); the sequence must be timing
// feasible (the segment fold decides that).
#include <span>
#include <vector>

#include "core/instance.h"

namespace nctd {

struct DeviationChoice {
  double waiting = 0;    // minutes waited before pickups (the first user: 0)
  double deviation = 0;  // sum over the users of |t_j - TS_j|
};

// The pickups minimising w_stay * waiting + w_dev * deviation (w_dev > 0,
// w_stay >= 0), written to *pickups when given; within the vehicle's shift
// (the first pickup no earlier than its start plus the way out, the return
// by its end). Throws InternalError when
// the sequence has no schedule at all (callers check timing first).
DeviationChoice deviation_schedule(const Instance& inst, double w_stay, double w_dev, std::span<const int> users,
                                   std::vector<double>* pickups = nullptr, const VehicleShift& shift = {});

// sum_j |t_j - TS_j| of given pickups.
double deviation_of(const Instance& inst, std::span<const int> users, std::span<const double> pickups);

}  // namespace nctd
