#pragma once
// A disjoint share of a run's work items (labelling, experiments): shard k of
// n holds the items with index % n == k - 1, so n shards cover every item
// exactly once and can run on n machines (a Slurm job array) to be merged.
#include <string>
#include <string_view>

namespace nctd {

struct Shard {
  int k = 1;
  int n = 1;
  bool holds(int index) const { return index % n == k - 1; }
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
  bool operator==(const Shard&) const = default;
};

// "k/n" -> Shard; InputError(field, ...) for anything else (3/2, 0/2, 1/0, "a/b").
Shard parse_shard(std::string_view text, const std::string& field = "--shard");

}  // namespace nctd
