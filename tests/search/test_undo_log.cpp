// The search state's undo log: random sequences of changes (unassign, insert,
// operator moves, route elimination) followed by rollback give back exactly
// the state at the checkpoint (users, positions, segments, OT, sums, top-3,
// free slots, the order of the unassigned list); followed by commit they give
// exactly the state that the same changes make without a log. Snapshots
// restore exactly the state they were taken from.
#include <gtest/gtest.h>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "search/operators.h"
#include "search/search_state.h"
#include "search/trip_slots.h"
#include "support/full_scoring.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

// One random change, drawn from rng and applied to every state in `states`
// (all equal before, so all equal after).
struct Change {
  int kind = 0;  // 0 unassign, 1 insert, 2.. operator kind - 2
  int u = 0, v = 0;
};

Change draw_change(const Instance& inst, int num_ops, Rng& rng) {
  Change c;
  c.kind = rng.uniform_int(0, 1 + num_ops);
  c.u = rng.uniform_int(1, inst.num_users());
  c.v = rng.uniform_int(0, inst.num_users());  // 0: onto a free vehicle
  return c;
}

// Applies c to s; true when it changed something.
bool apply_change(SearchState& s, const std::vector<std::unique_ptr<Operator>>& ops, const Change& c) {
  if (c.kind == 0) {
    if (s.slot_of(c.u) < 0) return false;
    s.unassign(c.u);
    return true;
  }
  if (c.kind == 1) {
    if (s.unassigned().empty()) return false;
    // The user at a drawn place of the list, so that insertions also take
    // users from the middle of it (its order matters).
    const int u = s.unassigned()[c.u % s.unassigned().size()];
    const Move m = s.best_insertion_anywhere(u, true);
    if (!m.valid) return false;
    s.insert(m);
    return true;
  }
  Operator& op = *ops[c.kind - 2];
  const int u = op.per_route() && s.slot_of(c.u) >= 0 ? s.users(s.slot_of(c.u)).front() : c.u;
  const Move m = testing::best_in_full(op, s, u, c.v);
  if (!m.valid) return false;  // any valid move, improving or not
  op.apply(s, m);
  return true;
}

void load_random_plan(const Instance& inst, SearchState& s, Rng& rng) {
  if (auto sol = construct_cheapest_insertion(inst); sol && rng.bernoulli(0.5)) {
    s.load(sol->routes);
  } else {
    s.load(testing::random_solution(inst, rng).routes);
  }
}

TEST(UndoLog, RollbackRestoresExactlyAndCommitKeepsTheChanges) {
  Rng rng(7);
  int rollbacks = 0, commits = 0, changes = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 8 + static_cast<int>(seed % 10);
    opt.vehicles = 3 + static_cast<int>(seed % 5);
    opt.incompatible_pairs = 3;
    opt.horizon = 60;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    const auto ops = make_operators(nb);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    SearchState without_log = s;  // gets the same changes, never logged
    for (int trial = 0; trial < 40; ++trial) {
      const SearchState at_checkpoint = s;
      s.checkpoint();
      ASSERT_TRUE(s.in_trial());
      const int steps = rng.uniform_int(1, 25);
      for (int step = 0; step < steps; ++step) {
        const Change c = draw_change(inst, static_cast<int>(ops.size()), rng);
        const bool changed = apply_change(s, ops, c);
        ASSERT_EQ(apply_change(without_log, ops, c), changed);
        changes += changed;
        ASSERT_NO_THROW(s.check_consistency()) << "seed " << seed << " trial " << trial << " step " << step;
      }
      if (rng.bernoulli(0.5)) {
        s.rollback();
        ASSERT_TRUE(s.identical_to(at_checkpoint)) << "rollback, seed " << seed << " trial " << trial;
        without_log = at_checkpoint;
        ++rollbacks;
      } else {
        s.commit();
        ASSERT_TRUE(s.identical_to(without_log)) << "commit, seed " << seed << " trial " << trial;
        ++commits;
      }
      ASSERT_FALSE(s.in_trial());
      ASSERT_NO_THROW(s.check_consistency());
    }
  }
  // The sequences did change the plans (not a vacuous rollback).
  EXPECT_GT(rollbacks, 100);
  EXPECT_GT(commits, 100);
  EXPECT_GT(changes, 2000);
}

