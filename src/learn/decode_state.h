#pragma once
// The learned dispatcher's decoding state for one day (paper sec. 4.1.2, the
// variables of Table "Variables kept" and masks 1-5), without torch: the
// policy, training (teacher forcing along a label) and inference all step
// this state and read its mask, so a decoded route can never break a
// route-level rule.
//
// Decoding writes one sequence of nodes: users, and the facility (node 0)
// closing the open route; routes belong to the vehicles in instance order
// (SPEC §4). The rules of the sequence:
//   - a user may be chosen when adding it to the open route keeps that route
//     feasible on its vehicle, judged by the project's one route kernel
//     (core/route_segment.h, core/route_rules.h) exactly as nctd::evaluate
//     judges it: seats of each kind (masks 1, 2), no incompatible pair on
//     board (mask 3), the pickup window (mask 4), every arrival deadline on
//     board including the facility leg (mask 5), and the visiting
//     restriction of the arc from the last user (beyond the paper's masks;
//     SPEC §2). The paper's mask 5 tests T^S_j + alpha + c_j0 against the
//     deadline, which refuses some feasible routes and omits the task; the
//     kernel's test is the evaluator's own.
//   - the facility may not be chosen right after leaving it (an empty
//     route), and must be chosen when no user is allowed. One exception
//     keeps decoding total: when the open route is empty and no remaining
//     user fits its vehicle at all, the facility is the only choice and the
//     vehicle is skipped (its route stays empty).
//   - when every user is picked up, only the facility is allowed, and the
//     sequence ends when it is chosen. It also ends when as many routes in a
//     row as there are vehicles stayed empty: no vehicle can take any user
//     left, and those users stay unrouted (the day is infeasible; the
//     evaluator reports them).
//   - routes beyond the fleet (the policy does not know the vehicle number
//     in advance; Algorithm 3 repairs that afterwards) reuse the fleet's
//     seats in instance order again: route r is masked with vehicle r mod NV
//     and leaves plan() without a vehicle (kNoVehicle), which
//     search::repair_vehicle_number assigns or dissolves.
#include <vector>

#include "core/instance.h"
#include "core/pairs.h"
#include "core/route_segment.h"
#include "core/solution.h"

namespace nctd::learn {

class DecodeState {
 public:
  explicit DecodeState(const Instance& inst);

  const Instance& instance() const { return *inst_; }
  // allowed()[node], node 0..N: whether it may be chosen now (all false once
  // finished()).
  const std::vector<char>& allowed() const { return allowed_; }
  bool any_user_allowed() const { return any_user_allowed_; }
  // Chooses a node; throws InternalError when it is not allowed.
  void step(int node);
  // Chooses entry `position` of a label sequence: InputError naming
  // "sequence[position]" and the rule when the decoding may not take it.
  void follow(int node, size_t position);
  bool finished() const { return finished_; }

  // The plan decoded so far: the closed routes and the open one, empty
  // routes left out; vehicle indices for routes within the fleet,
  // kNoVehicle beyond it.
  Solution plan() const;
  const std::vector<int>& sequence() const { return sequence_; }  // the nodes chosen

  // The paper's state variables for the decoder's context (eqs. user_w to
  // vehicleConst2), in their own units; features.h scales them.
  int route_index() const { return route_index_; }  // 0-based; >= NV beyond the fleet
  int vehicle() const;                              // the vehicle whose seats mask the open route
  int last() const { return last_; }                // last node chosen (0: at the facility)
  // Share of the open route's wheelchair / normal seats taken (user^W,
  // user^N; 1 for a kind the vehicle has none of).
  double wheelchair_share() const;
  double normal_share() const;
  // Earliest pickup time of the last user (curtime, minutes): the forward
  // pass of the route kernel; the day's start when the route is empty.
  double current_time() const;
  // Deadline on board: min arrive_by - beta (T^G_min - beta; +inf when empty).
  double deadline() const;
  // vc^1 = Rem_V / N_V and vc^2 = tanh(1 - Rem_U N_V / (Rem_V N_U)), where
  // Rem_V counts the open route's vehicle and those after it in the fleet
  // (vc^2 = -1 when none is left).
  double vehicles_left_share() const;
  double vehicle_sufficiency() const;
  int users_left() const { return users_left_; }
  // inc^board: 1 for every user incompatible with someone on board.
  const std::vector<char>& incompatible_on_board() const { return on_board_.blocked_marks(); }

 private:
  void refresh_mask();
  bool fits_open_route(int user) const;  // the open route plus user stays feasible on vehicle()
  void open_route();

  const Instance* inst_;
  std::vector<char> visited_, allowed_;
  PairBoard on_board_;  // the open route's users, for the pairs rule
  bool any_user_allowed_ = false, finished_ = false;
  int users_left_ = 0;
  int route_index_ = 0, last_ = 0, empty_routes_in_a_row_ = 0;
  RouteSegment open_;  // segment of the open route's users
  std::vector<int> open_users_;
  std::vector<Route> closed_;
  std::vector<int> sequence_;
};

// Decodes a whole sequence (e.g. a label), step by step; throws InputError
// naming the position when a node is not allowed there or the sequence ends
// before decoding does.
Solution decode_sequence(const Instance& inst, const std::vector<int>& sequence);

}  // namespace nctd::learn
