#include "search/search_state.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace nctd {

SearchState::SearchState(const SegmentModel& model)
    : model_(&model),
      slots_(model.instance().num_vehicles()),
      slot_of_(model.instance().num_nodes(), -1),
      pos_of_(model.instance().num_nodes(), -1),
      saved_(model.instance().num_vehicles(), 0) {
  load({});
}

void SearchState::load(const std::vector<Route>& routes) {
  end_trial();
  const Instance& inst = instance();
  for (Slot& s : slots_) s = Slot{};
  std::fill(slot_of_.begin(), slot_of_.end(), -1);
  std::fill(pos_of_.begin(), pos_of_.end(), -1);
  for (const Route& r : routes) {
    if (r.vehicle < 0 || r.vehicle >= inst.num_vehicles() || r.users.empty() || !slots_[r.vehicle].users.empty())
      continue;
    bool fresh = true;  // no user twice, none already routed
    for (size_t p = 0; p < r.users.size() && fresh; ++p) {
      const int u = r.users[p];
      fresh = u >= 1 && u <= inst.num_users() && slot_of_[u] < 0 &&
              std::count(r.users.begin(), r.users.end(), u) == 1;
    }
    if (!fresh) continue;
    const Segment seg = model_->of(r.users);
    if (!model_->figures(seg).feasible || !model_->fits(seg, r.vehicle)) continue;
    set_slot(r.vehicle, r.users);
  }
  unassigned_.clear();
  for (int u = 1; u <= inst.num_users(); ++u)
    if (slot_of_[u] < 0) unassigned_.push_back(u);
  refresh_totals();
}

std::vector<Route> SearchState::to_routes() const {
  std::vector<Route> out;
  for (int k = 0; k < num_slots(); ++k)
    if (!slots_[k].users.empty()) out.push_back({k, slots_[k].users});
  return out;
}

Segment SearchState::piece(int slot, int i, int j) const {
  const Slot& s = slots_[slot];
  const int m = static_cast<int>(s.users.size());
  if (i >= j) return {};
  if (i == 0) return s.prefix[j - 1];
  if (j == m) return s.suffix[i];
  Segment seg = model_->node(s.users[i]);
  for (int p = i + 1; p < j; ++p) seg = model_->merge(seg, model_->node(s.users[p]));
  return seg;
}

double SearchState::objective() const {
  const Params& p = instance().params();
  return p.w_mean * sum_ot_ / num_slots() + p.w_max * max_ot();
}

double SearchState::balance() const {
  double b = 0;
  for (const Slot& s : slots_) b += s.ot * s.ot;
  return b;
}

double SearchState::max_excluding(int s1, int s2) const {
  for (const Top& t : top_) {
    if (t.slot >= 0 && (t.slot == s1 || t.slot == s2)) continue;
    return t.ot;  // an unfilled entry (fewer than three slots) holds 0
  }
  return 0;
}

int SearchState::best_free_slot(const Segment& s, int exclude) const {
  for (int k : free_slots_)
    if (k != exclude && model_->fits(s, k)) return k;
  return -1;
}

