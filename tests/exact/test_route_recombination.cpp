// Route recombination (exact/route_recombination.h): the best plan of the
// pooled routes at the incumbent's max OT, against the exhaustive optimum and
// the complete route pool; routes that break a rule are not pooled; which
// days it applies to; and the hgs method end to end with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/evaluator.h"
#include "exact/route_pool.h"
#include "exact/route_recombination.h"
#include "exact/set_partition.h"
#include "exact_fixtures.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "search/hgs.h"
#include "search/insertion.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {
using testing::random_day;

double total_ot(const Evaluation& ev) {
  double sum = 0;
  for (const RouteResult& r : ev.routes) sum += r.ot;
  return sum;
}

TEST(RouteRecombination, TheLeastTotalOtOfTheCompletePoolWithinTheIncumbentsMax) {
  // With every feasible route pooled, the answer has the least total OT of all plans whose routes stay within the
  // incumbent's max OT: so it is at least as good as the optimum whenever the optimum's max is no higher.
  int improved = 0, compared = 0;
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    const Instance day = random_day(seed, 6, 3);
    const Objective objective = Objective::of(day);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    const std::optional<Solution> start = search::construct_cheapest_insertion(day);
    if (!ex.best || !start) continue;
    StopToken none;
    const exact::RoutePool all = exact::enumerate_routes(day, objective, {}, none);
    exact::RouteRecombination rr(day, objective, 1);
    for (const exact::PoolRoute& r : all.routes) rr.add(r.order);
    for (const Route& r : start->routes) rr.add(r.users);
    ASSERT_EQ(rr.size(), all.routes.size()) << "seed " << seed;  // the start's routes are among them
    const Evaluation inc = evaluate(day, *start, objective), opt = evaluate(day, *ex.best, objective);
    StopToken stop({.time_limit_s = 30});
    const std::optional<Solution> plan = rr.solve(*start, stop);
    ++compared;
    if (!plan) {  // then nothing within the max beats the start's total: the optimum is not such a plan
      EXPECT_FALSE(opt.max_ot <= inc.max_ot + 1e-9 && total_ot(opt) < total_ot(inc) - 1e-6) << "seed " << seed;
      continue;
    }
    ++improved;
    const Evaluation ev = evaluate(day, *plan, objective);
    EXPECT_TRUE(ev.feasible) << "seed " << seed;
    EXPECT_LT(ev.objective, inc.objective) << "seed " << seed;
    EXPECT_LE(ev.max_ot, inc.max_ot + 1e-9) << "seed " << seed;
    EXPECT_GE(ev.objective, ex.objective - 1e-9) << "seed " << seed;
    if (opt.max_ot <= inc.max_ot + 1e-9) {
      EXPECT_LE(total_ot(ev), total_ot(opt) + 1e-6) << "seed " << seed;
    }
  }
  EXPECT_GE(compared, 8);
  EXPECT_GE(improved, 2);  // the insertion plan is not optimal on most of these days
}

// The least total OT of a plan of the pool's routes that the fleet can seat: every partition of the users
// into pooled routes, by brute force (the user of lowest index first).
double least_total_by_brute_force(const Instance& day, const exact::RoutePool& pool) {
  const exact::UserMask all = (exact::UserMask{1} << day.num_users()) - 1;
  double best = std::numeric_limits<double>::infinity();
  std::vector<SeatCount> needs;
  std::function<void(exact::UserMask, double)> extend = [&](exact::UserMask covered, double total) {
    if (covered == all) {
      if (exact::assign_vehicles(day, needs)) best = std::min(best, total);
      return;
    }
    if (static_cast<int>(needs.size()) == day.num_vehicles()) return;
    const exact::UserMask first = ~covered & (covered + 1);  // the lowest user not covered
    for (const exact::PoolRoute& r : pool.routes)
      if ((r.users & first) && !(r.users & covered)) {
        needs.push_back(r.seats);
        extend(covered | r.users, total + r.ot);
        needs.pop_back();
      }
  };
  extend(0, 0);
  return best;
}

