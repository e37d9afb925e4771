#pragma once
// Every feasible route of a day (issue 11): each subset of users that some
// order serves within the route rules, with its least-OT order. OT does not
// depend on the vehicle (SPEC §3) and seats only on the subset, so one route
// per subset is all a set-partitioning model needs.
//
// Depth-first extension from every first user with the one route-rule kernel
// (core/route_segment.h): a sequence is extended by a user only over an
// allowed arc (visiting restriction), without an incompatible pair, within
// the seats of some vehicle, and while no window is missed (time warp only
// grows as users are appended). Return time and OT grow with every appended
// user only when travel times keep c(u,v) + c(v,0) >= c(u,0); only then are
// the arrival rule and the OT cap used to stop extending
// (triangle_inequality_holds, checked per day). Without it every sequence
// that keeps the windows is extended, which is exact but slower.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/route_rules.h"
#include "core/route_segment.h"
#include "core/stop.h"

namespace nctd::exact {

using UserMask = uint64_t;  // bit u-1 for user u: days of at most 64 users
inline constexpr int kMaxUsers = 64;

struct PoolRoute {
  UserMask users = 0;
  std::vector<int> order;  // the least-OT order found (ties: the first in search order)
  double ot = 0;           // OT of that order under the objective's route weights
  SeatCount seats;
};

struct EnumerationLimits {
  double ot_cap = std::numeric_limits<double>::infinity();  // keep routes with OT <= cap only
  size_t max_routes = 5'000'000;                            // stop (incomplete) beyond this many routes: memory
};

struct RoutePool {
  std::vector<PoolRoute> routes;
  bool complete = true;  // false: stopped by max_routes or the stop token
  bool triangle = true;  // triangle_inequality_holds(day): arrival and cap pruned the search
  long sequences = 0;    // sequences the search visited
};

// The enumeration's search tree, for other uses too (column generation's
// pricing): every sequence that keeps the windows, arcs, pairs and the seats
// of some vehicle, depth first from each first user in turn (first_user,
// first_user + 1, ..., wrapping). The visitor decides, per sequence, whether
// its extensions are searched.
enum class Visit { Extend, Prune, Stop };
class SequenceVisitor {
 public:
  virtual ~SequenceVisitor() = default;
  // order: the sequence; users: its set; seg: its segment; f: its figures
  // (timing_feasible: the windows, and the arrival at the facility, hold).
  virtual Visit visit(const std::vector<int>& order, UserMask users, const RouteSegment& seg,
                      const RouteFigures& f) = 0;
};
// False when the token or the visitor stopped it; sequences counts the visits.
bool for_each_sequence(const Instance& inst, const Objective& objective, SequenceVisitor& visitor, StopToken& stop,
                       long& sequences, int first_user = 1);

inline UserMask user_bit(int user) { return UserMask{1} << (user - 1); }

// c(u,v) + c(v,0) >= c(u,0) for all users u != v (within kTimeEps).
bool triangle_inequality_holds(const Instance& inst);

// Throws InputError for a day of more than kMaxUsers users. Polls stop.
RoutePool enumerate_routes(const Instance& inst, const Objective& objective, const EnumerationLimits& limits,
                           StopToken& stop);

// Keeps the routes with OT <= cap (the pool stays complete for that cap).
void apply_cap(RoutePool& pool, double cap);

}  // namespace nctd::exact
