#include "gen/attributes.h"

#include <algorithm>
#include <numeric>
#include <set>

namespace nctd::gen {

AttributeLimits attribute_limits(int users) {
  switch (users) {
    case 20:
      return {4, 4, 5};
    case 30:
      return {6, 6, 7};
    case 50:
      return {10, 10, 12};
    default:
      break;
  }
  const long long pairs_possible = static_cast<long long>(users) * (users - 1) / 2;
  const int fifth = std::max(1, users / 5);
  return {std::min(fifth, users), static_cast<int>(std::min<long long>(fifth, pairs_possible)),
          std::max(1, (users + 3) / 4)};
}

void assign_wheelchairs_and_tasks(Rng& rng, std::vector<UserSpec>& users, int max_wheelchair) {
  const int n = static_cast<int>(users.size());
  const int count = std::min(n, rng.uniform_int(1, max_wheelchair));
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  rng.shuffle(order);
  for (int i = 0; i < count; ++i) users[order[i]].wheelchair = true;
  for (UserSpec& u : users) u.task = u.wheelchair ? rng.uniform_int(4, 8) : rng.uniform_int(1, 5);
}

std::vector<std::pair<std::string, std::string>> draw_incompatible_pairs(Rng& rng, const std::vector<UserSpec>& users,
                                                                         int max_pairs) {
  const int n = static_cast<int>(users.size());
  if (n < 2 || max_pairs < 1) return {};
  const int count = rng.uniform_int(1, max_pairs);
  std::set<std::pair<int, int>> chosen;  // ordered: the output is deterministic
  std::vector<std::pair<std::string, std::string>> pairs;
  while (static_cast<int>(pairs.size()) < count) {
    int a = rng.uniform_int(0, n - 1), b = rng.uniform_int(0, n - 2);
    if (b >= a) ++b;  // b != a, uniform
    if (a > b) std::swap(a, b);
    if (chosen.insert({a, b}).second) pairs.emplace_back(users[a].id, users[b].id);
  }
  return pairs;
}

namespace {

struct SeatMix {
  int wheelchair, normal;
  double share;
};
// Welfare minivan, minivan, welfare van.
constexpr SeatMix kMixes[] = {{1, 4, 0.45}, {0, 5, 0.35}, {2, 4, 0.20}};

int count_if_wheelchair(const std::vector<UserSpec>& users, bool wheel) {
  return static_cast<int>(std::ranges::count_if(users, [&](const UserSpec& u) { return u.wheelchair == wheel; }));
}

}  // namespace

std::vector<VehicleSpec> draw_fleet(Rng& rng, int vehicles, const std::vector<UserSpec>& users) {
  std::vector<double> shares;
  for (const SeatMix& m : kMixes) shares.push_back(m.share);
  std::vector<VehicleSpec> fleet;
  for (int k = 0; k < vehicles; ++k) {
    const SeatMix& m = kMixes[rng.weighted_index(shares)];
    fleet.push_back({"car" + std::to_string(k + 1), m.wheelchair, m.normal});
  }
  // Repair: one wheelchair seat more than wheelchair users, when the fleet allows.
  const int wheel_needed = count_if_wheelchair(users, true) + 1;
  auto wheel_seats = [&] {
    return std::accumulate(fleet.begin(), fleet.end(), 0,
                           [](int s, const VehicleSpec& v) { return s + v.wheelchair_seats; });
  };
  for (int from = 0; from <= 1; ++from)  // 0W+5N -> 1W+4N, then 1W+4N -> 2W+4N
    for (VehicleSpec& v : fleet)
      if (wheel_seats() < wheel_needed && v.wheelchair_seats == from) {
        v.wheelchair_seats = from + 1;
        v.normal_seats = 4;
      }
  return fleet;
}

}  // namespace nctd::gen
