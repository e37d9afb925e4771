#pragma once
// The fast, unguarded plan the search works on (docs/ARCHITECTURE.md point 4): one
// slot per vehicle (slot k is vehicle k; an empty slot is an unused vehicle),
// with prefix/suffix segments per route so that moves are scored in O(1), the
// objective's parts (sum and max of OT over all NV vehicles), and the users
// not yet routed. Routes in a slot are always feasible on their own (window,
// arrival, visiting, capacity, incompatibility): the search never penalises,
// it leaves users unassigned instead. load()/to_routes() convert from and to
// the checked core types; nctd::evaluate judges everything that leaves.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/route_rules.h"
#include "core/solution.h"
#include "search/neighbours.h"
#include "search/route_plan.h"
#include "search/segment.h"

namespace nctd::search {

// A scored move: new contents for up to two slots. Operators fill u, v and
// variant so that apply() can rebuild the same sequences; the state fills the
// rest in score().
struct Move {
  bool valid = false;
  double delta = 0;    // exact change of w_mean * MeanOT + w_max * MaxOT
  double balance = 0;  // change of sum OT^2 (min-max-aware tie-breaker)
  int u = 0, v = 0, variant = 0;
  int from_a = -1, from_b = -1;  // slots whose contents are replaced (-1: none / a new route)
  int to_a = -1, to_b = -1;      // slots receiving the new contents A and B (-1: content empty)
};

// The change of the tie-breaker's x^2 when a cost x becomes y, as
// (y - x)(y + x): exactly 0 when y == x, and exactly the negative of the
// change back. y*y - x*x rounds two large squares instead: with costs near
// 1e4 (a cost per vehicle) that is 1e-8, above kCostEps, and the local search
// cycled on moves whose balance was that rounding alone.
inline double square_change(double from, double to) { return (to - from) * (to + from); }

// Lexicographic improvement (objective first, then balance).
inline bool improves(const Move& m) {
  constexpr double kEps = Objective::kCostEps;
  return m.valid && (m.delta < -kEps || (m.delta <= kEps && m.balance < -kEps));
}
// a is better than b (both valid).
inline bool better(const Move& a, const Move& b) {
  if (!b.valid) return a.valid;
  if (!a.valid) return false;
  constexpr double kEps = Objective::kCostEps;
  if (a.delta < b.delta - kEps) return true;
  if (a.delta > b.delta + kEps) return false;
  return a.balance < b.balance - kEps;
}

class SearchState {
 public:
  explicit SearchState(const SegmentModel& model);

  const SegmentModel& model() const { return *model_; }
  const Instance& instance() const { return model_->instance(); }

  // Routes with a valid vehicle whose route is feasible on its own are taken;
  // users of other routes (and users in no route) become unassigned.
  void load(const std::vector<Route>& routes);
  std::vector<Route> to_routes() const;  // non-empty slots, in vehicle order

  int num_slots() const { return static_cast<int>(slots_.size()); }
  const std::vector<int>& users(int slot) const { return slots_[slot].users; }
  int size(int slot) const { return static_cast<int>(slots_[slot].users.size()); }
  int slot_of(int user) const { return slot_of_[user]; }  // -1: unassigned
  int pos_of(int user) const { return pos_of_[user]; }
  const std::vector<int>& unassigned() const { return unassigned_; }
  bool has_free_slot() const { return !free_slots_.empty(); }

  // Whether score() could find vehicles for the exchange of users[ia..ja)
  // of slot a with users[ib..jb) of slot b (a != b; an empty piece gives
  // nothing), in whatever order the pieces end up: seats do not depend on
  // it. False means every Plan of that exchange scores invalid, so operators
  // skip it before building it; most exchanges between two full routes end
  // here. A necessary condition of score()'s choice of vehicles
  // (choose_vehicles) on the seat kinds alone, cheap enough for every
  // variant; score() still decides.
  bool exchange_may_seat(int a, int ia, int ja, int b, int ib, int jb) const;
  // exchange_may_seat for the strings users[i..i+la) of slot a and
  // users[j..j+lb) of slot b, la and lb in 1..3, that lie within their
  // routes, at once: bit 3 * (la - 1) + (lb - 1) is set when that exchange
  // may seat. Without a branch per string: which strings fit is hard to
  // predict, and cross tests all nine. Needs a != b, both routes non-empty,
  // 0 <= i < size(a) and 0 <= j < size(b).
  unsigned string_exchanges_may_seat(int a, int i, int b, int j) const;
  // Tests compare each operator's plans with the filter and without it
  // (off: exchange_may_seat and string_exchanges_may_seat let everything
  // within the routes through). The filter reads its
  // own copy of the vehicles' seats, which off makes unbounded, so that the
  // switch costs the hot path nothing.
  void set_seat_filter(bool on) {
    for (int k = 0; k < num_slots(); ++k)
      filter_capacity_kinds_[k] = on ? capacity_kinds_[k] : SeatKinds::of(SeatCount{kMaxKind, kMaxKind});
  }

