// Segments against the evaluator: hand-computed routes of the SPEC §3 worked
// example, then a property test over random sequences and random merge trees.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/segment.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

void expect_matches_core(const Instance& inst, const SegmentModel& model, const Segment& seg,
                         const std::vector<int>& users) {
  const RouteSchedule s = min_wait_schedule(inst, users);
  const RouteFigures f = model.figures(seg);
  // Feasibility apart from capacity: route_feasible on a vehicle with room.
  bool core_ok = s.window_excess <= 1e-6;
  double deadline = 1e300;
  for (int u : users) deadline = std::min(deadline, inst.arrive_by(u) - inst.params().beta);
  core_ok = core_ok && s.return_time <= deadline + 1e-6;
  for (size_t p = 1; p < users.size(); ++p) core_ok = core_ok && inst.arc_allowed(users[p - 1], users[p]);
  for (size_t p = 0; p < users.size(); ++p)
    for (size_t q = p + 1; q < users.size(); ++q) core_ok = core_ok && !inst.incompatible(users[p], users[q]);
  ASSERT_EQ(model.feasible(seg), core_ok);
  EXPECT_NEAR(f.travel, s.travel, 1e-9);
  EXPECT_EQ(seg.time_warp <= 1e-6, s.window_excess <= 1e-6);
  if (s.window_excess <= 1e-6) {  // the schedule's figures are defined for on-time routes
    EXPECT_NEAR(f.stay, s.stay, 1e-9);
    EXPECT_NEAR(f.ot, operating_time(Objective::of(inst), s), 1e-9);
    EXPECT_NEAR(f.return_time, s.return_time, 1e-9);
  }
  int wheel = 0, normal = 0;
  for (int u : users) (inst.wheelchair(u) ? wheel : normal) += inst.seats(u);
  EXPECT_EQ(seg.seats.wheelchair, wheel);
  EXPECT_EQ(seg.seats.normal, normal);
  EXPECT_EQ(seg.size, static_cast<int>(users.size()));
}

TEST(Segment, WorkedExampleRoutes) {
  const Instance inst = testing::worked_example();
  const SegmentModel model(inst);
  // v1: a -> b: travel 17, stay 5, OT 15.8, return 08:11.
  const RouteFigures v1 = model.figures(model.of(std::vector<int>{1, 2}));
  EXPECT_TRUE(v1.timing_feasible);
  EXPECT_NEAR(v1.travel, 17, 1e-9);
  EXPECT_NEAR(v1.stay, 5, 1e-9);
  EXPECT_NEAR(v1.ot, 15.8, 1e-9);
  EXPECT_NEAR(v1.return_time, 491, 1e-9);
  // v2: c -> d: 8 min waiting before d; stay 11, travel 21, OT 20, return 08:41.
  const Segment cd = model.merge(model.node(3), model.node(4));
  const RouteFigures v2 = model.figures(cd);
  EXPECT_TRUE(v2.timing_feasible);
  EXPECT_NEAR(v2.stay, 11, 1e-9);
  EXPECT_NEAR(v2.travel, 21, 1e-9);
  EXPECT_NEAR(v2.ot, 20, 1e-9);
  EXPECT_NEAR(v2.return_time, 521, 1e-9);
  // d before a cannot be on time (a's window closes at 08:10).
  EXPECT_FALSE(model.feasible(model.of(std::vector<int>{4, 1})));
}

TEST(Segment, IncompatibilityAndVisitingRestriction) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.incompatible = {{"a", "c"}};
  spec.users[3].pickup = 560;  // d: 08:40 -> 09:20, too far from c for c -> d
  spec.users[3].arrive_by = 600;
  const Instance inst = io::build_instance(spec);
  const SegmentModel model(inst);
  const Segment ac = model.merge(model.node(1), model.node(3));
  EXPECT_EQ(ac.conflicts, 1);
  EXPECT_FALSE(model.feasible(ac));
  EXPECT_EQ(model.merge(model.node(2), model.node(3)).conflicts, 0);
  EXPECT_FALSE(inst.arc_allowed(3, 4));
  EXPECT_EQ(model.merge(model.node(3), model.node(4)).forbidden_arcs, 1);
}

