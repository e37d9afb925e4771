// Granular neighbourhoods (search/neighbours.h): the two proximity measures
// on a hand-computed day where they disagree.
#include <gtest/gtest.h>

#include "io/build_instance.h"
#include "search/neighbours.h"

namespace nctd {
namespace {

using search::Neighbours;
using search::Proximity;

// a opens at 0, b at 100, c at 12 with a wide window. By window midpoints
// (5, 105, 106) b is a's nearest; by the windows, c (a -> c: 20 minutes,
// no wait, no lateness) is nearer than b (a -> b: 5 minutes, then at least
// 100 - (10 + 5) = 85 minutes idle, 0.2 each: 22).
InstanceSpec three_users() {
  InstanceSpec s;
  s.name = "three";
  s.params.gamma = 10000;  // no visiting restriction
  s.params.beta = 0;
  auto user = [](const char* id, double open, double close) {
    UserSpec u;
    u.id = id;
    u.window = std::make_pair(open, close);
    u.arrive_by = 400;
    return u;
  };
  s.users = {user("a", 0, 10), user("b", 100, 110), user("c", 12, 200)};
  s.vehicles = {{"car", 0, 4}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 10, 10, 10}, {10, 0, 5, 20}, {10, 5, 0, 5}, {10, 20, 5, 0}};
  return s;
}

TEST(Neighbours, RequestedTimeRanksByWindowMidpoints) {
  const Instance inst = io::build_instance(three_users());
  const Neighbours nb(inst, 2, Proximity::RequestedTime);
  EXPECT_EQ(nb.of(1), (std::vector<int>{2, 3}));  // b: 5 + 100; c: 20 + 101
}

TEST(Neighbours, TimeWindowsRanksByWaitAndLateness) {
  const Instance inst = io::build_instance(three_users());
  const Neighbours nb(inst, 2, Proximity::TimeWindows);
  EXPECT_EQ(nb.of(1), (std::vector<int>{3, 2}));  // c: 20; b: 5 + 0.2 * 85 = 22
  // b: c 5 (c -> b: no wait, none late) before a (a -> b: 22).
  EXPECT_EQ(nb.of(2), (std::vector<int>{3, 1}));
  EXPECT_EQ(nb.of(1).size(), 2u);
}

TEST(Neighbours, KeepsAtMostK) {
  const Instance inst = io::build_instance(three_users());
  for (Proximity p : {Proximity::RequestedTime, Proximity::TimeWindows}) {
    const Neighbours nb(inst, 1, p);
    for (int u = 1; u <= 3; ++u) EXPECT_EQ(nb.of(u).size(), 1u);
  }
}

}  // namespace
}  // namespace nctd
