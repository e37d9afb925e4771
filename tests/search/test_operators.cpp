// Every operator's delta equals the evaluator's objective difference after
// applying the move, and applied moves keep every route feasible (property
// test over random instances and random (u, v) pairs).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "search/operators.h"
#include "search/search_state.h"
#include "support/full_scoring.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

double objective_of(const Instance& inst, const SearchState& s) {
  Solution sol;
  sol.routes = s.to_routes();
  return evaluate(inst, sol).objective;
}

// A random day of 14 users and 6 vehicles of mixed seats, one incompatible
// pair; every third day has users fixed to vehicles (SPEC §8 Locks), and
// big_wheelchair_vehicle gives one vehicle more wheelchair seats than
// SearchState::fits_some_free's table holds.
InstanceSpec mixed_fleet_day(uint64_t seed, Rng& rng, bool big_wheelchair_vehicle = false) {
  testing::RandomInstanceOptions opt;
  opt.users = 14;
  opt.vehicles = 6;
  opt.incompatible_pairs = 1;
  opt.horizon = 120;
  InstanceSpec spec = testing::random_instance_spec(seed, opt);
  if (big_wheelchair_vehicle) spec.vehicles[seed % opt.vehicles].wheelchair_seats = 70;
  if (seed % 3 == 0)
    for (int k = 0; k < 3; ++k) spec.users[rng.uniform_int(0, opt.users - 1)].vehicle = spec.vehicles[k % 2].id;
  return spec;
}

// Loads a random plan: cheapest insertion when it covers everybody, else the
// routes of a random split that happen to be feasible.
void load_random_plan(const Instance& inst, SearchState& s, Rng& rng) {
  if (auto sol = construct_cheapest_insertion(inst); sol && rng.bernoulli(0.5)) {
    s.load(sol->routes);
    return;
  }
  s.load(testing::random_solution(inst, rng).routes);
  // Put the left-over users back where they fit (exercises free vehicles).
  const std::vector<int> left = s.unassigned();
  for (int u : left)
    if (Move m = s.best_insertion_anywhere(u, true); m.valid) s.insert(m);
}

TEST(Operators, DeltaEqualsEvaluatorDifference) {
  Rng rng(11);
  std::map<std::string, int> applied;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 10;
    opt.vehicles = 5;
    opt.incompatible_pairs = 3;
    opt.horizon = 60;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    auto ops = make_operators(nb);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    auto user = [&] { return rng.uniform_int(1, inst.num_users()); };
    auto coin = [&] { return rng.uniform_int(0, 4); };
    for (int trial = 0; trial < 300; ++trial) {
      Operator& op = *ops[trial % ops.size()];
      const int u = user();
      int v = user();
      if (op.opens_routes() && coin() == 0) v = 0;
      const Move m = testing::best_in_full(op, s, u, v);  // improving or not
      if (!m.valid) continue;
      const double before = objective_of(inst, s);
      op.apply(s, m);
      const double after = objective_of(inst, s);
      ASSERT_NEAR(after - before, m.delta, 1e-9) << op.name() << " seed " << seed << " trial " << trial;
      ASSERT_NEAR(after, s.objective(), 1e-9);
      ASSERT_NO_THROW(s.check_consistency()) << op.name();
      ++applied[op.name()];
      // Occasionally ruin a little so that moves also see partial plans.
      if (coin() == 0) s.unassign(user());
      if (coin() == 0 && !s.unassigned().empty())
        if (Move ins = s.best_insertion_anywhere(s.unassigned().front(), true); ins.valid) {
          const double b = objective_of(inst, s);
          s.insert(ins);
          ASSERT_NEAR(objective_of(inst, s) - b, ins.delta, 1e-9) << "insertion";
        }
    }
    // Whatever the moves did, routes are feasible per the evaluator.
    Solution sol;
    sol.routes = s.to_routes();
    for (const Violation& v : evaluate(inst, sol).violations)
      EXPECT_TRUE(v.kind == ViolationKind::Uncovered) << to_string(v.kind) << ": " << v.detail;
  }
  // The test must not pass vacuously: every operator was applied many times.
  for (const char* name : {"relocate", "swap", "2-opt*", "or-opt", "cross", "route-elimination"})
    EXPECT_GT(applied[name], 20) << name;
}