// Random sequences merged along random split points equal the evaluator.
TEST(Segment, PropertyMergeTreesMatchEvaluator) {
  std::mt19937_64 rng(7);
  int feasible_seen = 0, infeasible_seen = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 8;
    opt.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<int> users(inst.num_users());
      for (int i = 0; i < inst.num_users(); ++i) users[i] = i + 1;
      std::shuffle(users.begin(), users.end(), rng);
      users.resize(std::uniform_int_distribution<size_t>(1, 5)(rng));
      // Merge as (prefix) + (middle) + (suffix) at random cut points: the
      // association order must not matter.
      const size_t i = std::uniform_int_distribution<size_t>(0, users.size())(rng);
      const size_t j = std::uniform_int_distribution<size_t>(i, users.size())(rng);
      const Segment pre = model.of(users.data(), i);
      const Segment mid = model.of(users.data() + i, j - i);
      const Segment suf = model.of(users.data() + j, users.size() - j);
      const Segment left = model.merge(model.merge(pre, mid), suf);
      const Segment right = model.merge(pre, model.merge(mid, suf));
      expect_matches_core(inst, model, left, users);
      expect_matches_core(inst, model, right, users);
      (model.feasible(left) ? feasible_seen : infeasible_seen)++;
    }
  }
  // The property test must exercise both outcomes.
  EXPECT_GT(feasible_seen, 100);
  EXPECT_GT(infeasible_seen, 100);
}

// may_follow is a necessary condition: a sequence with a pair that may not
// follow is infeasible, whatever surrounds the pair; merge_core is the core
// of merge to the bit.
TEST(Segment, MayFollowIsNecessaryAndMergeCoreIsMergesCore) {
  std::mt19937_64 rng(5);
  int forbidden_pairs = 0, allowed_pairs = 0, sequences_with_forbidden = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 12;
    opt.horizon = 60;
    opt.incompatible_pairs = 3;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    for (int x = 1; x <= inst.num_users(); ++x)
      for (int y = 1; y <= inst.num_users(); ++y) {
        if (x == y) continue;
        const bool alone = model.feasible(model.merge(model.node(x), model.node(y)));
        EXPECT_TRUE(model.may_follow(x, y) || !alone) << x << "->" << y;  // never filters a feasible pair
        (model.may_follow(x, y) ? allowed_pairs : forbidden_pairs)++;
      }
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<int> users(inst.num_users());
      for (int i = 0; i < inst.num_users(); ++i) users[i] = i + 1;
      std::shuffle(users.begin(), users.end(), rng);
      users.resize(std::uniform_int_distribution<size_t>(2, 6)(rng));
      bool forbidden = false;
      for (size_t p = 1; p < users.size(); ++p) forbidden = forbidden || !model.may_follow(users[p - 1], users[p]);
      Segment seg;
      RouteSegment core;
      for (int u : users) {
        seg = model.merge(seg, model.node(u));
        core = model.merge_core(core, model.node(u));
      }
      EXPECT_EQ(static_cast<const RouteSegment&>(seg), core);
      if (forbidden) {
        ++sequences_with_forbidden;
        EXPECT_FALSE(model.feasible(seg));
      }
    }
  }
  EXPECT_GT(forbidden_pairs, 500);
  EXPECT_GT(allowed_pairs, 500);
  EXPECT_GT(sequences_with_forbidden, 1000);
}

// One kernel: the search's segments are core's RouteSegment to the bit (same
// fold, same order of operations), and its figures are core's route_figures,
// for any sequence, on time or not.
TEST(Segment, IsCoresRouteSegmentToTheBit) {
  std::mt19937_64 rng(3);
  int checked = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 10;
    opt.horizon = 90;
    opt.incompatible_pairs = 2;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const Objective objective = Objective::of(inst);
    const SegmentModel model(inst, objective);
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<int> users(inst.num_users());
      for (int i = 0; i < inst.num_users(); ++i) users[i] = i + 1;
      std::shuffle(users.begin(), users.end(), rng);
      users.resize(std::uniform_int_distribution<size_t>(1, 6)(rng));
      const RouteSegment core = segment_of(inst, users);
      const Segment seg = model.of(users);
      EXPECT_EQ(static_cast<const RouteSegment&>(seg), core);
      const RouteFigures a = model.figures(seg), b = route_figures(inst, objective, core);
      EXPECT_EQ(a.travel, b.travel);
      EXPECT_EQ(a.stay, b.stay);
      EXPECT_EQ(a.ot, b.ot);
      EXPECT_EQ(a.return_time, b.return_time);
      EXPECT_EQ(a.deadline, b.deadline);
      EXPECT_EQ(a.timing_feasible, b.timing_feasible);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1500);
}

}  // namespace
}  // namespace nctd