TEST(RouteRecombination, WithoutAMaxTermTheLeastTotalOfTheWholePool) {
  // max = 0: the objective is the total alone, so no cap applies: started from the min-max optimum (whose
  // routes are balanced), the answer has the least total of every plan, longer routes included.
  Weights w;
  w.max = 0;
  const Objective total_only(w);
  int answered = 0;
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    const Instance day = random_day(seed, 6, 3);
    const testing::ExhaustiveResult ex = testing::solve_exhaustive(day);
    if (!ex.best) continue;
    StopToken none;
    const exact::RoutePool all = exact::enumerate_routes(day, total_only, {}, none);
    exact::RouteRecombination rr(day, total_only, 1);
    for (const exact::PoolRoute& r : all.routes) rr.add(r.order);
    StopToken stop({.time_limit_s = 30});
    const std::optional<Solution> plan = rr.solve(*ex.best, stop);
    const Evaluation got = evaluate(day, plan ? *plan : *ex.best, total_only);
    EXPECT_TRUE(got.feasible) << "seed " << seed;
    EXPECT_NEAR(total_ot(got), least_total_by_brute_force(day, all), 1e-6) << "seed " << seed;
    answered += plan.has_value();
  }
  EXPECT_GE(answered, 1);
}

TEST(RouteRecombination, PoolsEachUserSetOnceAndNoRouteThatBreaksARule) {
  const Instance day = testing::worked_example();
  const Objective objective = Objective::of(day);
  exact::RouteRecombination rr(day, objective, 1);
  rr.add({1, 2});
  rr.add({2, 1});  // the same set
  EXPECT_EQ(rr.size(), 1u);
  rr.add({});
  rr.add({1, 1});  // a user twice
  rr.add({0, 1});  // not a user
  EXPECT_EQ(rr.size(), 1u);
  // A route that breaks a rule on every vehicle: the pool ignores it, whatever the order.
  int broken = 0;
  std::vector<int> users;
  for (int u = 1; u <= day.num_users(); ++u) users.push_back(u);
  do {
    Solution one;
    bool keeps = false;
    for (int k = 0; k < day.num_vehicles() && !keeps; ++k) {
      one.routes = {Route(k, users)};
      const Evaluation ev = evaluate(day, one, objective);
      keeps = std::all_of(ev.violations.begin(), ev.violations.end(),
                          [](const Violation& v) { return v.kind == ViolationKind::Uncovered; });
    }
    if (keeps) continue;
    ++broken;
    const size_t before = rr.size();
    rr.add(users);
    EXPECT_EQ(rr.size(), before);
  } while (std::next_permutation(users.begin(), users.end()));
  EXPECT_GT(broken, 0);
}

TEST(RouteRecombination, AppliesToDaysOfAtMost64UsersWithoutFixedVehicles) {
  const Instance small = random_day(3, 20, 4);
  EXPECT_TRUE(exact::recombination_applies(small, Objective::of(small)));
  const Instance large = random_day(3, 65, 8);
  EXPECT_FALSE(exact::recombination_applies(large, Objective::of(large)));
  testing::RandomInstanceOptions ro;
  ro.users = 10;
  ro.vehicles = 3;
  InstanceSpec spec = testing::random_instance_spec(4, ro);
  spec.users[2].vehicle = spec.vehicles[1].id;
  const Instance fixed = io::build_instance(spec);
  EXPECT_FALSE(exact::recombination_applies(fixed, Objective::of(fixed)));
}

TEST(RouteRecombination, HgsWithItIsDeterministicPerSeedAndBudget) {
  const Instance day = io::load_instance(std::string(NCTD_SOURCE_DIR) + "/examples/maebashi-sim-20-0001.json");
  const Objective objective = Objective::of(day);
  ASSERT_TRUE(exact::recombination_applies(day, objective));
  auto run = [&](size_t* pooled) {
    auto pool = std::make_shared<exact::RouteRecombination>(day, objective, 4);
    search::PopulationSearchOptions opt;
    opt.seed = 4;
    opt.route_pool = pool;
    opt.recombine_after = 20;  // asked often
    StopToken stop({.max_iterations = 400});
    search::SearchResult r = search::solve_population_search(day, opt, stop);
    *pooled = pool->size();
    return r;
  };
  size_t pooled_a = 0, pooled_b = 0;
  const search::SearchResult a = run(&pooled_a), b = run(&pooled_b);
  ASSERT_TRUE(a.best && b.best);
  EXPECT_GT(pooled_a, 20u);
  EXPECT_EQ(pooled_a, pooled_b);
  EXPECT_EQ(a.best->routes, b.best->routes);
  EXPECT_TRUE(evaluate(day, *a.best).feasible);
}

}  // namespace
}  // namespace nctd
