#pragma once
// Granular neighbourhoods: for each user the k users most likely to share a
// route with it, so operators try O(N k) pairs instead of O(N^2). Two users can
// ride in sequence only when they are close in space AND in requested time
// (pickup windows, visiting restriction), so proximity is
//   min(c(u,v), c(v,u)) + |TS_u - TS_v|   (minutes),
// and pairs that the visiting restriction forbids in both directions are left
// out. Memory is N*k on top of the instance's travel matrix.
#include <vector>

#include "core/instance.h"

namespace nctd::search {

class Neighbours {
 public:
  Neighbours(const Instance& inst, int k);
  const std::vector<int>& of(int user) const { return lists_[user]; }  // nearest first

 private:
  std::vector<std::vector<int>> lists_;
};

}  // namespace nctd::search