// The local search's pruning (SearchState::score with improving_only) refuses
// a move only when its exact score is worse by more than kPruneMargin, and
// passes every other move with the same score: every variant of every plan
// operator on random states, under random weights (the total objective and a
// cost per vehicle included).
TEST(Operators, PruningRefusesOnlyMovesProvablyWorse) {
  Rng rng(23);
  long pruned = 0, passed = 0, improving = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 12;
    opt.vehicles = 6;
    opt.incompatible_pairs = 2;
    opt.horizon = 90;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    Weights w;
    w.travel = rng.uniform01() * 2;
    w.stay = rng.uniform01() * 2;
    w.mean = rng.uniform01() * 3;
    w.max = rng.uniform01() * 3;
    if (seed % 4 == 0) w.aggregate = Aggregate::Total;
    if (seed % 5 == 0) w.vehicle = rng.uniform01() * 30;
    if (w.travel + w.stay == 0 || w.mean + w.max == 0) w.travel = w.max = 1;
    const SegmentModel model(inst, Objective(w));
    const Neighbours nb(inst, 6);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    const auto all = make_operators(nb);
    std::vector<PlanOperator*> ops;  // those whose moves are plans (not route elimination)
    for (const auto& op : all)
      if (auto* plans = dynamic_cast<PlanOperator*>(op.get())) ops.push_back(plans);
    ASSERT_EQ(ops.size(), 5u);
    for (int trial = 0; trial < 400; ++trial) {
      PlanOperator& op = *ops[trial % ops.size()];
      const int u = rng.uniform_int(1, inst.num_users());
      const int v = rng.uniform_int(0, inst.num_users());
      for (int variant = 0; variant < op.variants(); ++variant) {
        Plan plan;
        if (!op.plan(s, u, v, variant, plan)) continue;
        const Move full = s.score(plan), local = s.score(plan, true);
        if (local.valid) {
          ++passed;
          ASSERT_TRUE(full.valid);
          ASSERT_EQ(local.delta, full.delta);
          ASSERT_EQ(local.balance, full.balance);
          ASSERT_EQ(local.to_a, full.to_a);
          ASSERT_EQ(local.to_b, full.to_b);
        } else if (full.valid) {
          ++pruned;
          ASSERT_GT(full.delta, SearchState::kPruneMargin) << op.name() << " seed " << seed << " trial " << trial;
        }
        improving += improves(full);
        if (improves(full)) {
          ASSERT_TRUE(local.valid) << op.name() << " seed " << seed;
        }
      }
      // Move on now and then, so that later trials see other plans.
      if (rng.bernoulli(0.2)) {
        const Move m = op.evaluate(s, u, v);
        if (m.valid) op.apply(s, m);
      }
    }
  }
  EXPECT_GT(pruned, 1000);
  EXPECT_GT(passed, 100);
  EXPECT_GT(improving, 20);
}

