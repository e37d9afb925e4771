// The incompatible-pairs kernel (core/pairs.h): hand cases on the SPEC §3
// worked example with three pairs, the evaluator's report of them, then the
// partner-list answers (PairBoard, partner_masks) against the matrix answers
// on random instances.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/evaluator.h"
#include "core/pairs.h"
#include "core/rng.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd {
namespace {

constexpr int A = 1, B = 2, C = 3, D = 4;

// a-c, c-d (given as d, c) and b-d: c's partners are listed [a, d], d's [c, b].
Instance three_pairs() {
  InstanceSpec s = testing::worked_example_spec();
  s.incompatible = {{"a", "c"}, {"d", "c"}, {"b", "d"}};
  return io::build_instance(s);
}

using Positions = std::vector<std::pair<size_t, size_t>>;

Positions conflicts_of(const Instance& inst, const std::vector<int>& users) {
  Positions out;
  for_each_conflict(inst, users, [&](size_t p, size_t q) {
    out.emplace_back(p, q);
    return false;
  });
  return out;
}

TEST(Pairs, OnePair) {
  const Instance inst = three_pairs();
  EXPECT_TRUE(conflicts(inst, A, C));
  EXPECT_TRUE(conflicts(inst, C, A));  // symmetric
  EXPECT_TRUE(conflicts(inst, C, D));
  EXPECT_TRUE(conflicts(inst, D, B));
  EXPECT_FALSE(conflicts(inst, A, B));
  EXPECT_FALSE(conflicts(inst, A, D));
  EXPECT_FALSE(conflicts(inst, A, A));
  EXPECT_TRUE(has_partners(inst, A));
  EXPECT_EQ(partners(inst, C), (std::vector<int>{A, D}));
  EXPECT_EQ(partners(inst, D), (std::vector<int>{C, B}));
}

TEST(Pairs, UserAgainstAGroup) {
  const Instance inst = three_pairs();
  EXPECT_TRUE(conflicts(inst, C, std::vector<int>{B, A}));
  EXPECT_FALSE(conflicts(inst, B, std::vector<int>{A, C}));
  EXPECT_FALSE(conflicts(inst, A, std::vector<int>{}));
  EXPECT_FALSE(conflicts(inst, D, std::vector<int>{D, A}));  // itself is no partner
}

TEST(Pairs, PairsOfARouteInReportOrder) {
  const Instance inst = three_pairs();
  // a b c d: a-c at (0, 2), b-d at (1, 3), c-d at (2, 3); the outer position first.
  EXPECT_EQ(conflicts_of(inst, {A, B, C, D}), (Positions{{0, 2}, {1, 3}, {2, 3}}));
  // d c b a: d-c (0, 1), d-b (0, 2), c-a (1, 3).
  EXPECT_EQ(conflicts_of(inst, {D, C, B, A}), (Positions{{0, 1}, {0, 2}, {1, 3}}));
  EXPECT_EQ(conflicts_of(inst, {A, B}), Positions{});
  EXPECT_EQ(conflicts_of(inst, {}), Positions{});
  EXPECT_TRUE(has_conflict(inst, std::vector<int>{A, B, D}));  // b-d
  EXPECT_FALSE(has_conflict(inst, std::vector<int>{A, B}));
  EXPECT_FALSE(has_conflict(inst, std::vector<int>{C}));
  // Stopped at the first pair: one call, and the answer says so.
  int calls = 0;
  EXPECT_TRUE(for_each_conflict(inst, std::vector<int>{A, B, C, D}, [&](size_t, size_t) { return ++calls == 1; }));
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(for_each_conflict(inst, std::vector<int>{A, B}, [&](size_t, size_t) { return true; }));
}

TEST(Pairs, NumberingAndMasks) {
  const Instance inst = three_pairs();
  EXPECT_EQ(numbered_pairs(inst), (std::vector<std::pair<int, int>>{{A, C}, {B, D}, {C, D}}));
  const auto masks = partner_masks<uint64_t>(inst, [](int v) { return uint64_t{1} << (v - 1); });
  ASSERT_EQ(masks.size(), 5u);
  EXPECT_EQ(masks[0], 0u);
  EXPECT_EQ(masks[A], 0b0100u);  // c
  EXPECT_EQ(masks[B], 0b1000u);  // d
  EXPECT_EQ(masks[C], 0b1001u);  // a, d
  EXPECT_EQ(masks[D], 0b0110u);  // b, c
  // A pair given twice, once reversed, is one pair.
  InstanceSpec s = testing::worked_example_spec();
  s.incompatible = {{"a", "c"}, {"c", "a"}};
  EXPECT_EQ(numbered_pairs(io::build_instance(s)), (std::vector<std::pair<int, int>>{{A, C}}));
}

TEST(Pairs, BoardOfARouteBuiltUserByUser) {
  const Instance inst = three_pairs();
  PairBoard board(inst);
  for (int u = 0; u <= D; ++u) EXPECT_FALSE(board.blocked(u));
  board.add(C);
  EXPECT_TRUE(board.blocked(A));
  EXPECT_TRUE(board.blocked(D));
  EXPECT_FALSE(board.blocked(B));
  EXPECT_FALSE(board.blocked(C));  // c is on board, not its own partner
  board.add(B);
  EXPECT_EQ(board.blocked_marks(), (std::vector<char>{0, 1, 0, 0, 1}));
  board.clear();
  EXPECT_EQ(board.blocked_marks(), (std::vector<char>{0, 0, 0, 0, 0}));
}

// The evaluator reports each pair once, at the later user, in for_each_conflict's order.
TEST(Pairs, EvaluatorReportsEachPairOnce) {
  const Instance inst = three_pairs();
  Solution plan;
  plan.routes = {{1, {A, B, C, D}}};
  std::vector<std::pair<int, std::string>> found;
  for (const Violation& v : evaluate(inst, plan).violations)
    if (v.kind == ViolationKind::Incompatible) found.emplace_back(v.user, v.detail);
  EXPECT_EQ(found, (std::vector<std::pair<int, std::string>>{{C, "a and c must not ride together"},
                                                             {D, "b and d must not ride together"},
                                                             {D, "c and d must not ride together"}}));
  // route_feasible asks the same kernel: a c keeps every other rule on v2, and breaks a-c.
  EXPECT_TRUE(route_feasible(testing::worked_example(), 1, std::vector<int>{A, C}));
  EXPECT_FALSE(route_feasible(inst, 1, std::vector<int>{A, C}));
}

// The answers from the partner lists (PairBoard, partner_masks) agree with the
// matrix (conflicts) on random instances and random groups of users.
TEST(PairsProperty, ListsAgreeWithTheMatrix) {
  Rng rng(20261224);
  int blocked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    testing::RandomInstanceOptions opt;
    opt.users = rng.uniform_int(2, 30);
    opt.incompatible_pairs = rng.uniform_int(0, 40);
    const Instance inst = io::build_instance(testing::random_instance_spec(rng.next(), opt));
    const auto masks = partner_masks<uint64_t>(inst, [](int v) { return uint64_t{1} << (v - 1); });
    PairBoard board(inst);
    std::vector<int> group;
    uint64_t group_bits = 0;
    for (int u = 1; u <= inst.num_users(); ++u) {
      if (rng.uniform01() < 0.4) {
        group.push_back(u);
        group_bits |= uint64_t{1} << (u - 1);
        board.add(u);
      }
    }
    for (int u = 1; u <= inst.num_users(); ++u) {
      const bool matrix = conflicts(inst, u, group);
      EXPECT_EQ(board.blocked(u), matrix);
      EXPECT_EQ((masks[u] & group_bits) != 0, matrix);
      blocked += matrix;
    }
    bool any_pair = false;
    for (int u : group) any_pair = any_pair || conflicts(inst, u, group);
    EXPECT_EQ(has_conflict(inst, group), any_pair);
    EXPECT_EQ(conflicts_of(inst, group).empty(), !any_pair);
  }
  EXPECT_GT(blocked, 0);  // the trials did meet pairs
}

}  // namespace
}  // namespace nctd
