#pragma once
// Why a partial plan leaves a user out, as the least change to the day that
// would let them in (issue 14, `solve --allow-unassigned`). For each
// unassigned user, against the partial plan as it stands, three kinds of
// relaxation are tried on the day changed only that way; one admits the user
// when cheapest insertion (search/insertion.h) fits them into the partial
// plan, or else a short search (kHintSearchIterations, seed 1) from the
// partial plan finds a plan serving them and everybody it serves. Insertion
// is tried for every user and kind first; the search then, while the budget
// lasts, for the kinds a user has no hint of:
//
//  - "window": the user's pickup window (and requested time) moved by the
//    fewest minutes among kWindowShifts, earlier before later;
//  - "pair": one incompatible pair of the user released;
//  - "vehicle": one more vehicle: a copy of a vehicle type the fleet has (in
//    fleet order), else one with the fleet's most seats of each kind.
//
// The day unchanged is tried first: when a short search admits the user
// without any change, the reason says the search missed a place and no hint
// is given.
//
// Hints come in that order (the least disruptive first); a user with none was
// admitted by none of them within these budgets (a heuristic, not a proof).
#include <atomic>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::search {

inline constexpr long kHintSearchIterations = 100;
inline constexpr int kWindowShifts[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20, 25, 30, 45, 60, 90, 120};

struct RelaxationHint {
  std::string kind;       // "window", "pair" or "vehicle" ("": no change)
  double minutes = 0;     // window: the shift (negative: earlier)
  int partner = 0;        // pair: the other user's node
  int like_vehicle = -1;  // vehicle: a copy of this one (-1: the fleet's most seats of each kind)
  std::string detail;     // one line, with the ids and times
};

struct UnassignedUser {
  int user = 0;        // node
  std::string reason;  // why (SPEC §8): nctd check's finding about the user, else why the plan has no room
  std::vector<RelaxationHint> hints;
};

// The users (nodes) no route of `routes` serves, each with its reason and
// hints. The tries stop when budget_s seconds have passed or *interrupt is
// set; truncated says so (users left untried get no hints).
inline constexpr double kHintTimeBudgetS = 5;
struct HintOutcome {
  std::vector<UnassignedUser> users;
  bool truncated = false;
  // One change that admits every user left out at once, when there are two or more (issue 34: "one more
  // vehicle like car1" said per user, though one car takes all three): one more vehicle of a type the fleet
  // has (fleet order), every user left out inserted by cheapest insertion into the plan's routes or onto it,
  // checked by the evaluator. Empty when no single vehicle of a fleet type takes them all.
  std::string set_hint;
};
HintOutcome relaxation_hints(const Instance& inst, const std::vector<Route>& routes,
                             const std::atomic<bool>* interrupt = nullptr, double budget_s = kHintTimeBudgetS);

// The day with one hint applied (the user's window moved, the pair released, or the vehicle added, named
// "extra-1"), so that a caller (or a test) can check that the hint admits the user.
InstanceSpec relaxed_spec(const Instance& inst, int user, const RelaxationHint& hint);

}  // namespace nctd::search
