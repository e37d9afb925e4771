#pragma once
// The penalised plan of the population search (issue 30, after HGS-TW and
// PyVRP): one route per vehicle slot, like SearchState, but a route may break
// the windows, the facility arrival, the ride limits, the visiting
// restriction, its vehicle's seats and the incompatible pairs. Each break is
// measured (Violations) and priced by adaptive weights (Penalties), so that
// the local search can cross the infeasible plans that separate the feasible
// ones on days with a tight fleet. Users fixed to a vehicle (SPEC §8) stay
// hard: no move puts one in another slot.
//
// Cost of a plan = the objective (w_mean * MeanOT + w_max * MaxOT, or the
// total; core's Objective, with a locked day's fixed part) over the routes'
// OT as the segment algebra prices them, plus the sum of the routes'
// penalties. The max term is not penalised apart: a route that breaks a
// rule still counts in the max with its OT, and its penalty is added once,
// so a plan's cost is the objective exactly when it breaks nothing. For a
// route whose windows cannot be met the OT is the segment algebra's figure
// (travel and the duration it folds); only feasible plans can become an
// answer, and nctd::evaluate judges them.
//
// A move is a Plan (search/route_plan.h): new contents for one or two slots
// as pieces of the current routes and single users; prefix and suffix pieces
// are O(1), middle pieces are folded node by node. evaluate() and apply()
// read the same Plan, so a scored and an applied move cannot differ.
#include <array>
#include <cstdint>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "search/route_plan.h"
#include "search/segment.h"

namespace nctd::search {

// Weight per unit of each violation.
struct Penalties {
  double time = 1;   // per minute of time warp, late facility arrival or ride over its limit
  double seats = 1;  // per seat over a vehicle's seats (each kind)
  double pairs = 1;  // per incompatible pair riding together
};

// How much a route (or a plan) breaks the rules; all zero exactly when it
// keeps every rule but the fixed vehicles (which the search never breaks).
struct Violations {
  // A forbidden arc (visiting restriction) counts as this many minutes.
  static constexpr double kArcMinutes = 30;
  double time = 0;   // minutes: time warp + late arrival + ride excess + kArcMinutes per forbidden arc
  double seats = 0;  // seats over capacity
  double pairs = 0;  // incompatible pairs on board together
  bool none() const { return time == 0 && seats == 0 && pairs == 0; }
  double price(const Penalties& p) const { return p.time * time + p.seats * seats + p.pairs * pairs; }
  Violations& operator+=(const Violations& o) {
    time += o.time;
    seats += o.seats;
    pairs += o.pairs;
    return *this;
  }
};

// Cost changes within this share of the costs a move replaces are no change
// (the local search's improvement test). Relative, because a cost per vehicle
// (docs/VRPTW.md) makes route costs some 1e4 and the rounding of their
// differences some 1e-12 of that: with an absolute 1e-9 the descent took
// rounding for improvement and cycled (11 iterations in 10 s on C103).
inline constexpr double kImproveEps = 1e-9;

// A scored move: the change of the penalised cost and of sum OT^2.
struct PenalisedMove {
  bool valid = false;
  double delta = 0;
  double balance = 0;
  double scale = 0;  // the replaced routes' costs and penalties, |.| summed: what kImproveEps is a share of
  double tolerance() const { return kImproveEps * (1 + scale); }
};

class PenalisedState {
 public:
  PenalisedState(const SegmentModel& model, const Penalties& penalties);

  const SegmentModel& model() const { return *model_; }
  const Instance& instance() const { return model_->instance(); }

  // One list of users per vehicle slot (empty: unused); every user at most
  // once, users fixed to a vehicle in its slot (InternalError otherwise).
  // Every user must be routed unless allow_missing: a plan under
  // construction, whose missing users (slot_of -1) insertion Plans name as
  // single users; cost() and feasible() then speak of the routed ones only.
  void load(const std::vector<std::vector<int>>& slot_users, bool allow_missing = false);
  std::vector<std::vector<int>> slot_users() const;