  // Trip slots (a day with params.max_trips > 1, search/trip_slots.h): the slots of one vehicle are its trips
  // in order, trip t + 1 leaving no earlier than trip t's return plus the turnaround. Each slot keeps time
  // bounds from its vehicle's other trips as they stand: it may leave from the earliest return of the trips
  // before it (plus the turnaround), and must be back in time for the latest departures of the trips after it.
  // A route within its slot's bounds keeps the whole chain, so a move that changes one trip of a vehicle is
  // scored exactly by its bounds; a move that changes two trips of one vehicle is checked on the whole chain
  // (chain_holds). A day without trips: each slot's bounds are its vehicle's shift.
  const VehicleShift& bounds(int slot) const {
    return model_->has_trips() ? bounds_[static_cast<size_t>(slot)] : instance().shift(slot);
  }
  RouteFigures slot_timing(const RouteSegment& seg, int slot) const { return model_->timing(seg, bounds(slot)); }
  bool slot_feasible(const Segment& seg, int slot) const {
    return seg.conflicts == 0 && slot_timing(seg, slot).timing_feasible;
  }
  // Whether the trips of every vehicle among `changed` keep the turnaround with those slots' contents replaced
  // by the given segments (an empty segment: the slot emptied). Always true without trips.
  bool chain_holds(std::span<const std::pair<int, const RouteSegment*>> changed) const;

  // Segment of users[i..j) of a slot: O(1) when it is a prefix or suffix,
  // otherwise merged node by node (routes are short: bounded by seats).
  Segment piece(int slot, int i, int j) const;
  const Segment& prefix(int slot, int p) const { return slots_[slot].prefix[p]; }  // users[0..p]
  double edge(int slot, int p) const { return slots_[slot].edges[p]; }  // travel from users[p] to users[p + 1]
  const Segment& node(int user) const { return model_->node(user); }
  Segment merge(const Segment& a, const Segment& b) const { return model_->merge(a, b); }

  double ot(int slot) const { return slots_[slot].ot; }
  double sum_ot() const;
  double max_ot() const { return top_[0].ot; }  // over slots
  // The max term of the objective: over slots, or on trip slots over vehicles, each the sum of its trips' OT
  // (SPEC §8); and the same with the given slots' contents replaced by contents of the given OT (a slot not
  // listed keeps its own; a slot listed twice, as emptied and as filled, adds up).
  double plan_max() const { return model_->has_trips() ? max_after({}) : max_ot(); }
  double max_after(std::span<const std::pair<int, double>> replaced) const;
  double objective() const;
  double balance() const;  // sum of OT^2

  // Scores replacing the contents of slot plan.from_a by plan.a and of
  // plan.from_b by plan.b (from_b = -1: b, when not empty, opens a route on a
  // free vehicle). Picks vehicles among the two slots and the free ones
  // (vehicle swap), see search_state_score.cpp. Invalid when a new route is
  // infeasible or no vehicle seats it.
  // improving_only: the caller takes the move only if it improves (the local
  // search). A move that a lower bound of its delta proves worse by more than
  // kPruneMargin is then returned invalid without its time fold (after
  // HGS-CVRP, which prices a move's distance before its penalties).
  Move score(const Plan& plan, bool improving_only = false) const;
  static constexpr double kPruneMargin = 3 * Objective::kCostEps;
  // Puts the sequences of a scored move in place (A into m.to_a, B into m.to_b).
  void apply(const Move& m, std::vector<int> a, std::vector<int> b);

  // Sets the users of several slots at once (each route must be feasible on
  // its vehicle; the caller scored it).
  void set_routes(const std::vector<std::pair<int, std::vector<int>>>& changes);

