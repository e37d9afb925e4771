#include "search/penalised_ls.h"

#include <algorithm>

namespace nctd::search {

namespace {

// A plan that replaces slot a's contents (and slot b's when b >= 0).
struct PlanBuilder {
  Plan& p;
  PlanBuilder(Plan& plan, int a, int b) : p(plan) {
    p.a.count = p.b.count = 0;
    p.from_a = a;
    p.from_b = b;
  }
};

}  // namespace

int PenalisedLocalSearch::pair_moves(const PenalisedState& s, int u, int v, Plan* out) {
  const int A = s.slot_of(u), B = s.slot_of(v);
  if (A < 0 || B < 0 || u == v) return 0;
  const int i = s.pos_of(u), j = s.pos_of(v), ma = s.size(A), mb = s.size(B);
  int n = 0;
  auto next = [&](int a, int b) -> Plan& {
    PlanBuilder(out[n], a, b);
    return out[n++];
  };
  if (A != B) {
    {  // relocate u after v
      Plan& p = next(A, B);
      p.a.piece(A, 0, i), p.a.piece(A, i + 1, ma);
      p.b.piece(B, 0, j + 1), p.b.user(u), p.b.piece(B, j + 1, mb);
    }
    if (j == 0) {  // relocate u before v (other positions are "after" another neighbour)
      Plan& p = next(A, B);
      p.a.piece(A, 0, i), p.a.piece(A, i + 1, ma);
      p.b.user(u), p.b.piece(B, 0, mb);
    }
    if (i + 1 < ma) {
      const int x = s.users(A)[i + 1];
      for (int reversed = 0; reversed < 2; ++reversed) {  // relocate (u, x) after v, as it is and reversed
        Plan& p = next(A, B);
        p.a.piece(A, 0, i), p.a.piece(A, i + 2, ma);
        p.b.piece(B, 0, j + 1);
        if (reversed) {
          p.b.user(x), p.b.user(u);
        } else {
          p.b.piece(A, i, i + 2);
        }
        p.b.piece(B, j + 1, mb);
      }
    }
    {  // swap u and v
      Plan& p = next(A, B);
      p.a.piece(A, 0, i), p.a.user(v), p.a.piece(A, i + 1, ma);
      p.b.piece(B, 0, j), p.b.user(u), p.b.piece(B, j + 1, mb);
    }
    if (i + 1 < ma) {  // swap (u, x) and v
      Plan& p = next(A, B);
      p.a.piece(A, 0, i), p.a.user(v), p.a.piece(A, i + 2, ma);
      p.b.piece(B, 0, j), p.b.piece(A, i, i + 2), p.b.piece(B, j + 1, mb);
    }
    if (i + 1 < ma && j + 1 < mb) {  // swap (u, x) and (v, y)
      Plan& p = next(A, B);
      p.a.piece(A, 0, i), p.a.piece(B, j, j + 2), p.a.piece(A, i + 2, ma);
      p.b.piece(B, 0, j), p.b.piece(A, i, i + 2), p.b.piece(B, j + 2, mb);
    }
    {  // 2-opt*: the tails after u and after v exchanged
      Plan& p = next(A, B);
      p.a.piece(A, 0, i + 1), p.a.piece(B, j + 1, mb);
      p.b.piece(B, 0, j + 1), p.b.piece(A, i + 1, ma);
    }
    {  // 2-opt*: u's head joined to v's tail (u -> v), v's head to u's tail
      Plan& p = next(A, B);
      p.a.piece(A, 0, i + 1), p.a.piece(B, j, mb);
      p.b.piece(B, 0, j), p.b.piece(A, i + 1, ma);
    }
  } else {
    {  // relocate u after v within the route
      Plan& p = next(A, -1);
      if (i < j) {
        p.a.piece(A, 0, i), p.a.piece(A, i + 1, j + 1), p.a.user(u), p.a.piece(A, j + 1, ma);
      } else {
        p.a.piece(A, 0, j + 1), p.a.user(u), p.a.piece(A, j + 1, i), p.a.piece(A, i + 1, ma);
      }
      if (i == j + 1) --n;  // u already follows v
    }
    {  // swap u and v within the route
      Plan& p = next(A, -1);
      const int lo = std::min(i, j), hi = std::max(i, j);
      const int first = s.users(A)[lo], second = s.users(A)[hi];
      p.a.piece(A, 0, lo), p.a.user(second), p.a.piece(A, lo + 1, hi), p.a.user(first), p.a.piece(A, hi + 1, ma);
    }
  }
  return n;
}

int PenalisedLocalSearch::try_empty_routes(PenalisedState& s, int u) {
  const Instance& inst = s.instance();
  if (empty_at_ != s.now() ||
      empty_of_ != &s) {  // one unused vehicle per seat kind: vehicles of one kind price a route alike
    empty_at_ = s.now();
    empty_of_ = &s;
    empty_kinds_.clear();
    for (int k = 0; k < s.num_slots(); ++k)
      if (s.size(k) == 0 && std::none_of(empty_kinds_.begin(), empty_kinds_.end(), [&](int e) {
            return inst.wheelchair_seats(e) == inst.wheelchair_seats(k) && inst.normal_seats(e) == inst.normal_seats(k);
          }))
        empty_kinds_.push_back(k);
  }
  const int A = s.slot_of(u), i = s.pos_of(u), ma = s.size(A);
  const int fixed = inst.fixed_vehicle(u);
  Plan best_plan;
  PenalisedMove best;
  auto consider = [&](int k) {
    Plan p;
    PlanBuilder(p, A, k);
    p.a.piece(A, 0, i), p.a.piece(A, i + 1, ma);
    p.b.user(u);
    const PenalisedMove m = s.evaluate(p, true);
    if (improves(m) && (!best.valid || m.delta < best.delta || (m.delta == best.delta && m.balance < best.balance))) {
      best = m;
      best_plan = p;
    }
  };
  if (fixed >= 0) return -1;  // u is in its own vehicle already: no other may take it
  for (int k : empty_kinds_) consider(k);
  if (!best.valid) return -1;
  s.apply(best_plan);
  return best_plan.from_b;
}

bool PenalisedLocalSearch::vehicle_swaps(PenalisedState& s, const std::function<void(int)>& changed) {
  // Exchanging two routes' vehicles changes their seats alone (a route's OT
  // does not depend on its vehicle): only a route over its seats can gain.
  const Instance& inst = s.instance();
  bool any = false;
  for (int a = 0; a < s.num_slots(); ++a) {
    if (s.violations(a).seats == 0) continue;
    for (int b = 0; b < s.num_slots() && s.violations(a).seats > 0; ++b) {
      if (b == a ||
          (inst.wheelchair_seats(a) == inst.wheelchair_seats(b) && inst.normal_seats(a) == inst.normal_seats(b)))
        continue;
      Plan p;
      PlanBuilder(p, a, b);
      p.a.piece(b, 0, s.size(b));
      p.b.piece(a, 0, s.size(a));
      if (improves(s.evaluate(p, true))) {
        s.apply(p);
        notify(s);
        changed(a);
        changed(b);
        any = true;
      }
    }
  }
  return any;
}

long PenalisedLocalSearch::run(PenalisedState& s, Rng& rng, const std::function<bool()>& should_stop,
                               const std::vector<int>* start) {
  const int n = s.instance().num_users();
  tested_.assign(n + 1, Test{});
  queued_.assign(n + 1, 0);
  if (static_cast<int>(neighbour_of_.size()) != n + 1) {
    neighbour_of_.assign(n + 1, {});
    for (int u = 1; u <= n; ++u)
      for (int v : neighbours_.of(u)) neighbour_of_[v].push_back(u);
  }
  work_.clear();
  head_ = 0;
  if (start) {
    for (int u : *start) push(u);
  } else {
    for (int u = 1; u <= n; ++u) push(u);
  }
  rng.shuffle(work_);
  notify(s);
  long applied = 0;
  const long budget = kMovesPerUser * std::max(n, 1);
  Plan plans[kMaxPairMoves];
  // A changed route: its users, and the users that have one of them as a
  // granular neighbour, have moves to test again; when the max OT rose,
  // every move's max term may have fallen (local_search.h), so all users.
  // When the max fell and another route holds it now, that route is
  // unchanged but its moves now lower the max: it goes back too.
  double max_before = s.max_ot();
  int max_slot_before = s.max_slot();
  auto push_route = [&](int slot) {
    for (int x : s.users(slot)) {
      push(x);
      for (int y : neighbour_of_[x]) push(y);
    }
  };
  auto changed = [&](int slot) {
    if (s.max_ot() > max_before) {
      for (int x = 1; x <= n; ++x) push(x);
    } else {
      if (slot >= 0) push_route(slot);
      if (s.max_slot() != max_slot_before && s.max_slot() >= 0) push_route(s.max_slot());
    }
    max_before = s.max_ot();
    max_slot_before = s.max_slot();
  };
  for (long step = 0; applied < budget; ++step) {
    if (head_ == work_.size()) {  // the users are done: vehicle swaps, then the users they moved
      if (!vehicle_swaps(s, changed)) break;
      ++applied;
      continue;
    }
    if (step % 64 == 0 && should_stop && should_stop()) break;
    const int u = work_[head_++];
    queued_[u] = 0;
    const long applied_before = applied;
    for (int v : neighbours_.of(u)) {
      const Test& t = tested_[u];
      const int A = s.slot_of(u), B = s.slot_of(v);
      if (A < 0 || B < 0) continue;  // every user is routed when the descent runs; a guard
      if (t.at > 0 && s.changed_at(A) <= t.at && s.changed_at(B) <= t.at && s.max_ot() <= t.max_ot &&
          A != s.max_slot() && B != s.max_slot())
        continue;
      const int count = pair_moves(s, u, v, plans);
      for (int m = 0; m < count; ++m)
        if (improves(s.evaluate(plans[m], true))) {
          s.apply(plans[m]);
          notify(s);
          changed(plans[m].from_a);
          changed(plans[m].from_b);
          ++applied;
          break;
        }
    }
    const int from = s.slot_of(u);
    if (const int into = try_empty_routes(s, u); into >= 0) {
      notify(s);
      changed(into);
      changed(from);
      ++applied;
    }
    // A mark only when every move of u was scored on the state it leaves
    // (a move applied part-way changed what the earlier ones read).
    tested_[u] = applied == applied_before ? Test{s.now(), s.max_ot()} : Test{};
    if (head_ > 4096 && head_ * 2 > work_.size()) {  // drop the done part of the list
      work_.erase(work_.begin(), work_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
  }
  return applied;
}

}  // namespace nctd::search
