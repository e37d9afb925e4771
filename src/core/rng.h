#pragma once
// The project's one random number generator, with every helper's output
// defined by the code below rather than by a standard library: the C++
// standard fixes the engines (std::mt19937_64) but not the distributions or
// std::shuffle, so the same seed gave other instances and plans with another
// library. Nothing here is handed to std:: distributions or algorithms.
//
// Engine: xoshiro256** 1.0 (Blackman and Vigna, "Scrambled linear
// pseudorandom number generators", 2018/2021). 256 bits of state, period
// 2^256 - 1, passes BigCrush and PractRand; a few shifts, rotations and two
// multiplications per 64-bit output. Chosen over PCG64 (equally good) because
// it needs no 128-bit arithmetic and its reference code and test vectors are
// short and public. Seeding follows the authors' advice: the four state words
// are the first four outputs of SplitMix64 started at the seed, which never
// gives the all-zero state (the one state xoshiro must not be in).
//
// Helpers:
//   below(n), uniform_int(lo, hi): unbiased, by Lemire's multiply-and-reject
//     ("Fast random integer generation in an interval", 2019): the high word
//     of a 64x64-bit product, redrawing the rare low words that would bias it.
//   uniform01(), uniform_real(lo, hi): 53 random bits scaled to [0, 1).
//   normal(mean, sd): Marsaglia's polar method, both uniforms from
//     uniform01(), one variate per call (the second is dropped, so a call's
//     output does not depend on earlier calls); needs only std::log and
//     std::sqrt (sqrt is exactly rounded by IEEE 754; log is the C library's).
//   bernoulli(p), weighted_index(weights), shuffle(range): Fisher-Yates.
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <ranges>
#include <span>
#include <utility>

namespace nctd {

// One step of SplitMix64 (Steele, Lea and Flood 2014; Vigna's splitmix64.c):
// advances state by the golden-ratio increment and returns its finalised value.
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Well-spread, independent-looking seeds from (seed, k), e.g. the k-th
// regeneration attempt of an instance: the (k + 1)-th SplitMix64 output from
// state seed.
inline uint64_t derived_seed(uint64_t seed, uint64_t k) {
  uint64_t state = seed + 0x9e3779b97f4a7c15ULL * k;
  return splitmix64(state);
}

class Rng {
 public:
  explicit Rng(uint64_t seed);
  // The raw state, as the published test vectors give it (not all zero).
  static Rng from_state(uint64_t s0, uint64_t s1, uint64_t s2, uint64_t s3);

  uint64_t next();  // 64 random bits

  uint64_t below(uint64_t n);       // uniform in [0, n), n >= 1
  int uniform_int(int lo, int hi);  // uniform in [lo, hi], lo <= hi
  double uniform01();               // uniform in [0, 1), multiples of 2^-53
  double uniform_real(double lo, double hi) { return lo + (hi - lo) * uniform01(); }  // [lo, hi)
  double normal(double mean, double sd);
  bool bernoulli(double p) { return uniform01() < p; }
  // Index i with probability weights[i] / sum (weights >= 0, sum > 0): the
  // first i whose running sum exceeds uniform01() * sum; zero weights are
  // never picked.
  size_t weighted_index(std::span<const double> weights);

  // Fisher-Yates, from the back: every permutation equally likely.
  template <std::ranges::random_access_range R>
  void shuffle(R&& range) {
    auto first = std::ranges::begin(range);
    const auto n = static_cast<uint64_t>(std::ranges::distance(range));
    for (uint64_t i = n; i > 1; --i) {
      const uint64_t j = below(i);
      using std::swap;
      swap(first[static_cast<std::ptrdiff_t>(i - 1)], first[static_cast<std::ptrdiff_t>(j)]);
    }
  }

 private:
  Rng() = default;
  uint64_t s_[4] = {};
};

}  // namespace nctd
