#pragma once
// A move described as new contents for up to two slots, each a concatenation
// of pieces of the current routes and single users (docs/ARCHITECTURE.md point 3).
// SearchState scores a Plan with segments (O(1) per prefix/suffix piece) and
// operators apply it from the same description, so the scored and the
// applied sequences cannot differ.
#include <array>
#include <vector>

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
// The users of r in order, appended to out; slot_users(k) gives the current
// users of slot k (SearchState::users, PenalisedState::users).
template <class SlotUsers>
void append_plan_users(const RoutePlan& r, const SlotUsers& slot_users, std::vector<int>& out) {
  for (int p = 0; p < r.count; ++p) {
    const Part& part = r.parts[p];
    if (part.user > 0) {
      out.push_back(part.user);
    } else {
      const std::vector<int>& from = slot_users(part.slot);
      out.insert(out.end(), from.begin() + part.i, from.begin() + part.j);
    }
  }
}

// New contents for slots from_a and from_b (see SearchState::score).
struct Plan {
  RoutePlan a, b;
  int from_a = -1, from_b = -1;
};

}  // namespace nctd::search
