#pragma once
// A move described as new contents for up to two slots, each a concatenation
// of pieces of the current routes and single users (ARCHITECTURE.md point 3).
// SearchState scores a Plan with segments (O(1) per prefix/suffix piece) and
// operators apply it from the same description, so the scored and the
// applied sequences cannot differ.
#include <array>

namespace nctd::search {

// users[i..j) of a slot, or one user (user > 0).
struct Part {
  int slot = -1, i = 0, j = 0;
  int user = 0;
  bool operator==(const Part&) const = default;
};
struct RoutePlan {
  std::array<Part, 5> parts{};
  int count = 0;
  void piece(int slot, int i, int j) {
    if (i < j) parts[count++] = {slot, i, j, 0};
  }
  void user(int u) { parts[count++] = {-1, 0, 0, u}; }
};
// New contents for slots from_a and from_b (see SearchState::score).
struct Plan {
  RoutePlan a, b;
  int from_a = -1, from_b = -1;
};

}  // namespace nctd::search
