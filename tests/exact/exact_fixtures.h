#pragma once
// Days for the exact method's tests (test_exact, test_column_generation).
#include <cmath>
#include <vector>

#include "core/instance.h"
#include "core/rng.h"
#include "io/build_instance.h"
#include "support/test_support.h"

namespace nctd::testing {

inline Instance random_day(uint64_t seed, int users, int vehicles) {
  testing::RandomInstanceOptions ro;
  ro.users = users;
  ro.vehicles = vehicles;
  return io::build_instance(testing::random_instance_spec(seed, ro));
}

// random_day(seed, ...) with every travel time multiplied by a pseudo-random factor in [0.5, 1.5) (asymmetric,
// and breaking the triangle inequality on most days).
inline Instance distorted_day(uint64_t seed, int users, int vehicles) {
  testing::RandomInstanceOptions ro;
  ro.users = users;
  ro.vehicles = vehicles;
  InstanceSpec s = testing::random_instance_spec(seed, ro);
  const Instance day = io::build_instance(s);
  Rng rng(seed * 7919);
  std::vector<std::vector<double>> m(users + 1, std::vector<double>(users + 1, 0));
  for (int i = 0; i <= users; ++i)
    for (int j = 0; j <= users; ++j)
      if (i != j) m[i][j] = std::round(day.travel(i, j) * rng.uniform_real(0.5, 1.5) * 10) / 10;
  s.travel_minutes = m;
  return io::build_instance(s);
}

}  // namespace nctd::testing
