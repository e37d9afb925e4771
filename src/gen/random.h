#pragma once
// Random helpers of the generators. The engine is std::mt19937_64 (its output
// is fixed by the C++ standard); the distributions are libstdc++'s, whose
// output the standard does not fix. We build with one standard library only
// (GCC/libstdc++), so a seed gives the same instance on every build here; a
// port to another library would change the instances (not their validity).
#include <cstdint>
#include <random>

namespace nctd::gen {

using Rng = std::mt19937_64;

inline int uniform_int(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
inline double uniform_real(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
inline double normal(Rng& rng, double mean, double sd) { return std::normal_distribution<double>(mean, sd)(rng); }

// SplitMix64 finaliser: well-spread, independent-looking seeds from (seed, k),
// e.g. the k-th regeneration attempt of an instance.
inline uint64_t derived_seed(uint64_t seed, uint64_t k) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace nctd::gen
