#pragma once
// Days and a small policy for the LibTorch tests (test_policy, test_rollout,
// test_reinforce).
#include <algorithm>

#include "core/instance.h"
#include "io/build_instance.h"
#include "learn/torch/policy.h"
#include "support/test_support.h"

namespace nctd::testing {

// A random day with a fleet of N/4 (at least 2), N/5 incompatible pairs, a horizon growing with N.
inline Instance random_policy_day(uint64_t seed, int users) {
  RandomInstanceOptions ro;
  ro.users = users;
  ro.vehicles = std::max(2, users / 4);
  ro.incompatible_pairs = std::max(1, users / 5);
  ro.horizon = 60 + 3 * users;
  return io::build_instance(random_instance_spec(seed, ro));
}

// d_h 32, 4 heads, 2 layers: fast enough for tests.
inline learn::PolicyConfig small_policy_config(int inc_width) {
  learn::PolicyConfig c;
  c.d_h = 32;
  c.heads = 4;
  c.layers = 2;
  c.ff_hidden = 64;
  c.inc_width = inc_width;
  return c;
}

}  // namespace nctd::testing
