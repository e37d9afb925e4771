#include "search/local_search.h"

#include <algorithm>
#include <atomic>

#include "search/operators.h"

namespace nctd::search {

namespace {

uint64_t next_local_search_id() {
  static std::atomic<uint64_t> next{1};
  return next++;
}

void push_route_users(const SearchState& s, int slot, std::vector<int>& work, std::vector<char>& queued) {
  if (slot < 0) return;
  for (int u : s.users(slot))
    if (!queued[u]) {
      queued[u] = 1;
      work.push_back(u);
    }
}

void push_move_users(const SearchState& s, const Move& m, std::vector<int>& work, std::vector<char>& queued) {
  push_route_users(s, m.to_a, work, queued);
  push_route_users(s, m.to_b, work, queued);
}

}  // namespace

LocalSearch::LocalSearch(const Neighbours& neighbours)
    : neighbours_(neighbours), ops_(make_operators(neighbours)), id_(next_local_search_id()) {}

void LocalSearch::run(SearchState& s, const std::vector<int>& start, const std::function<bool()>& should_stop) {
  s.claim_tests(id_);
  queued_.assign(s.instance().num_nodes(), 0);
  std::vector<int> work;
  if (start.empty()) {
    for (int k = 0; k < s.num_slots(); ++k) push_route_users(s, k, work, queued_);
  } else {
    for (int u : start)
      if (!queued_[u]) {
        queued_[u] = 1;
        work.push_back(u);
      }
  }
  moves_left_ = move_budget_ >= 0 ? move_budget_ : kMovesPerUser * (s.instance().num_users() + 1);
  constexpr int kMaxRounds = 1000;  // guards against cycles of near-zero deltas
  for (int round = 0; round < kMaxRounds; ++round) {
    if (!node_phase(s, work, should_stop)) return;  // stopped
    if (!route_phase(s, work)) return;              // nothing eliminated: local optimum
  }
}

bool LocalSearch::node_phase(SearchState& s, std::vector<int>& work, const std::function<bool()>& should_stop) {
  long steps = 0;
  // LIFO order keeps the search near the last change; the list is seeded in
  // a deterministic order, so the whole descent is deterministic.
  while (!work.empty()) {
    if (++steps % 16 == 0 && should_stop()) return false;
    const int u = work.back();
    work.pop_back();
    queued_[u] = 0;
    if (s.slot_of(u) < 0) continue;
    // Which moves of u may score better than at its last test (see the
    // header): all, or only those with a partner whose slot changed.
    const bool all = !s.moves_unchanged(u);
    partners_.clear();
    for (int v : neighbours_.of(u))
      if (all || !s.partner_unchanged(u, v)) partners_.push_back(v);
    skipped_ += static_cast<long>(neighbours_.of(u).size() - partners_.size());
    pairs_.clear();
    for (int v : partners_) pairs_.push_back(PairView::of(s, u, v));  // valid until a move is applied
    bool applied = false;
    for (auto& op : ops_) {
      if (op->per_route()) continue;
      Move best;
      for (const PairView& pair : pairs_) {
        const Move m = op->evaluate(s, pair);
        if (better(m, best)) best = m;
      }
      if (op->opens_routes() && s.has_free_slot() && all) {
        const Move m = op->evaluate(s, u, 0);
        if (better(m, best)) best = m;
      }
      if (!improves(best)) continue;
      if (moves_left_-- <= 0) return false;  // the backstop (see set_move_budget)
      applied = true;
      op->apply(s, best);
      push_move_users(s, best, work, queued_);
      if (!queued_[u] && s.slot_of(u) >= 0) {
        queued_[u] = 1;
        work.push_back(u);
      }
      break;  // u's route changed: start over with the list
    }
    if (!applied) s.mark_tested(u);  // nothing changed while u was scored: now() is the time of the test
  }
  return true;
}

bool LocalSearch::route_phase(SearchState& s, std::vector<int>& work) {
  std::vector<int> slots;
  for (int k = 0; k < s.num_slots(); ++k)
    if (s.size(k) > 0) slots.push_back(k);
  std::stable_sort(slots.begin(), slots.end(), [&](int x, int y) { return s.size(x) < s.size(y); });
  for (auto& op : ops_) {
    if (!op->per_route()) continue;
    for (int k : slots) {
      if (s.size(k) == 0 || s.route_unchanged(k, neighbours_)) continue;
      const int first = s.users(k).front();
      const Move m = op->evaluate(s, first, 0);
      if (!improves(m)) {
        s.mark_route_tested(k);
        continue;
      }
      if (moves_left_-- <= 0) return false;  // the backstop (see set_move_budget)
      const std::vector<int> moved = s.users(k);
      op->apply(s, m);
      for (int u : moved)
        for (int slot : {s.slot_of(u)}) push_route_users(s, slot, work, queued_);
      return true;
    }
  }
  return false;
}

}  // namespace nctd::search