  // Ruin and recreate.
  // Takes the user out of its route (the whole route when the rest would be
  // infeasible: no triangle inequality, visiting restriction).
  void unassign(int user);
  // Best insertion of an unassigned user next to one of the given users (before
  // or after) or, when allowed, on a free vehicle; invalid when none is feasible.
  Move best_insertion(int user, std::span<const int> near, bool allow_new_route) const;
  Move best_insertion_anywhere(int user, bool allow_new_route) const;  // every position of every route
  void insert(const Move& m);  // applies a best_insertion move (v = slot, variant = position)

  // Undo log. After checkpoint() every change records, before its first
  // change, each slot it touches (and the unassigned list and totals once),
  // so that rollback() restores exactly the state at the checkpoint (same
  // order of the unassigned users and of the free slots, which later
  // decisions depend on) in time proportional to what changed; commit()
  // keeps the changes and empties the log. Changes without a checkpoint are
  // not recorded. load() and restore() end an open trial (commit).
  void checkpoint();
  void rollback();
  void commit();
  bool in_trial() const { return logging_; }

  // The plan only (slot contents and the unassigned list in its order):
  // cheap to keep, and restore() rebuilds from it exactly the state it was
  // taken from.
  struct Snapshot {
    std::vector<std::vector<int>> slot_users;
    std::vector<int> unassigned;
  };
  Snapshot snapshot() const;
  void restore(const Snapshot& snap);

  // Skipping moves whose score cannot have become improving (after
  // HGS-CVRP's whenLastModified / whenLastTestedRI; the argument is in
  // local_search.h). A clock advances with every change; each slot keeps the
  // time of its last change (set_slot, load, and rollback for the slots it
  // restores), and the state the last time the free vehicles changed in a
  // way a score can see (free_kinds_changed_since).
  uint64_t now() const { return clock_; }
  bool slot_changed_since(int slot, uint64_t t) const { return slot_changed_[slot] > t; }
  // Scores see the free vehicles only through which seat kinds are free, and
  // whether one or at least two of a kind (a move may need two): the stamp
  // moves when those counts, capped at 2, change.
  bool free_kinds_changed_since(uint64_t t) const { return free_kinds_changed_ > t; }

  // The local search's marks: when all of u's node moves were last found
  // non-improving (at == 0: never), and the max OT and its slot then. They
  // belong to one local search (its neighbour lists and operators):
  // claim_tests(owner) clears them when another one than the last claims them.
  struct TestMark {
    uint64_t at = 0;
    double max_ot = 0;
    int max_slot = -1;
  };
  void mark_tested(int user) { tested_[user] = {clock_, max_ot(), top_[0].slot}; }
  // The same for a route move of the whole slot (route elimination).
  void mark_route_tested(int slot) { route_tested_[slot] = {clock_, max_ot(), top_[0].slot}; }
  void claim_tests(uint64_t owner);
  // No move of u (with any partner) can score better now than at its last
  // test: u was tested, its slot has not changed since, is not the max OT's
  // slot now or then, the max OT has not risen, and the free kinds have not
  // changed (local_search.h says why that suffices).
  bool moves_unchanged(int user) const {
    if (model_->has_trips()) return false;  // a move's score reads its vehicles' other trips too: never skipped
    const int slot = slot_of_[user];
    return slot >= 0 && unchanged_since(tested_[user], slot) && !free_kinds_changed_since(tested_[user].at);
  }
  // Given moves_unchanged(u): the move of u with partner v (v > 0) cannot
  // score better than at u's test either (v's slot, when it has one, has not
  // changed and is not the max OT's slot now or then).
  bool partner_unchanged(int user, int v) const {
    const int slot = slot_of_[v];
    return slot < 0 || unchanged_since(tested_[user], slot);
  }
  // Route elimination of the slot cannot score better than at its last
  // route test: the slot and every slot of the granular neighbours (nb) of
  // its users are unchanged for that test, and every such neighbour is routed.
  bool route_unchanged(int slot, const Neighbours& nb) const;

  // Every field equal, segments included (tests of the undo log); the stamps
  // are bookkeeping and not compared (a rollback restores the plan, and
  // stamps the restored slots as changed).
  bool identical_to(const SearchState& other) const;

  // The state stays consistent after apply/insert/unassign; this recomputes
  // every figure from scratch and throws InternalError on a mismatch (tests).
  void check_consistency() const;

