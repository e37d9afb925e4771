// nctd::Rng: the engines against their published reference outputs, the
// helpers' ranges and (loosely, chi-square) their distributions, and
// determinism by seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

#include "core/rng.h"

namespace nctd {
namespace {

// Published with the reference splitmix64.c (the rand_xoshiro crate's test
// for SplitMix64 seeded with this state).
TEST(Rng, SplitMix64MatchesTheReferenceOutputs) {
  uint64_t state = 1477776061723855037ULL;
  const uint64_t expected[] = {1985237415132408290ULL, 2979275885539914483ULL, 13511426838097143398ULL,
                               8488337342461049707ULL, 15141737807933549159ULL};
  for (uint64_t e : expected) EXPECT_EQ(splitmix64(state), e);
}

TEST(Rng, DerivedSeedIsTheKthSplitMix64Output) {
  const uint64_t seed = 1477776061723855037ULL;
  EXPECT_EQ(derived_seed(seed, 0), 1985237415132408290ULL);
  EXPECT_EQ(derived_seed(seed, 1), 2979275885539914483ULL);
  EXPECT_EQ(derived_seed(seed, 2), 13511426838097143398ULL);
  EXPECT_NE(derived_seed(1, 0), derived_seed(2, 0));
}

// Published with the reference xoshiro256starstar.c from state {1, 2, 3, 4}
// (the rand_xoshiro crate's test); the first two are easy to check by hand:
// rotl(2 * 5, 7) * 9 = 11520, and the next state's second word is 0.
TEST(Rng, Xoshiro256StarStarMatchesTheReferenceOutputs) {
  Rng rng = Rng::from_state(1, 2, 3, 4);
  const uint64_t expected[] = {11520ULL,
                               0ULL,
                               1509978240ULL,
                               1215971899390074240ULL,
                               1216172134540287360ULL,
                               607988272756665600ULL,
                               16172922978634559625ULL,
                               8476171486693032832ULL,
                               10595114339597558777ULL,
                               2904607092377533576ULL};
  for (uint64_t e : expected) EXPECT_EQ(rng.next(), e);
}

// Seeding: the state is four SplitMix64 outputs of the seed. Values from an
// independent transcription of both reference algorithms (which reproduces
// the two published sequences above).
TEST(Rng, SeedingFromSplitMix64GivesAFixedStream) {
  Rng rng(42);
  const uint64_t expected[] = {1546998764402558742ULL, 6990951692964543102ULL, 12544586762248559009ULL,
                               17057574109182124193ULL};
  for (uint64_t e : expected) EXPECT_EQ(rng.next(), e);
  Rng a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

// Pearson's statistic of counts against equal expected counts.
double chi_square(const std::vector<long>& counts) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  const double expected = total / static_cast<double>(counts.size());
  double chi = 0;
  for (long c : counts) chi += (c - expected) * (c - expected) / expected;
  return chi;
}

TEST(Rng, UniformIntCoversItsRangeEvenly) {
  Rng rng(1);
  const int lo = -3, hi = 6;  // 10 values
  std::vector<long> counts(hi - lo + 1, 0);
  for (int i = 0; i < 100000; ++i) {
    const int x = rng.uniform_int(lo, hi);
    ASSERT_GE(x, lo);
    ASSERT_LE(x, hi);
    ++counts[x - lo];
  }
  for (long c : counts) EXPECT_GT(c, 0);
  // 9 degrees of freedom: 40 is exceeded with probability about 1e-5.
  EXPECT_LT(chi_square(counts), 40.0);
  EXPECT_EQ(rng.uniform_int(5, 5), 5);
  EXPECT_EQ(rng.below(1), 0u);
}

TEST(Rng, BelowStaysInRangeWhereRejectionIsFrequent) {
  // n just above 2^63: almost half of all 64-bit draws are rejected.
  Rng rng(2);
  const uint64_t n = (uint64_t{1} << 63) + 1;
  int upper_half = 0;
  for (int i = 0; i < 20000; ++i) {
    const uint64_t x = rng.below(n);
    ASSERT_LT(x, n);
    upper_half += x >= n / 2;
  }
  EXPECT_NEAR(upper_half, 10000, 500);
  // The full int range (2^32 values): both halves about equally often.
  std::vector<long> signs(2, 0);
  for (int i = 0; i < 10000; ++i) ++signs[rng.uniform_int(INT_MIN, INT_MAX) < 0 ? 0 : 1];
  EXPECT_LT(chi_square(signs), 20.0);
}

TEST(Rng, UniformRealIsInItsHalfOpenRangeWithTheRightMean) {
  Rng rng(3);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(u, std::ldexp(std::floor(std::ldexp(u, 53)), -53));  // a multiple of 2^-53
    const double x = rng.uniform_real(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.03);  // sd of the mean: 5 / sqrt(12 * 1e5) ~ 0.0046
}

TEST(Rng, NormalHasRoughlyTheRightMeanAndSd) {
  Rng rng(4);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  int within_one_sd = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(10.0, 2.0);
    sum += x;
    sum_sq += x * x;
    within_one_sd += std::fabs(x - 10.0) < 2.0;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 10.0, 0.03);  // sd of the mean ~ 0.0045
  EXPECT_NEAR(sd, 2.0, 0.02);
  EXPECT_NEAR(static_cast<double>(within_one_sd) / n, 0.6827, 0.01);
  Rng a(9), b(9);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(a.normal(0, 1), b.normal(0, 1));
}

TEST(Rng, ShuffleIsADeterministicAndEvenPermutation) {
  std::vector<int> base(50);
  std::iota(base.begin(), base.end(), 0);
  std::vector<int> a = base, b = base, c = base;
  Rng ra(5), rb(5), rc(6);
  ra.shuffle(a);
  rb.shuffle(b);
  rc.shuffle(c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, base);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, base);
  // All 6 orders of 3 elements about equally often.
  std::map<std::array<int, 3>, long> seen;
  Rng rng(7);
  for (int i = 0; i < 60000; ++i) {
    std::array<int, 3> x{0, 1, 2};
    rng.shuffle(x);
    ++seen[x];
  }
  ASSERT_EQ(seen.size(), 6u);
  std::vector<long> counts;
  for (const auto& [order, count] : seen) counts.push_back(count);
  EXPECT_LT(chi_square(counts), 30.0);  // 5 degrees of freedom
  std::vector<int> empty, one{4};
  rng.shuffle(empty);
  rng.shuffle(one);
  EXPECT_EQ(one, std::vector<int>{4});
}

TEST(Rng, WeightedIndexFollowsTheWeightsAndNeverPicksAZeroWeight) {
  Rng rng(8);
  const std::vector<double> weights{0.0, 1.0, 3.0, 0.0, 6.0};
  std::vector<long> counts(weights.size(), 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[rng.weighted_index(weights)];
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[3], 0);
  EXPECT_NEAR(counts[1] / double(n), 0.1, 0.01);
  EXPECT_NEAR(counts[2] / double(n), 0.3, 0.01);
  EXPECT_NEAR(counts[4] / double(n), 0.6, 0.01);
  const std::vector<double> single{0.0, 2.5};
  EXPECT_EQ(rng.weighted_index(single), 1u);
}

TEST(Rng, BernoulliFrequency) {
  Rng rng(10);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.bernoulli(0.25);
  EXPECT_NEAR(hits / 100000.0, 0.25, 0.01);
  EXPECT_FALSE(rng.bernoulli(0.0));
  EXPECT_TRUE(rng.bernoulli(1.0));
}

}  // namespace
}  // namespace nctd
