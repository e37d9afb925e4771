#include "core/diagnose.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/clock.h"
#include "core/fmt_detail.h"
#include "core/tolerance.h"

namespace nctd {

namespace {

using detail::fmtnum;

// "08:25", or "08:24:50" when the time is not a whole minute (so that two
// different times never print alike).
std::string clock_text(double minutes) {
  const bool whole = std::fabs(minutes - std::round(minutes)) < kTimeEps;
  return format_clock(minutes, !whole);
}

// Seats of one kind (wheelchair or normal): the users needing them, and the
// vehicles offering them.
struct SeatKind {
  const char* user_kind;
  const char* fleet_kind;
  const char* words;  // for messages
  bool wheelchair;
  int (Instance::*seats_of_vehicle)(int) const;
};

void diagnose_seats(const Instance& inst, const SeatKind& sk, std::vector<Diagnosis>& out) {
  int largest = 0;
  int64_t fleet = 0;  // 64 bits: sums of validated seat counts cannot overflow
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    const int s = (inst.*sk.seats_of_vehicle)(k);
    largest = std::max(largest, s);
    fleet += s;
  }
  int64_t needed = 0;
  for (int i = 1; i <= inst.num_users(); ++i) {
    if (inst.wheelchair(i) != sk.wheelchair) continue;
    needed += inst.seats(i);
    if (inst.seats(i) > largest)
      out.push_back({sk.user_kind, i,
                     "user " + inst.user_id(i) + " needs " + std::to_string(inst.seats(i)) + " " + sk.words +
                         " seat(s), but no vehicle has more than " + std::to_string(largest)});
  }
  if (needed > fleet)
    out.push_back({sk.fleet_kind, 0,
                   "the users need " + std::to_string(needed) + " " + sk.words + " seats in all, but the fleet has " +
                       std::to_string(fleet) + " (each vehicle makes one trip)"});
}

// Least time from each node back to the facility over allowed arcs, with the
// task times of homes passed on the way (Dijkstra towards node 0, dense). An
// explicit matrix need not obey the triangle inequality, so the direct leg
// is not always the fastest way home.
std::vector<double> least_time_home(const Instance& inst) {
  const int nodes = inst.num_nodes();
  std::vector<double> d(nodes, std::numeric_limits<double>::infinity());
  std::vector<bool> done(nodes, false);
  d[0] = 0;
  for (int round = 0; round < nodes; ++round) {
    int k = -1;
    for (int v = 0; v < nodes; ++v)
      if (!done[v] && (k < 0 || d[v] < d[k])) k = v;
    if (k < 0 || !std::isfinite(d[k])) break;
    done[k] = true;
    const double via = k == 0 ? 0.0 : inst.task(k) + d[k];  // reaching k means serving it
    for (int j = 1; j < nodes; ++j)
      if (!done[j] && j != k && inst.arc_allowed(j, k)) d[j] = std::min(d[j], inst.travel(j, k) + via);
  }
  return d;
}

void diagnose_distance(const Instance& inst, std::vector<Diagnosis>& out) {
  const double beta = inst.params().beta;
  const std::vector<double> home = least_time_home(inst);
  for (int i = 1; i <= inst.num_users(); ++i) {
    // No plan picks i up before the window opens or gets back faster than the
    // least time home; sharing a vehicle only tightens the deadline.
    const double pickup = inst.earliest(i);
    const double back = home[i];
    const double arrival = pickup + inst.task(i) + back;
    const double deadline = inst.arrive_by(i) - beta;
    if (arrival > deadline + kTimeEps)
      out.push_back({"too_far", i,
                     "user " + inst.user_id(i) + ": even alone, picked up at the window opening " + clock_text(pickup) +
                         ", task " + fmtnum(inst.task(i)) + " min and " + fmtnum(back) +
                         " min back reach the facility at " + clock_text(arrival) + ", after " + clock_text(deadline) +
                         " (arrive_by " + clock_text(inst.arrive_by(i)) + " - beta " + fmtnum(beta) + ")"});
  }
}

}  // namespace

std::vector<Diagnosis> diagnose(const Instance& inst) {
  std::vector<Diagnosis> out;
  diagnose_seats(inst, {"wheelchair_seats", "fleet_wheelchair_seats", "wheelchair", true, &Instance::wheelchair_seats},
                 out);
  diagnose_seats(inst, {"normal_seats", "fleet_normal_seats", "normal", false, &Instance::normal_seats}, out);
  diagnose_distance(inst, out);
  return out;
}

}  // namespace nctd