// Vehicles for the new contents: keep the slots; else swap the two vehicles;
// else move a content that does not fit to the smallest free vehicle that
// seats it. OT does not depend on the vehicle, so this only decides validity.
Move SearchState::score(int from_a, const Segment& a, int from_b, const Segment& b) const {
  Move m;
  const RouteFigures fa = model_->figures(a), fb = model_->figures(b);
  if (!fa.feasible || !fb.feasible) return m;
  int to_a = -1, to_b = -1;
  const bool real_a = from_a >= 0, real_b = from_b >= 0;
  if (real_a && fits(a, from_a) && (!real_b || fits(b, from_b)) && (real_b || b.empty())) {
    to_a = a.empty() ? -1 : from_a;
    to_b = b.empty() ? -1 : from_b;
  } else if (real_a && real_b && fits(a, from_b) && fits(b, from_a)) {
    to_a = a.empty() ? -1 : from_b;
    to_b = b.empty() ? -1 : from_a;
  } else {
    if (!a.empty()) {
      to_a = real_a && fits(a, from_a) ? from_a : best_free_slot(a, -1);
      if (to_a < 0) return m;
    }
    if (!b.empty()) {
      to_b = real_b && fits(b, from_b) && from_b != to_a ? from_b : best_free_slot(b, to_a);
      if (to_b < 0) return m;
    }
  }
  const double old_a = real_a ? slots_[from_a].ot : 0, old_b = real_b ? slots_[from_b].ot : 0;
  const double new_a = a.empty() ? 0 : fa.ot, new_b = b.empty() ? 0 : fb.ot;
  const double new_sum = sum_ot_ - old_a - old_b + new_a + new_b;
  const double new_max = std::max({max_excluding(from_a, from_b), new_a, new_b});
  const Params& p = instance().params();
  m.valid = true;
  m.delta = p.w_mean * (new_sum - sum_ot_) / num_slots() + p.w_max * (new_max - max_ot());
  m.balance = new_a * new_a + new_b * new_b - old_a * old_a - old_b * old_b;
  m.from_a = from_a;
  m.from_b = from_b;
  m.to_a = to_a;
  m.to_b = to_b;
  return m;
}

void SearchState::apply(const Move& m, std::vector<int> a, std::vector<int> b) {
  if (m.from_a >= 0) set_slot(m.from_a, {});
  if (m.from_b >= 0) set_slot(m.from_b, {});
  if (m.to_a >= 0) set_slot(m.to_a, std::move(a));
  if (m.to_b >= 0) set_slot(m.to_b, std::move(b));
  refresh_totals();
}

void SearchState::set_routes(const std::vector<std::pair<int, std::vector<int>>>& changes) {
  for (const auto& [slot, users] : changes) set_slot(slot, users);
  refresh_totals();
}

void SearchState::unassign(int user) {
  const int slot = slot_of_[user];
  if (slot < 0) return;
  std::vector<int> rest = slots_[slot].users;
  rest.erase(rest.begin() + pos_of_[user]);
  // Without a triangle inequality (explicit matrices) or with the visiting
  // restriction, the rest of a feasible route need not be feasible: then the
  // whole route is taken out.
  const Segment seg = model_->of(rest);
  if (!model_->figures(seg).feasible) {
    unassigned_.insert(unassigned_.end(), slots_[slot].users.begin(), slots_[slot].users.end());
    set_slot(slot, {});
  } else {
    set_slot(slot, std::move(rest));
    unassigned_.push_back(user);
  }
  refresh_totals();
}

Move SearchState::score_insertion(int user, int slot, int pos) const {
  Move m;
  if (slot < 0) {
    m = score(-1, model_->node(user), -1, {});
  } else {
    const Segment seg = merge(merge(piece(slot, 0, pos), model_->node(user)), piece(slot, pos, size(slot)));
    m = score(slot, seg, -1, {});
  }
  m.u = user;
  m.v = slot;
  m.variant = pos;
  return m;
}

Move SearchState::best_insertion(int user, std::span<const int> near, bool allow_new_route) const {
  Move best;
  for (int w : near) {
    const int slot = slot_of_[w];
    if (slot < 0) continue;
    for (int pos : {pos_of_[w], pos_of_[w] + 1}) {
      const Move m = score_insertion(user, slot, pos);
      if (better(m, best)) best = m;
    }
  }
  return consider_new_route(user, allow_new_route, best);
}

Move SearchState::best_insertion_anywhere(int user, bool allow_new_route) const {
  Move best;
  for (int slot = 0; slot < num_slots(); ++slot) {
    if (size(slot) == 0) continue;
    for (int pos = 0; pos <= size(slot); ++pos) {
      const Move m = score_insertion(user, slot, pos);
      if (better(m, best)) best = m;
    }
  }
  return consider_new_route(user, allow_new_route, best);
}