  int num_slots() const { return static_cast<int>(routes_.size()); }
  const std::vector<int>& users(int slot) const { return routes_[slot].users; }
  int size(int slot) const { return static_cast<int>(routes_[slot].users.size()); }
  int slot_of(int user) const { return slot_of_[user]; }
  int pos_of(int user) const { return pos_of_[user]; }
  double ot(int slot) const { return routes_[slot].ot; }
  const Violations& violations(int slot) const { return routes_[slot].viol; }
  // When the slot last changed (a clock that every change advances).
  uint64_t changed_at(int slot) const { return routes_[slot].changed; }
  uint64_t now() const { return clock_; }

  const Penalties& penalties() const { return penalties_; }
  void set_penalties(const Penalties& p);  // re-prices every route

  double objective() const;  // the objective part of the cost (SPEC §3 when feasible)
  double cost() const;       // objective + penalties
  Violations violations() const;
  bool feasible() const { return broken_routes_ == 0; }  // no route breaks a rule (O(1))
  double sum_ot() const { return sum_ot_; }
  double max_ot() const { return top_[0].ot; }
  int max_slot() const { return top_[0].slot; }  // a slot with the max OT (-1: no vehicle)

  // Scores the Plan: new contents plan.a for slot plan.from_a and plan.b for
  // slot plan.from_b (-1: none). Invalid when a user fixed to a vehicle
  // would leave its slot.
  // improving_only: the caller takes the move only if it improves (the
  // local search); a move that a lower bound proves not improving is then
  // returned invalid before its segments are folded. The bound prices each
  // new route at w_t * travel + w_s * tasks (its waiting and breaks at 0),
  // the old routes at their cost, penalties included (after HGS-CVRP, which
  // prices a move's distance before its penalties).
  PenalisedMove evaluate(const Plan& plan, bool improving_only = false) const;
  void apply(const Plan& plan);

  // The segment of users[i..j) of a slot.
  Segment piece(int slot, int i, int j) const;
  // OT and violations of a route with this segment on the slot's vehicle.
  struct Priced {
    double ot = 0;
    Violations viol;
  };
  Priced price(const Segment& s, int slot) const;

  // Recomputes every figure from scratch; InternalError on a mismatch (tests).
  void check_consistency() const;

 private:
  struct Route {
    std::vector<int> users;
    std::vector<Segment> prefix, suffix;  // prefix[p] = users[0..p], suffix[p] = users[p..]
    std::vector<double> travel_to;        // travel_to[p]: from users[0] to users[p] (inner)
    std::vector<double> tasks_before;     // tasks_before[p]: tasks of users[0..p)
    double ot = 0;
    Violations viol;
    double penalty = 0;
    uint64_t changed = 0;
  };
  struct Top {
    double ot = 0;
    int slot = -1;
  };
  Segment fold(const RoutePlan& r) const;
  double cost_lower_bound(const RoutePlan& r) const;
  bool provably_not_improving(const Plan& plan) const;
  void append_piece(Segment& acc, int slot, int i, int j) const;  // acc followed by users[i..j) of the slot
  bool pins_hold(const RoutePlan& r, int slot) const;
  std::vector<int> build(const RoutePlan& r) const;
  void set_route(int slot, std::vector<int> users);
  void refresh_totals();
  double max_excluding(int a, int b) const;

  const SegmentModel* model_;
  Penalties penalties_;
  std::vector<Route> routes_;
  std::vector<SeatCount> capacity_;
  std::vector<int> slot_of_, pos_of_;
  double sum_ot_ = 0, sum_penalty_ = 0;
  int broken_routes_ = 0;  // routes with a violation
  std::array<Top, 3> top_{};
  uint64_t clock_ = 1;
};

}  // namespace nctd::search
