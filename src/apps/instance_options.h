#pragma once
// Checks shared by the commands that generate instances (generate, label):
// one rule each, so that both refuse the same values with the same words.
#include <cstdint>
#include <string>

namespace nctd::cli {

// --seed of the first instance, read like solve's --seed (0 .. 2^64-1, no
// wrapping), such that seed + count - 1 (the last instance's) fits too.
uint64_t parse_first_seed(const std::string& text, int count);

// --vehicles, when given: in [1, users] (more vehicles than users serve no one).
void check_vehicles_option(int vehicles, int users);

}  // namespace nctd::cli