// SearchState::exchange_may_seat may refuse an exchange only when score()
// finds no vehicles for it: every plan exchanging those pieces (in either
// order inside the routes) then scores invalid. Random mixed fleets, some
// days with users fixed to vehicles, pieces of every length (empty ones
// included, so that routes empty or merge), a vehicle with many wheelchair
// seats on some days.
TEST(Operators, SeatFilterRefusesOnlyExchangesThatScoreInvalid) {
  Rng rng(31);
  long refused = 0, passed = 0, valid = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Instance inst = io::build_instance(mixed_fleet_day(seed, rng, seed % 4 == 0));
    const SegmentModel model(inst);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    for (int trial = 0; trial < 300; ++trial) {
      const int a = rng.uniform_int(0, s.num_slots() - 1), b = rng.uniform_int(0, s.num_slots() - 1);
      if (a == b || s.size(a) == 0 || s.size(b) == 0) continue;
      const int ia = rng.uniform_int(0, s.size(a)), ja = rng.uniform_int(ia, s.size(a));
      const int ib = rng.uniform_int(0, s.size(b)), jb = rng.uniform_int(ib, s.size(b));
      const bool may = s.exchange_may_seat(a, ia, ja, b, ib, jb);
      for (int order = 0; order < 2; ++order) {  // b's piece where a's was, or at a's end
        Plan p;
        p.from_a = a;
        p.from_b = b;
        if (order == 0) {
          p.a.piece(a, 0, ia), p.a.piece(b, ib, jb), p.a.piece(a, ja, s.size(a));
          p.b.piece(b, 0, ib), p.b.piece(a, ia, ja), p.b.piece(b, jb, s.size(b));
        } else {
          p.a.piece(a, 0, ia), p.a.piece(a, ja, s.size(a)), p.a.piece(b, ib, jb);
          p.b.piece(b, 0, ib), p.b.piece(b, jb, s.size(b)), p.b.piece(a, ia, ja);
        }
        const Move m = s.score(p);
        if (!may) {
          ++refused;
          ASSERT_FALSE(m.valid) << "seed " << seed << " trial " << trial;
        } else {
          ++passed;
          valid += m.valid;
        }
      }
      if (rng.bernoulli(0.1)) load_random_plan(inst, s, rng);
    }
  }
  EXPECT_GT(refused, 500);
  EXPECT_GT(passed, 500);
  EXPECT_GT(valid, 100);
}

// Each operator passes the seat filter the pieces its own variants exchange:
// every (u, v, variant) planned with the filter on and off. A variant the
// filter refuses must score invalid (else the operator gave the filter the
// wrong pieces and good moves were lost); a variant it lets through must be
// planned exactly as without it.
TEST(Operators, EachOperatorsSeatFilterRefusesOnlyItsInvalidVariants) {
  Rng rng(37);
  long refused = 0, kept = 0;
  std::map<std::string, long> refused_by;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const Instance inst = io::build_instance(mixed_fleet_day(seed, rng));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    const auto all = make_operators(nb);
    for (int trial = 0; trial < 200; ++trial) {
      const int u = rng.uniform_int(1, inst.num_users()), v = rng.uniform_int(0, inst.num_users());
      for (const auto& op : all) {
        auto* plans = dynamic_cast<PlanOperator*>(op.get());
        if (!plans) continue;
        for (int variant = 0; variant < plans->variants(); ++variant) {
          Plan with, without;
          s.set_seat_filter(false);
          const bool planned_without = plans->plan(s, u, v, variant, without);
          s.set_seat_filter(true);
          const bool planned_with = plans->plan(s, u, v, variant, with);
          if (planned_with) {
            ASSERT_TRUE(planned_without);
            ASSERT_EQ(with.from_a, without.from_a);
            ASSERT_EQ(with.from_b, without.from_b);
            ASSERT_EQ(with.a.count, without.a.count);
            ASSERT_EQ(with.b.count, without.b.count);
            for (int p = 0; p < with.a.count; ++p) ASSERT_TRUE(with.a.parts[p] == without.a.parts[p]);
            for (int p = 0; p < with.b.count; ++p) ASSERT_TRUE(with.b.parts[p] == without.b.parts[p]);
            ++kept;
          } else if (planned_without) {
            ++refused;
            ++refused_by[plans->name()];
            ASSERT_FALSE(s.score(without).valid) << plans->name() << " variant " << variant << " seed " << seed;
          }
        }
      }
      if (rng.bernoulli(0.1)) load_random_plan(inst, s, rng);
    }
  }
  EXPECT_GT(refused, 500);
  EXPECT_GT(kept, 500);
  for (const char* name : {"relocate", "swap", "2-opt*", "or-opt", "cross"})
    EXPECT_GT(refused_by[name], 10) << name;  // every operator's filter was exercised
}

