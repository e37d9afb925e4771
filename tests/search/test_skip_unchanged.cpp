// Skipping moves that cannot have become improving (local_search.h): after
// local searches have marked users and routes as tested, random changes
// (unassign, insert, any valid operator move, raising or lowering the max,
// emptying and filling vehicles, committed or rolled back) follow; then every
// move the local search would skip is scored anyway and must not be
// improving.
#include <gtest/gtest.h>

#include "io/build_instance.h"
#include "search/insertion.h"
#include "search/local_search.h"
#include "search/operators.h"
#include "search/search_state.h"
#include "support/full_scoring.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

struct Tally {
  long skipped_scored = 0;  // moves the local search would skip, scored here
  long skipped_valid = 0;   // of those, valid ones (not trivially non-improving)
  long routes = 0;          // route eliminations it would skip
  long routes_valid = 0;    // of those, valid ones
};

// Scores every move that moves_unchanged / partner_unchanged /
// route_unchanged would let the local search skip; none may be improving.
// (Fatal failures return from here; callers check HasFatalFailure.)
void expect_skipped_moves_not_improving(SearchState& s, LocalSearch& ls, const Neighbours& nb, Tally& tally) {
  const Instance& inst = s.instance();
  for (int u = 1; u <= inst.num_users(); ++u) {
    if (!s.moves_unchanged(u)) continue;
    for (const auto& op : ls.operators()) {
      if (op->per_route()) continue;
      for (int v : nb.of(u)) {
        if (!s.partner_unchanged(u, v)) continue;
        const Move m = testing::best_in_full(*op, s, u, v);
        ASSERT_FALSE(improves(op->evaluate(s, u, v)));
        ++tally.skipped_scored;
        tally.skipped_valid += m.valid;
        ASSERT_FALSE(improves(m)) << op->name() << " u " << u << " v " << v << " delta " << m.delta;
      }
      if (op->opens_routes() && s.has_free_slot()) {
        const Move m = testing::best_in_full(*op, s, u, 0);
        ASSERT_FALSE(improves(op->evaluate(s, u, 0)));
        ++tally.skipped_scored;
        tally.skipped_valid += m.valid;
        ASSERT_FALSE(improves(m)) << op->name() << " u " << u << " onto a free vehicle";
      }
    }
  }
  for (int k = 0; k < s.num_slots(); ++k) {
    if (s.size(k) == 0 || !s.route_unchanged(k, nb)) continue;
    for (const auto& op : ls.operators()) {
      if (!op->per_route()) continue;
      const Move m = op->evaluate(s, s.users(k).front(), 0);
      ++tally.routes;
      tally.routes_valid += m.valid;
      ASSERT_FALSE(improves(m)) << "route elimination of slot " << k;
    }
  }
}

// One random change; true when it changed the plan.
bool random_change(SearchState& s, LocalSearch& ls, Rng& rng) {
  const Instance& inst = s.instance();
  const int kind = rng.uniform_int(0, 3);
  const int u = rng.uniform_int(1, inst.num_users());
  if (kind == 0) {
    if (s.slot_of(u) < 0) return false;
    s.unassign(u);
    return true;
  }
  if (kind == 1) {
    if (s.unassigned().empty()) return false;
    const Move m = s.best_insertion_anywhere(s.unassigned()[u % s.unassigned().size()], true);
    if (!m.valid) return false;
    s.insert(m);
    return true;
  }
  // Any valid node move, improving or not (raises the max now and then).
  const auto& ops = ls.operators();
  Operator& op = *ops[rng.below(ops.size() - 1)];  // the last one is route elimination
  const int v = rng.uniform_int(0, inst.num_users());
  const Move m = testing::best_in_full(op, s, u, v);
  if (!m.valid) return false;
  op.apply(s, m);
  return true;
}

