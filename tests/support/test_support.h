#pragma once
// Shared fixtures for the tests: the SPEC §3 worked example ("OkSmall") and
// small random instances for property tests, drawn with nctd::Rng (so the
// fixtures do not depend on the standard library's distributions).
#include <cstdint>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/rng.h"
#include "core/solution.h"

namespace nctd::testing {

// SPEC §3 worked example: users a, b (wheelchair), c, d; vehicles v1 (1W,2N),
// v2 (0W,3N), v3 (0W,2N); explicit travel matrix; all arrive_by 09:00.
InstanceSpec worked_example_spec();
Instance worked_example();  // built with io::build_instance

// docs/DROPOFF.md's worked example: a (drop-off 14:10, task 2, depart_after 13:50), b (14:40, task 3, wheelchair,
// 13:55), c (14:05, task 2, 13:40); vehicles v1 (1 wheelchair, 2 normal seats), v2 (0, 3).
InstanceSpec dropoff_example_spec();

// A planar day: the facility at the origin, users at the given points (km), pickup 08:00, arrive_by 09:20, one car.
InstanceSpec planar_spec(std::vector<Point> homes);

// A random planar instance: n users in a side_km square, requested times over
// [480, 480 + horizon], tasks 0..5, some wheelchairs and incompatible pairs,
// k vehicles with random seats. Not guaranteed feasible.
struct RandomInstanceOptions {
  int users = 6;
  int vehicles = 3;
  double side_km = 8;
  double horizon = 90;
  double wheelchair_share = 0.2;
  int incompatible_pairs = 2;
  int max_wheelchair_seats = 2;
  int max_normal_seats = 4;
};
InstanceSpec random_instance_spec(uint64_t seed, const RandomInstanceOptions& opt = {});

// Splits a random permutation of all users into up to num_vehicles routes.
Solution random_solution(const Instance& inst, Rng& rng);

// Reads a whole file (throws std::runtime_error when it cannot).
std::string read_file(const std::string& path);

// The text with every "runtime_ms":<number> set to 0: a measurement, where
// everything else of a written file must match byte for byte.
std::string without_runtimes(const std::string& text);

}  // namespace nctd::testing
