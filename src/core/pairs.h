#pragma once
// The incompatible-pairs rule of SPEC §2 (two users of a pair never ride in
// the same vehicle), in one place. Every module that checks pairs asks these
// helpers: the evaluator and route_feasible, insertion, the search's segment
// model, the exact route enumeration and pricing, the evolutionary split,
// the learned dispatcher's decoding and the diagnosis. A change to the rule
// is made here only.
//
// The data are the instance's own, built once when it is built: a dense
// n x n byte matrix (an O(1) answer for one pair) and each user's list of
// partners (an answer for one user in O(its pairs)). Everything below is
// inline over those, so hot loops pay what they paid for the direct reads.
#include <algorithm>
#include <span>
#include <utility>
#include <vector>

#include "core/instance.h"

namespace nctd {

// Whether users a and b must not ride together.
inline bool conflicts(const Instance& inst, int a, int b) { return inst.incompatible(a, b); }

// Whether user u conflicts with any of `users` (u itself among them is no conflict).
inline bool conflicts(const Instance& inst, int u, std::span<const int> users) {
  for (int v : users)
    if (inst.incompatible(u, v)) return true;
  return false;
}

// Whether user u has a partner at all (a user harder to place).
inline bool has_partners(const Instance& inst, int u) { return !inst.incompatible_with(u).empty(); }
// The users u conflicts with, in the order the instance lists its pairs.
inline const std::vector<int>& partners(const Instance& inst, int u) { return inst.incompatible_with(u); }

// Calls f(p, q) for each conflicting pair of positions p < q of `users`, p
// outer and q inner in ascending order (the evaluator reports in this order);
// stops when f returns true. Returns whether it was stopped.
template <class F>
bool for_each_conflict(const Instance& inst, std::span<const int> users, F f) {
  for (size_t p = 0; p < users.size(); ++p)
    for (size_t q = p + 1; q < users.size(); ++q)
      if (inst.incompatible(users[p], users[q]) && f(p, q)) return true;
  return false;
}

// Whether `users` hold a conflicting pair.
inline bool has_conflict(const Instance& inst, std::span<const int> users) {
  return for_each_conflict(inst, users, [](size_t, size_t) { return true; });
}

// Each pair once as (i, j) with i < j, in a fixed order (i ascending, then
// the order of i's partners): a numbering of the pairs for bitsets.
inline std::vector<std::pair<int, int>> numbered_pairs(const Instance& inst) {
  std::vector<std::pair<int, int>> out;
  for (int i = 1; i <= inst.num_users(); ++i)
    for (int j : inst.incompatible_with(i))
      if (j > i) out.emplace_back(i, j);
  return out;
}

// Per user u, the bits (bit_of(v)) of its partners v OR-ed into one mask,
// index 0 unused: for code that holds a route's users as a bitmask (the
// exact method's UserMask), where u conflicts with a route exactly when
// masks[u] & route is not zero.
template <class Mask, class BitOf>
std::vector<Mask> partner_masks(const Instance& inst, BitOf bit_of) {
  std::vector<Mask> masks(static_cast<size_t>(inst.num_users()) + 1, Mask{0});
  for (int u = 1; u <= inst.num_users(); ++u)
    for (int v : inst.incompatible_with(u)) masks[u] |= bit_of(v);
  return masks;
}

// The users of a route built one user at a time and who conflicts with them:
// add() costs O(the user's pairs), blocked() O(1), clear() O(n). For
// constructions that grow one route user by user (the evolutionary split,
// the learned dispatcher's decoding).
class PairBoard {
 public:
  explicit PairBoard(const Instance& inst) : inst_(&inst), blocked_(inst.num_nodes(), 0) {}
  void clear() { std::fill(blocked_.begin(), blocked_.end(), 0); }
  void add(int user) {
    for (int v : inst_->incompatible_with(user)) blocked_[v] = 1;
  }
  // Whether user conflicts with someone added since the last clear().
  bool blocked(int user) const { return blocked_[user] != 0; }
  // The same for every node (index 0, the facility, never blocked): 1 where blocked.
  const std::vector<char>& blocked_marks() const { return blocked_; }

 private:
  const Instance* inst_;
  std::vector<char> blocked_;
};

}  // namespace nctd
