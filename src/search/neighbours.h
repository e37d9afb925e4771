#pragma once
// Granular neighbourhoods: for each user the k users most likely to share a
// route with it, so operators try O(N k) pairs instead of O(N^2). Two users can
// ride in sequence only when they are close in space AND in requested time
// (pickup windows, visiting restriction), so proximity is
//   min(c(u,v), c(v,u)) + |TS_u - TS_v|   (minutes),
// and pairs that the visiting restriction forbids in both directions are left
// out. Memory is N*k on top of the instance's travel matrix.
//
// Proximity::TimeWindows is HGS-TW's correlation (Vidal et al. 2013), which
// reads the windows themselves rather than their midpoints: for u then v,
//   c(u,v) + 0.2 * wait + 1.0 * time warp,
// where wait is the least idle time at v (leaving u as late as its window
// allows) and time warp the least lateness at v (leaving u as early as it
// can), the smaller of the two directions. With wide windows (Solomon's R2,
// RC2) the midpoints of two windows say little about whether one user can
// follow the other; this measure does.
#include <vector>

#include "core/instance.h"

namespace nctd::search {

enum class Proximity { RequestedTime, TimeWindows };

class Neighbours {
 public:
  Neighbours(const Instance& inst, int k, Proximity proximity = Proximity::RequestedTime);
  const std::vector<int>& of(int user) const { return lists_[user]; }  // nearest first

 private:
  std::vector<std::vector<int>> lists_;
};

}  // namespace nctd::search