 private:
  // best, or a route of its own on a free vehicle when allowed and better.
  Move consider_new_route(int user, bool allow_new_route, Move best) const;
  // Seats and size of new contents: all that choosing vehicles looks at.
  // core's seat rule in two parts: the seat kinds (packed, see SeatKinds)
  // and the fixed vehicles (SPEC §8 Locks). A slot's route holds only users
  // fixed to its own vehicle (its route fits that vehicle), so the users of
  // new contents that are fixed to a vehicle are all fixed to one exactly
  // when every part holding such a user names the same vehicle: `pin`.
  static constexpr int kNoPin = -1, kPinConflict = -2;
  struct Load {
    int size = 0;
    SeatKinds seats;
    int pin = kNoPin;  // the vehicle its fixed users need, or kNoPin, or kPinConflict (no vehicle)
    bool empty() const { return size == 0; }
  };
  friend Load operator+(Load x, const Load& y) {
    x.size += y.size;
    x.seats += y.seats;
    if (y.pin != kNoPin) add_pin(x, y.pin);
    return x;
  }
  static void add_pin(Load& l, int vehicle) {
    if (vehicle == kPinConflict || (l.pin != kNoPin && l.pin != vehicle)) {
      l.pin = kPinConflict;
    } else {
      l.pin = vehicle;
    }
  }
  // The load of users[i..j) of a slot, and of one user.
  Load piece_load(int slot, int i, int j) const {
    const Slot& s = slots_[slot];
    Load l{j - i, s.seats[j] - s.seats[i]};
    if (pins_ && s.pinned[j] > s.pinned[i]) l.pin = slot;
    return l;
  }
  Load user_load(int user) const {
    Load l{1, user_kinds_[user]};
    if (pins_ && instance().fixed_vehicle(user) >= 0) l.pin = instance().fixed_vehicle(user);
    return l;
  }
  void add_load(const RoutePlan& r, Load& l) const;
  bool junctions_allowed(const RoutePlan& r) const;  // may_follow at every junction of its parts
  // OT of new contents that keep their rules, on `vehicle` (its shift bounds a deviation-priced schedule).
  double cost_of(const RoutePlan& r, const RouteFigures& timing, int vehicle) const;
  // A day with shifts: the free vehicle (not `taken`) best by core's free-vehicle rule whose seats fit l and whose
  // shift keeps seg's timing; then `to` and `f` become its. Unchanged when there is none.
  void refit_to_shift(const Load& l, const RouteSegment& seg, int taken, int& to, RouteFigures& f) const;
  // Trip slots: whether a move's new contents keep their vehicles' chains when it writes two slots of one.
  bool two_trips_chain(const Plan& plan, const RouteSegment& a, int to_a, const RouteSegment& b, int to_b) const;
  double cost_lower_bound(const RoutePlan& r) const;
  bool provably_not_improving(const Plan& plan) const;
  bool fits(const Load& l, int slot) const {
    return l.empty() || (l.seats.fits(capacity_kinds_[slot]) && (l.pin == kNoPin || l.pin == slot));
  }
  int best_free_slot(const Load& l, int exclude) const;
  // Some free vehicle has the seats: one table lookup, without a branch on
  // the seats (see group_free_slots); a loop over the kinds of free vehicle
  // when one has more wheelchair seats than the table holds.
  bool fits_some_free(SeatKinds k) const {
    if (!free_fit_table_) [[unlikely]] {
      bool fits = false;
      for (const FreeGroup& g : free_groups_) fits |= k.fits(g.kinds);
      return fits;
    }
    const size_t past = most_normal_free_.size() - 1;  // its entry is -1
    return k.normal() <= most_normal_free_[std::min(static_cast<size_t>(k.wheelchair()), past)];
  }
  // choose_vehicles' three cases on the seat kinds alone (fixed vehicles
  // only take more away; an empty content takes no seats, so it fits
  // anything): keep both vehicles, swap them, or move a content that does
  // not fit its own vehicle to a free one (any free one here). Bitwise
  // rather than short-circuit: which of these hold is hard to predict.
  bool may_seat(SeatKinds new_a, SeatKinds cap_a, SeatKinds new_b, SeatKinds cap_b) const {
    const bool a_own = new_a.fits(cap_a), b_own = new_b.fits(cap_b);
    const bool swapped = new_a.fits(cap_b) & new_b.fits(cap_a);
    return (a_own & b_own) | swapped | ((a_own | fits_some_free(new_a)) & (b_own | fits_some_free(new_b)));
  }
  bool choose_vehicles(int from_a, const Load& a, int from_b, const Load& b, int& to_a, int& to_b) const;
  // A stored segment for users[i..j) of a slot (a prefix or a suffix), or
  // nullptr for a piece in the middle, which callers fold node by node.
  const Segment* stored_piece(int slot, int i, int j) const;
  // The core of the plan's route, folded part by part exactly as merge()
  // folds whole segments; false as soon as it is late (time warp only grows
  // while folding). Only after junctions_allowed(r): every arc it merges over
  // is then allowed.
  bool fold_core(const RoutePlan& r, RouteSegment& out) const;
  bool pairs_free(const RoutePlan& r) const;  // no incompatible pair across its parts
  struct FreeSlot {
    int slot = -1;
    SeatCount capacity;  // a copy, so that looking for a free vehicle reads one small array
    bool operator==(const FreeSlot&) const = default;
  };
  // Free slots grouped by seats. Vehicles of one group differ only by index
  // under core's free-vehicle rule, so the group's lowest free index is its
  // preferred member (the next one when that is excluded), and finding the
  // preferred free vehicle costs the number of distinct vehicle kinds, not
  // of free vehicles.
  struct FreeGroup {
    SeatCount capacity;
    SeatKinds kinds;              // of capacity
    int first = -1, second = -1;  // the group's two lowest free slots
  };
  struct Slot {
    std::vector<int> users;
    std::vector<Segment> prefix, suffix;  // prefix[p] = users[0..p], suffix[p] = users[p..]
    // seats[p]: taken by users[0..p) (so a piece is one subtraction: the first check of a move)
    std::vector<SeatKinds> seats;
    std::vector<int> pinned;    // pinned[p]: users[0..p) fixed to a vehicle (only on days with fixed vehicles)
    std::vector<double> edges;  // edges[p]: travel from users[p] to users[p + 1]
    double ot = 0;
    bool operator==(const Slot&) const = default;
  };
  struct Top {
    double ot = 0;
    int slot = -1;
    bool operator==(const Top&) const = default;
  };
  struct SavedSlot {
    int slot = -1;
    Slot content;  // as it was at the checkpoint
  };

