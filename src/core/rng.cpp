#include "core/rng.h"

#include <bit>
#include <cmath>

namespace nctd {

namespace {

__extension__ typedef unsigned __int128 Wide;  // GCC/Clang: the 128-bit product for below()

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t state = seed;
  for (uint64_t& word : s_) word = splitmix64(state);
}

Rng Rng::from_state(uint64_t s0, uint64_t s1, uint64_t s2, uint64_t s3) {
  Rng rng;
  rng.s_[0] = s0;
  rng.s_[1] = s1;
  rng.s_[2] = s2;
  rng.s_[3] = s3;
  return rng;
}

uint64_t Rng::next() {
  // Output: the ** scrambler of the second word; then the linear xoshiro step.
  const uint64_t out = std::rotl(s_[1] * 5, 7) * 9;
  const uint64_t shifted = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= shifted;
  s_[3] = std::rotl(s_[3], 45);
  return out;
}

uint64_t Rng::below(uint64_t n) {
  // x * n / 2^64 maps 64 random bits onto [0, n). The low word tells where
  // in its bucket x fell; the 2^64 mod n low words that make some buckets
  // one larger than others are redrawn (rarely: fewer than n in 2^64).
  Wide product = static_cast<Wide>(next()) * n;
  uint64_t low = static_cast<uint64_t>(product);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      product = static_cast<Wide>(next()) * n;
      low = static_cast<uint64_t>(product);
    }
  }
  return static_cast<uint64_t>(product >> 64);
}

int Rng::uniform_int(int lo, int hi) {
  const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<int64_t>(below(span)));
}

double Rng::uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal(double mean, double sd) {
  // A uniform point in the unit disc (without its centre), mapped to a
  // standard normal variate (Marsaglia and Bray 1964).
  double u = 0, v = 0, s = 0;
  do {
    u = 2 * uniform01() - 1;
    v = 2 * uniform01() - 1;
    s = u * u + v * v;
  } while (s >= 1 || s == 0);
  return mean + sd * u * std::sqrt(-2 * std::log(s) / s);
}

size_t Rng::weighted_index(std::span<const double> weights) {
  double total = 0;
  for (double w : weights) total += w;
  const double target = uniform01() * total;
  double running = 0;
  size_t last_positive = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0) continue;
    running += weights[i];
    last_positive = i;
    if (target < running) return i;
  }
  return last_positive;  // target rounded up to the total
}

}  // namespace nctd
