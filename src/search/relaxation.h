#pragma once
// Why a partial plan leaves a user out, as the least change to the day that
// would let them in (issue 14, `solve --allow-unassigned`). For each
// unassigned user, against the partial plan as it stands, three kinds of
// relaxation are tried on the day changed only that way; one admits the user
// when cheapest insertion (search/insertion.h) fits them into the partial
// plan, or else a short search (kHintSearchIterations, seed 1) from the
// partial plan finds a plan serving them and everybody it serves:
//
//  - "window": the user's pickup window (and requested time) moved by the
//    fewest minutes among kWindowShifts, earlier before later;
//  - "pair": one incompatible pair of the user released;
//  - "vehicle": one more vehicle, with the fleet's most seats of each kind.
//
// Hints come in that order (the least disruptive first); a user with none was
// admitted by none of them within these budgets (a heuristic, not a proof).
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::search {

inline constexpr long kHintSearchIterations = 100;
inline constexpr int kWindowShifts[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20, 25, 30, 45, 60, 90, 120};

struct RelaxationHint {
  std::string kind;    // "window", "pair" or "vehicle"
  double minutes = 0;  // window: the shift (negative: earlier)
  int partner = 0;     // pair: the other user's node
  std::string detail;  // one line, with the ids and times
};

struct UnassignedUser {
  int user = 0;  // node
  std::vector<RelaxationHint> hints;
};

// The users (nodes) no route of `routes` serves, each with its hints.
std::vector<UnassignedUser> relaxation_hints(const Instance& inst, const std::vector<Route>& routes);

// The day with one hint applied (the user's window moved, the pair released, or the vehicle added, named
// "extra-1"), so that a caller (or a test) can check that the hint admits the user.
InstanceSpec relaxed_spec(const Instance& inst, int user, const RelaxationHint& hint);

}  // namespace nctd::search