  void set_slot(int slot, std::vector<int> users);
  // Trip slots: recomputes the bounds of the vehicle's slots from their contents, stamping the slots whose
  // bounds moved as changed (and the free kinds, when a free one's did: a new route there scores anew).
  void refresh_bounds(int vehicle);
  const RouteSegment& whole(int slot) const;  // the slot's route as one segment (empty: an empty segment)
  void remember(int slot);                    // saves the slot's content in the undo log before its first change
  void end_trial();
  void refresh_totals();
  double max_excluding(int s1, int s2) const;
  Move score_insertion(int user, int slot, int pos) const;

  const SegmentModel* model_;
  std::vector<Slot> slots_;
  std::vector<VehicleShift> bounds_;  // per slot, on a day of trip slots (bounds())
  std::vector<int> slot_of_, pos_of_;
  std::vector<int> unassigned_;
  std::vector<FreeSlot> free_slots_;               // empty slots, in index order
  std::vector<FreeGroup> free_groups_;             // free_slots_ by seats (see FreeGroup)
  static constexpr int64_t kMaxFreeFitTable = 64;  // wheelchair seats that fits_some_free's table covers
  bool free_fit_table_ = true;
  std::vector<int64_t> most_normal_free_{-1};     // fits_some_free's table (group_free_slots)
  std::vector<SeatKinds> filter_capacity_kinds_;  // exchange_may_seat's copy of capacity_kinds_ (set_seat_filter)
  static constexpr int64_t kMaxKind = (int64_t{1} << 31) - 1;  // the most seats of a kind SeatKinds holds
  void group_free_slots();
  // Core's free-vehicle rule (free_vehicle_preference, core/route_rules.h)
  // as a rank per slot, for its two cases: a load without wheelchair users
  // ([0]) and with some ([1]). Smaller is preferred.
  std::array<std::vector<int>, 2> free_rank_;
  std::vector<SeatCount> capacity_;        // per slot: the vehicle's seats (core's seats_fit compares them)
  std::vector<SeatKinds> capacity_kinds_;  // the same, packed: what fits() compares
  std::vector<SeatKinds> user_kinds_;      // per user: its seats, packed
  bool pins_ = false;                      // the day has users fixed to vehicles
  double prune_weight_ = 0;                // how much the objective weighs a cost: scales the rounding allowance
  mutable double sum_ot_ = 0;              // when not sum_stale_ (sum_ot() computes it when read)
  mutable bool sum_stale_ = true;
  std::vector<int> touched_;   // slots set since the last refresh_totals (one may be there twice)
  std::vector<char> is_free_;  // per slot: in free_slots_ (when free_known_)
  // is_free_ and top_ hold for every slot not in touched_; false after load(),
  // which empties slots without set_slot: refresh_totals then rebuilds both.
  bool free_known_ = false;
  std::array<Top, 3> top_{};  // the three largest OTs (enough for moves touching two slots)