// The seat filter of cross's nine string exchanges at once
// (string_exchanges_may_seat) is exchange_may_seat of each, and says no for
// strings past a route's end: the mask's bits, clamping and lengths. (Both
// share may_seat and fits_some_free; the tests above check the rule against
// score(), and check_consistency fits_some_free against core's rule.)
TEST(Operators, StringExchangeSeatMaskIsTheSeatFilterOfEachExchange) {
  Rng rng(41);
  long seated = 0, refused = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Instance inst = io::build_instance(mixed_fleet_day(seed, rng, seed % 4 == 0));
    const SegmentModel model(inst);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    for (int trial = 0; trial < 300; ++trial) {
      const int a = rng.uniform_int(0, s.num_slots() - 1), b = rng.uniform_int(0, s.num_slots() - 1);
      if (a == b || s.size(a) == 0 || s.size(b) == 0) continue;
      const int i = rng.uniform_int(0, s.size(a) - 1), j = rng.uniform_int(0, s.size(b) - 1);
      const unsigned mask = s.string_exchanges_may_seat(a, i, b, j);
      for (int la = 1; la <= 3; ++la)
        for (int lb = 1; lb <= 3; ++lb) {
          const bool bit = (mask >> (3 * (la - 1) + (lb - 1))) & 1u;
          const bool within = i + la <= s.size(a) && j + lb <= s.size(b);
          const bool expected = within && s.exchange_may_seat(a, i, i + la, b, j, j + lb);
          ASSERT_EQ(bit, expected) << "seed " << seed << " trial " << trial << " la " << la << " lb " << lb;
          (bit ? seated : refused) += within;
        }
      if (rng.bernoulli(0.1)) load_random_plan(inst, s, rng);
    }
  }
  EXPECT_GT(seated, 500);
  EXPECT_GT(refused, 500);
}

// An operator's evaluate is the best of its variants as plan() builds them
// and score() prices them for the local search, with the filter on and off.
// It guards the operators with an evaluate of their own (cross: the seat
// filter of all variants at once); for the others it repeats
// evaluate_variants' loop.
TEST(Operators, EvaluateIsTheBestPlannedVariant) {
  Rng rng(43);
  long valid = 0;
  std::map<std::string, long> valid_by;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const Instance inst = io::build_instance(mixed_fleet_day(seed, rng));
    const SegmentModel model(inst);
    const Neighbours nb(inst, 6);
    SearchState s(model);
    load_random_plan(inst, s, rng);
    const auto all = make_operators(nb);
    for (int trial = 0; trial < 300; ++trial) {
      const int u = rng.uniform_int(1, inst.num_users()), v = rng.uniform_int(0, inst.num_users());
      s.set_seat_filter(trial % 5 != 0);
      for (const auto& op : all) {
        auto* plans = dynamic_cast<PlanOperator*>(op.get());
        if (!plans) continue;
        Move best;
        for (int variant = 0; variant < plans->variants(); ++variant) {
          Plan p;
          if (!plans->plan(s, u, v, variant, p)) continue;
          Move m = s.score(p, true);
          m.u = u, m.v = v, m.variant = variant;
          if (better(m, best)) best = m;
        }
        const Move got = plans->evaluate(s, u, v);
        ASSERT_EQ(got.valid, best.valid) << plans->name() << " seed " << seed << " trial " << trial;
        if (!best.valid) continue;
        ++valid;
        ++valid_by[plans->name()];
        ASSERT_EQ(got.variant, best.variant) << plans->name();
        ASSERT_EQ(got.delta, best.delta) << plans->name();
        ASSERT_EQ(got.balance, best.balance) << plans->name();
        ASSERT_EQ(got.to_a, best.to_a) << plans->name();
        ASSERT_EQ(got.to_b, best.to_b) << plans->name();
      }
      if (rng.bernoulli(0.1)) load_random_plan(inst, s, rng);
    }
    s.set_seat_filter(true);
  }
  EXPECT_GT(valid, 500);
  for (const char* name : {"relocate", "swap", "2-opt*", "or-opt", "cross"}) EXPECT_GT(valid_by[name], 20) << name;
}

}  // namespace
}  // namespace nctd