Move SearchState::consider_new_route(int user, bool allow_new_route, Move best) const {
  if (allow_new_route && has_free_slot()) {
    const Move m = score_insertion(user, -1, 0);
    if (better(m, best)) best = m;
  }
  return best;
}

void SearchState::insert(const Move& m) {
  std::vector<int> seq;
  if (m.v >= 0) seq = slots_[m.v].users;
  seq.insert(seq.begin() + m.variant, m.u);
  std::erase(unassigned_, m.u);
  apply(m, std::move(seq), {});
}

void SearchState::set_slot(int slot, std::vector<int> users) {
  Slot& s = slots_[slot];
  for (int u : s.users)
    if (slot_of_[u] == slot) slot_of_[u] = pos_of_[u] = -1;
  remember(slot);
  s.users = std::move(users);
  const size_t m = s.users.size();
  s.prefix.resize(m);
  s.suffix.resize(m);
  for (size_t p = 0; p < m; ++p) {
    const int u = s.users[p];
    slot_of_[u] = slot;
    pos_of_[u] = static_cast<int>(p);
    s.prefix[p] = p == 0 ? model_->node(u) : model_->merge(s.prefix[p - 1], model_->node(u));
  }
  for (size_t p = m; p-- > 0;)
    s.suffix[p] = p + 1 == m ? model_->node(s.users[p]) : model_->merge(model_->node(s.users[p]), s.suffix[p + 1]);
  s.ot = m == 0 ? 0 : model_->figures(s.prefix[m - 1]).ot;
}

void SearchState::refresh_totals() {
  // Recomputed from scratch (O(NV)) after every change: no drift, and applies
  // are rare next to evaluations.
  sum_ot_ = 0;
  top_.fill(Top{});
  free_slots_.clear();
  for (int k = 0; k < num_slots(); ++k) {
    const double ot = slots_[k].ot;
    sum_ot_ += ot;
    if (slots_[k].users.empty()) free_slots_.push_back(k);
    Top t{ot, k};
    for (Top& slot : top_)
      if (slot.slot < 0 || t.ot > slot.ot) std::swap(slot, t);
  }
  const Instance& inst = instance();
  std::stable_sort(free_slots_.begin(), free_slots_.end(), [&](int x, int y) {
    return inst.wheelchair_seats(x) + inst.normal_seats(x) < inst.wheelchair_seats(y) + inst.normal_seats(y);
  });
}

void SearchState::checkpoint() {
  end_trial();
  logging_ = true;
  saved_unassigned_ = unassigned_;
  saved_free_slots_ = free_slots_;
  saved_sum_ot_ = sum_ot_;
  saved_top_ = top_;
}

void SearchState::remember(int slot) {
  if (!logging_ || saved_[slot]) return;
  saved_[slot] = 1;
  if (saved_count_ == saved_slots_.size()) saved_slots_.emplace_back();
  SavedSlot& entry = saved_slots_[saved_count_++];
  entry.slot = slot;
  // A swap, not a copy: set_slot overwrites every field of the slot next, so
  // it may as well reuse the buffers of an old log entry.
  std::swap(entry.content, slots_[slot]);
}

void SearchState::rollback() {
  if (!logging_) return;
  // Users of the contents being thrown away first (some of them may have
  // been unassigned at the checkpoint), then the saved contents.
  for (size_t e = 0; e < saved_count_; ++e) {
    const int k = saved_slots_[e].slot;
    for (int u : slots_[k].users)
      if (slot_of_[u] == k) slot_of_[u] = pos_of_[u] = -1;
  }
  for (size_t e = 0; e < saved_count_; ++e) {
    SavedSlot& entry = saved_slots_[e];
    std::swap(slots_[entry.slot], entry.content);
    const std::vector<int>& users = slots_[entry.slot].users;
    for (size_t p = 0; p < users.size(); ++p) {
      slot_of_[users[p]] = entry.slot;
      pos_of_[users[p]] = static_cast<int>(p);
    }
  }
  std::swap(unassigned_, saved_unassigned_);
  std::swap(free_slots_, saved_free_slots_);
  sum_ot_ = saved_sum_ot_;
  top_ = saved_top_;
  end_trial();
}