  // Undo log (see checkpoint()). Entries [0, saved_count_) of saved_slots_
  // are in use; the rest keep their buffers for the next trial.
  bool logging_ = false;
  std::vector<char> saved_;  // per slot: in the log already
  std::vector<SavedSlot> saved_slots_;
  size_t saved_count_ = 0;
  std::vector<int> saved_unassigned_;
  std::vector<FreeSlot> saved_free_slots_;
  double saved_sum_ot_ = 0;
  bool saved_sum_stale_ = true;
  std::array<Top, 3> saved_top_{};

  // Stamps (see now()); the clock starts at 1 so that 0 means "never
  // tested". Not part of the undo log: a rollback is a change.
  uint64_t clock_ = 1;
  std::vector<uint64_t> slot_changed_;
  uint64_t free_kinds_changed_ = 1;
  std::vector<int> kind_of_slot_;        // index of the slot's seat kind among the fleet's distinct ones
  std::vector<uint8_t> free_kinds_;      // per kind: free slots of it, capped at 2
  std::vector<uint8_t> new_free_kinds_;  // scratch
  void note_free_kinds();                // recounts free_kinds_ from free_slots_, stamps a change
  // The slot is unchanged for a test t: tested, not changed since, not the
  // max OT's slot now or then, and the max OT has not risen.
  bool unchanged_since(const TestMark& t, int slot) const {
    return t.at > 0 && !slot_changed_since(slot, t.at) && slot != top_[0].slot && slot != t.max_slot &&
           max_ot() <= t.max_ot;
  }
  std::vector<TestMark> tested_;        // per user
  std::vector<TestMark> route_tested_;  // per slot
  uint64_t tests_owner_ = 0;
  std::vector<FreeSlot> new_free_slots_;  // refresh_totals' scratch (no allocation per change)
};

inline bool SearchState::exchange_may_seat(int a, int ia, int ja, int b, int ib, int jb) const {
  const Slot &sa = slots_[a], &sb = slots_[b];
  const SeatKinds out_a = sa.seats[ja] - sa.seats[ia], out_b = sb.seats[jb] - sb.seats[ib];
  return may_seat(sa.seats.back() - out_a + out_b, filter_capacity_kinds_[a], sb.seats.back() - out_b + out_a,
                  filter_capacity_kinds_[b]);
}

inline unsigned SearchState::string_exchanges_may_seat(int a, int i, int b, int j) const {
  const Slot &sa = slots_[a], &sb = slots_[b];
  const int ma = static_cast<int>(sa.users.size()), mb = static_cast<int>(sb.users.size());
  const SeatKinds cap_a = filter_capacity_kinds_[a], cap_b = filter_capacity_kinds_[b];
  const SeatKinds total_a = sa.seats.back(), total_b = sb.seats.back();
  std::array<SeatKinds, 3> out_a, out_b;  // the strings' seats (past the route's end: clamped, and masked below)
#pragma GCC unroll 3
  for (int len = 1; len <= 3; ++len) {
    out_a[len - 1] = sa.seats[std::min(i + len, ma)] - sa.seats[i];
    out_b[len - 1] = sb.seats[std::min(j + len, mb)] - sb.seats[j];
  }
  unsigned mask = 0;
#pragma GCC unroll 3
  for (int la = 1; la <= 3; ++la)
#pragma GCC unroll 3
    for (int lb = 1; lb <= 3; ++lb) {
      const bool fits =
          (i + la <= ma) & (j + lb <= mb) &
          may_seat(total_a - out_a[la - 1] + out_b[lb - 1], cap_a, total_b - out_b[lb - 1] + out_a[la - 1], cap_b);
      mask |= static_cast<unsigned>(fits) << (3 * (la - 1) + (lb - 1));
    }
  return mask;
}

}  // namespace nctd::search
