#include "core/route_rules.h"

namespace nctd {

SeatCount seats_of(const Instance& inst, std::span<const int> users) {
  SeatCount s;
  for (int u : users) s += seats_of(inst, u);
  return s;
}

}  // namespace nctd