void SearchState::commit() { end_trial(); }

void SearchState::end_trial() {
  for (size_t e = 0; e < saved_count_; ++e) saved_[saved_slots_[e].slot] = 0;
  saved_count_ = 0;
  logging_ = false;
}

SearchState::Snapshot SearchState::snapshot() const {
  Snapshot snap;
  snap.slot_users.reserve(slots_.size());
  for (const Slot& s : slots_) snap.slot_users.push_back(s.users);
  snap.unassigned = unassigned_;
  return snap;
}

void SearchState::restore(const Snapshot& snap) {
  end_trial();
  // Only the slots that differ are rebuilt; set_slot leaves a user that has
  // moved to a slot rebuilt earlier where it now is.
  for (int k = 0; k < num_slots(); ++k)
    if (slots_[k].users != snap.slot_users[k]) set_slot(k, snap.slot_users[k]);
  unassigned_ = snap.unassigned;
  refresh_totals();
}

bool SearchState::identical_to(const SearchState& o) const {
  return model_ == o.model_ && slots_ == o.slots_ && slot_of_ == o.slot_of_ && pos_of_ == o.pos_of_ &&
         unassigned_ == o.unassigned_ && free_slots_ == o.free_slots_ && sum_ot_ == o.sum_ot_ && top_ == o.top_;
}

void SearchState::check_consistency() const {
  auto fail = [](const std::string& what) { throw InternalError("search state inconsistent: " + what); };
  std::vector<int> seen(instance().num_nodes(), 0);
  for (int k = 0; k < num_slots(); ++k) {
    const Slot& s = slots_[k];
    for (size_t p = 0; p < s.users.size(); ++p) {
      const int u = s.users[p];
      if (slot_of_[u] != k || pos_of_[u] != static_cast<int>(p)) fail("position of user " + std::to_string(u));
      ++seen[u];
    }
    const Segment seg = model_->of(s.users);
    if (std::fabs(model_->figures(seg).ot - s.ot) > 1e-9) fail("OT of slot " + std::to_string(k));
    if (!s.users.empty() && (!model_->figures(seg).feasible || !model_->fits(seg, k)))
      fail("slot " + std::to_string(k) + " infeasible");
  }
  for (int u : unassigned_) ++seen[u];
  for (int u = 1; u < instance().num_nodes(); ++u)
    if (seen[u] != 1) fail("user " + std::to_string(u) + " seen " + std::to_string(seen[u]) + " times");
  // The totals, against a recomputation.
  double sum = 0;
  std::vector<int> free;
  for (int k = 0; k < num_slots(); ++k) {
    sum += slots_[k].ot;
    if (slots_[k].users.empty()) free.push_back(k);
  }
  if (std::fabs(sum - sum_ot_) > 1e-9) fail("sum of OT");
  std::vector<double> ots;
  for (const Slot& s : slots_) ots.push_back(s.ot);
  std::sort(ots.rbegin(), ots.rend());
  for (size_t t = 0; t < top_.size(); ++t) {
    const double expected = t < ots.size() ? ots[t] : 0;
    const int slot = top_[t].slot;
    if (std::fabs(top_[t].ot - expected) > 1e-9 || (t < ots.size() && (slot < 0 || slots_[slot].ot != top_[t].ot)))
      fail("top OT " + std::to_string(t));
  }
  const Instance& inst = instance();
  auto seats = [&](int k) { return inst.wheelchair_seats(k) + inst.normal_seats(k); };
  std::stable_sort(free.begin(), free.end(), [&](int x, int y) { return seats(x) < seats(y); });
  if (free != free_slots_) fail("free slots");
}

}  // namespace nctd