// Random changes between local searches on the days of `opt` (seeds 1..seeds).
Tally run_random_changes(const testing::RandomInstanceOptions& base, int seeds, Rng& rng) {
  Tally tally;
  for (int seed = 1; seed <= seeds; ++seed) {
    testing::RandomInstanceOptions opt = base;
    opt.users += seed % 6;
    opt.vehicles += seed % 4;
    const Instance inst = io::build_instance(testing::random_instance_spec(static_cast<uint64_t>(seed), opt));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    LocalSearch ls(nb);
    SearchState s(model);
    if (auto sol = construct_cheapest_insertion(inst)) {
      s.load(sol->routes);
    } else {
      s.load(testing::random_solution(inst, rng).routes);
    }
    ls.run(s, {}, [] { return false; });
    expect_skipped_moves_not_improving(s, ls, nb, tally);
    if (::testing::Test::HasFatalFailure()) return tally;
    for (int trial = 0; trial < 30; ++trial) {
      s.checkpoint();
      const int steps = rng.uniform_int(1, 4);
      std::vector<int> touched;
      for (int step = 0; step < steps; ++step) {
        random_change(s, ls, rng);
        touched.push_back(rng.uniform_int(1, inst.num_users()));
      }
      // A local search in the trial marks tests on contents that a rollback
      // may throw away.
      if (rng.bernoulli(0.5)) ls.run(s, touched, [] { return false; });
      expect_skipped_moves_not_improving(s, ls, nb, tally);
      if (rng.bernoulli(0.5)) {
        s.rollback();
      } else {
        s.commit();
      }
      expect_skipped_moves_not_improving(s, ls, nb, tally);
      if (::testing::Test::HasFatalFailure()) return tally;
      if (rng.bernoulli(0.3)) ls.run(s, {}, [] { return false; });
    }
  }
  return tally;
}

TEST(SkipUnchanged, SkippedMovesAreNotImproving) {
  Rng rng(17);
  testing::RandomInstanceOptions opt;
  opt.users = 12;
  opt.vehicles = 5;
  opt.incompatible_pairs = 3;
  opt.horizon = 80;
  const Tally tally = run_random_changes(opt, 25, rng);
  // Not vacuous: many skips, many of them valid moves, some routes.
  EXPECT_GT(tally.skipped_scored, 50000);
  EXPECT_GT(tally.skipped_valid, 10000);
  EXPECT_GT(tally.routes, 200);
}

// Many small vehicles: short routes, so that route elimination is often
// feasible and the routes it would skip are put to the test.
TEST(SkipUnchanged, SkippedRouteEliminationsAreNotImproving) {
  Rng rng(23);
  testing::RandomInstanceOptions opt;
  opt.users = 12;
  opt.vehicles = 9;
  opt.max_normal_seats = 2;
  opt.max_wheelchair_seats = 1;
  opt.horizon = 60;
  const Tally tally = run_random_changes(opt, 40, rng);
  EXPECT_GT(tally.routes, 1000);
  EXPECT_GT(tally.routes_valid, 100);
}

// The marks belong to one local search: another one (other neighbour lists)
// starts with none.
TEST(SkipUnchanged, AnotherLocalSearchStartsWithoutMarks) {
  testing::RandomInstanceOptions opt;
  opt.users = 12;
  opt.vehicles = 5;
  const Instance inst = io::build_instance(testing::random_instance_spec(3, opt));
  const SegmentModel model(inst);
  const Neighbours nb6(inst, 6), nb3(inst, 3);
  LocalSearch first(nb6), second(nb3);
  SearchState s(model);
  const auto start = construct_cheapest_insertion(inst);
  ASSERT_TRUE(start);
  s.load(start->routes);
  first.run(s, {}, [] { return false; });
  int marked = 0;
  for (int u = 1; u <= inst.num_users(); ++u) marked += s.moves_unchanged(u);
  ASSERT_GT(marked, 0);
  s.claim_tests(0);  // what second.run does first (0: no local search has this id)
  for (int u = 1; u <= inst.num_users(); ++u) EXPECT_FALSE(s.moves_unchanged(u)) << u;
  second.run(s, {}, [] { return false; });
}

}  // namespace
}  // namespace nctd