TEST(UndoLog, RollbackAfterNoChangeAndChangesOutsideATrial) {
  const Instance inst = testing::worked_example();
  const SegmentModel model(inst);
  SearchState s(model);
  s.load({{0, {1, 2}}, {1, {3, 4}}});
  const SearchState before = s;
  s.checkpoint();
  s.rollback();
  EXPECT_TRUE(s.identical_to(before));
  s.rollback();  // no open trial: nothing to undo
  EXPECT_TRUE(s.identical_to(before));
  s.unassign(4);  // not recorded
  s.rollback();
  EXPECT_FALSE(s.identical_to(before));
  EXPECT_EQ(s.slot_of(4), -1);
}

TEST(UndoLog, RollbackRestoresTheOrderOfTheUnassignedList) {
  const Instance inst = testing::worked_example();
  const SegmentModel model(inst);
  SearchState s(model);
  s.load({{0, {1, 2}}});
  ASSERT_EQ(s.unassigned(), (std::vector<int>{3, 4}));
  s.unassign(1);  // outside a trial: the list is now 3, 4, 1
  const std::vector<int> order = s.unassigned();
  ASSERT_EQ(order, (std::vector<int>{3, 4, 1}));
  s.checkpoint();
  s.insert(s.best_insertion_anywhere(4, true));
  s.unassign(2);
  s.rollback();
  EXPECT_EQ(s.unassigned(), order);
  EXPECT_NO_THROW(s.check_consistency());
}

// On a day of trip slots (docs/PROBLEM.md "Multi-trip") every change also keeps each vehicle's chain of trips
// (check_consistency: the bounds are the contents' own, and every chain keeps the turnaround), and the log
// restores the bounds with the contents; every plan read back on the day as given passes the evaluator.
TEST(UndoLog, TripSlotsKeepTheirChainsThroughChangesAndRollbacks) {
  Rng rng(11);
  int changes = 0, second_trips = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 8 + static_cast<int>(seed % 8);
    opt.vehicles = 1 + static_cast<int>(seed % 3);
    opt.max_normal_seats = 2;
    opt.horizon = 150;
    InstanceSpec spec = testing::random_instance_spec(seed, opt);
    spec.params.max_trips = 2 + static_cast<int>(seed % 2);
    spec.params.turnaround = 5;
    const Instance day = io::build_instance(spec);
    const Instance slots = trip_slots_day(day);
    const SegmentModel model(slots, Objective::of(slots), trip_layout(day));
    const Neighbours nb(slots, 6);
    const auto ops = make_operators(nb);
    SearchState s(model);
    s.load({});
    for (int trial = 0; trial < 30; ++trial) {
      const SearchState at_checkpoint = s;
      s.checkpoint();
      const int steps = rng.uniform_int(1, 20);
      for (int step = 0; step < steps; ++step) {
        const Change c = draw_change(slots, static_cast<int>(ops.size()), rng);
        changes += apply_change(s, ops, c);
        ASSERT_NO_THROW(s.check_consistency()) << "seed " << seed << " trial " << trial << " step " << step;
      }
      if (rng.bernoulli(0.5)) {
        s.rollback();
        ASSERT_TRUE(s.identical_to(at_checkpoint)) << "rollback, seed " << seed << " trial " << trial;
      } else {
        s.commit();
      }
      Solution plan;
      plan.routes = day_routes(trip_layout(day), s.to_routes());
      const Evaluation ev = evaluate(day, plan);
      for (const Violation& v : ev.violations)
        ASSERT_EQ(v.kind, ViolationKind::Uncovered) << "seed " << seed << ": " << v.detail;
      for (const RouteResult& r : ev.routes) second_trips += r.trip > 1;
    }
  }
  EXPECT_GT(changes, 500);
  EXPECT_GT(second_trips, 100);  // the chains were exercised, not only first trips
}

TEST(UndoLog, SnapshotRestoresExactly) {
  Rng rng(3);
  for (uint64_t seed = 1; seed <= 15; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 12;
    opt.vehicles = 5;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    const auto ops = make_operators(nb);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    for (int i = 0; i < 5; ++i) apply_change(s, ops, draw_change(inst, static_cast<int>(ops.size()), rng));
    const SearchState taken = s;
    const SearchState::Snapshot snap = s.snapshot();
    int changed = 0;
    for (int i = 0; i < 30; ++i) changed += apply_change(s, ops, draw_change(inst, static_cast<int>(ops.size()), rng));
    ASSERT_GT(changed, 0);
    s.restore(snap);
    EXPECT_TRUE(s.identical_to(taken)) << "seed " << seed;
    EXPECT_NO_THROW(s.check_consistency());
  }
}

}  // namespace
}  // namespace nctd
