// Second trips (docs/PROBLEM.md "Multi-trip") in the search: on tiny days whose fleet cannot serve everyone in
// one trip per vehicle, against the exhaustive solver of every partition, assignment and trip order.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/evaluator.h"
#include "io/build_instance.h"
#include "search/search.h"
#include "support/exhaustive.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::search;  // the layer under test

InstanceSpec tight_day(uint64_t seed, int max_trips) {
  testing::RandomInstanceOptions ro;
  ro.users = 4 + static_cast<int>(seed % 2);  // 4..5
  ro.vehicles = 1 + static_cast<int>(seed % 2);
  ro.max_normal_seats = 2;
  ro.max_wheelchair_seats = 1;
  ro.horizon = 120;
  ro.side_km = 6;
  InstanceSpec spec = testing::random_instance_spec(seed, ro);
  spec.params.max_trips = max_trips;
  spec.params.turnaround = 5;
  return spec;
}

TEST(TripSearch, MatchesTheExhaustiveOptimumOnTinyDaysOneTripCannotServe) {
  int needs_trips = 0, feasible = 0, optimal = 0, none = 0;
  double worst_gap = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const Instance one = io::build_instance(tight_day(seed, 1));
    const Instance day = io::build_instance(tight_day(seed, 2));
    const testing::ExhaustiveResult exact = testing::solve_exhaustive_trips(day);
    SearchOptions opt;
    opt.seed = seed;
    StopToken stop({.time_limit_s = 20, .max_iterations = 300});
    const SearchResult r = solve_search(day, opt, stop);
    ASSERT_EQ(r.best.has_value(), exact.best.has_value()) << "seed " << seed;
    if (!exact.best) {
      ++none;
      continue;
    }
    ++feasible;
    const bool one_trip_enough = testing::solve_exhaustive(one).best.has_value();
    needs_trips += !one_trip_enough;
    const Evaluation ev = evaluate(day, *r.best);
    ASSERT_TRUE(ev.feasible) << "seed " << seed;
    EXPECT_GE(ev.objective, exact.objective - 1e-9) << "seed " << seed << ": below the exhaustive optimum";
    const double gap = ev.objective / exact.objective - 1;
    worst_gap = std::max(worst_gap, gap);
    optimal += gap <= 1e-9;
  }
  std::printf(
      "trip days: %d feasible (%d need a second trip), %d without a plan; search optimal on %d, worst gap "
      "%.2f %%\n",
      feasible, needs_trips, none, optimal, 100 * worst_gap);
  EXPECT_GE(needs_trips, 10);
  EXPECT_GE(optimal, feasible * 9 / 10);
}

TEST(TripSearch, OneTripDaysAreSearchedAsBefore) {
  // max_trips 1 takes no trip slots: the same plan, bit for bit, as the day without the key.
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    InstanceSpec spec = tight_day(seed, 1);
    const Instance day = io::build_instance(spec);
    SearchOptions opt;
    StopToken a({.max_iterations = 50}), b({.max_iterations = 50});
    spec.params.turnaround = 12;  // read only with trips
    const Instance other = io::build_instance(spec);
    const SearchResult ra = solve_search(day, opt, a), rb = solve_search(other, opt, b);
    ASSERT_EQ(ra.best.has_value(), rb.best.has_value());
    if (ra.best) {
      EXPECT_EQ(ra.best->routes, rb.best->routes);
    }
  }
}

}  // namespace
}  // namespace nctd
