#include "exact/column_generation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/errors.h"
#include "core/pairs.h"
#include "core/route_segment.h"
#include "exact/route_pool.h"
#include "exact/set_partition.h"
#include "milp/lp_session.h"

namespace nctd::exact {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Routes with rc below -kRcEps enter the master (above it, Clp could not
// tell them from its own columns). Pricing cuts a branch only when its bound
// is >= 0, so every route it did not see has rc >= 0; the Lagrangian bound
// uses the least rc seen, however small.
constexpr double kRcEps = 1e-7;  // Clp's own optimality tolerance

struct Column {
  std::vector<int> order;
  UserMask users = 0;
  double ot = 0;
  SeatCount seats;
  double rc = 0;
};

// Rows of the master: cover (user u: row u-1), max (n + u-1), vehicles (2n + t).
class Master {
 public:
  // Plans of interest have their max OT z in [z_lower, z_upper] (z_upper: the cap).
  Master(const Instance& inst, const Objective& objective, const VehicleRows& rows, double z_lower, double z_upper)
      : rows_(rows), n_(inst.num_users()), z_lower_(z_lower), z_upper_(z_upper), w_max_(objective.max_weight()) {
    mean_factor_ = objective.sum_weight(inst.num_vehicles());
    milp::LinearProgram lp;
    // Artificial columns: each user covered at a cost no plan reaches; only
    // there to keep the master feasible (a column more can only lower the LP).
    const double artificial = 1e4 * (1 + mean_factor_ * inst.num_vehicles() + w_max_);
    for (int u = 1; u <= n_; ++u) lp.add_col("artificial_" + inst.user_id(u), 0, milp::kInf, artificial, false);
    z_ = lp.add_col("z", z_lower, z_upper, w_max_, false);
    for (int u = 1; u <= n_; ++u) lp.add_row("cover_" + inst.user_id(u), {{u - 1, 1.0}}, 1, 1);
    for (int u = 1; u <= n_; ++u) lp.add_row("max_" + inst.user_id(u), {{z_, -1.0}}, -milp::kInf, 0);
    for (int t = 0; t < rows.size(); ++t)
      lp.add_row("vehicles_" + std::to_string(t), {}, -milp::kInf, rows.vehicles(t));
    session_ = std::make_unique<milp::LpSession>(lp);
  }

  double mean_factor() const { return mean_factor_; }

  // A route's column: (row, coefficient) terms.
  std::vector<milp::Term> terms_of(const Column& c) const {
    std::vector<milp::Term> terms;
    for (int u : c.order) terms.push_back({cover_row(u), 1.0});
    for (int u : c.order) terms.push_back({max_row(u), c.ot});
    const VehicleRows::KindSet fits = rows_.fits(c.seats);
    for (int t = 0; t < rows_.size(); ++t)
      if (rows_.holds(t, fits)) terms.push_back({vehicle_row(t), 1.0});
    for (size_t q = 0; q < cuts_.size(); ++q)
      if (in_cut(c.users, cuts_[q])) terms.push_back({cut_rows_[q], 1.0});
    return terms;
  }
  void add(const Column& c) {
    // No upper bound: cover = 1 keeps y <= 1.
    session_->add_column(0, milp::kInf, mean_factor_ * c.ot, terms_of(c));
    columns_.push_back(c);
  }
  // c_k - sum_i a_ik dual_i for route column k with the duals as Clp gives them.
  double reduced_cost(size_t k, const std::vector<double>& row_duals) const {
    double rc = mean_factor_ * columns_[k].ot;
    for (const milp::Term& t : terms_of(columns_[k])) rc -= t.coef * row_duals[t.col];
    return rc;
  }
  double z_lower() const { return z_lower_; }
  double z_upper() const { return z_upper_; }
  double w_max() const { return w_max_; }

  // A subset-row cut (Jepsen et al. 2008) on three users S: sum over the
  // routes holding at least two of them of y_r <= 1 (two such routes would
  // share a user). Valid for every plan, so the LP stays a relaxation.
  static bool in_cut(UserMask route, UserMask cut) { return __builtin_popcountll(route & cut) >= 2; }
  void add_cut(UserMask cut) {
    std::vector<milp::Term> terms;  // (column, coefficient)
    for (size_t k = 0; k < columns_.size(); ++k)
      if (in_cut(columns_[k].users, cut)) terms.push_back({first_route_column() + static_cast<int>(k), 1.0});
    cut_rows_.push_back(session_->add_row(-milp::kInf, 1, terms));
    cuts_.push_back(cut);
  }
  const std::vector<UserMask>& cuts() const { return cuts_; }
  int cut_row(size_t q) const { return cut_rows_[q]; }

  milp::LpSession& lp() { return *session_; }
  const std::vector<Column>& columns() const { return columns_; }
  int first_route_column() const { return n_ + 1; }  // after the artificials and z
  int cover_row(int u) const { return u - 1; }
  int max_row(int u) const { return n_ + u - 1; }
  int vehicle_row(int t) const { return 2 * n_ + t; }

 private:
  const VehicleRows& rows_;
  int n_;
  double z_lower_, z_upper_, w_max_;
  int z_ = 0;
  double mean_factor_ = 0;
  std::unique_ptr<milp::LpSession> session_;
  std::vector<Column> columns_;
  std::vector<UserMask> cuts_;
  std::vector<int> cut_rows_;
};

// The duals as pricing reads them.
struct Duals {
  std::vector<double> pi;     // per user (index u)
  std::vector<double> mu;     // per user: -(max-row dual) >= 0
  std::vector<double> sigma;  // per vehicle row: -(dual) >= 0
  // The subset-row cuts with a non-zero dual: the user set and -(dual) > 0.
  std::vector<std::pair<UserMask, double>> cuts;
};

Duals read_duals(const Instance& inst, Master& m, const VehicleRows& rows) {
  const std::vector<double> d = m.lp().row_duals();
  Duals out;
  const int n = inst.num_users();
  out.pi.assign(n + 1, 0);
  out.mu.assign(n + 1, 0);
  for (int u = 1; u <= n; ++u) {
    out.pi[u] = d[m.cover_row(u)];
    out.mu[u] = std::max(0.0, -d[m.max_row(u)]);  // <= 0 for a <= row, up to Clp's tolerance
  }
  for (int t = 0; t < rows.size(); ++t) out.sigma.push_back(std::max(0.0, -d[m.vehicle_row(t)]));
  for (size_t q = 0; q < m.cuts().size(); ++q)
    if (const double v = -d[m.cut_row(q)]; v > 0) out.cuts.push_back({m.cuts()[q], v});
  return out;
}

// The parts of a route's reduced cost: rc = (mean_factor + mu) OT - pi + vehicles + cuts.
struct DualSums {
  double pi = 0, mu = 0;
};
DualSums dual_sums(const Duals& duals, const std::vector<int>& order) {
  DualSums s;
  for (int u : order) {
    s.pi += duals.pi[u];
    s.mu += duals.mu[u];
  }
  return s;
}
// The cuts' part: only grows as users are appended (a cut that holds a route holds its extensions).
double cut_term(const Duals& duals, UserMask users) {
  double sum = 0;
  for (const auto& [cut, value] : duals.cuts)
    if (__builtin_popcountll(users & cut) >= 2) sum += value;
  return sum;
}
double vehicle_term(const VehicleRows& rows, const Duals& duals, VehicleRows::KindSet fits) {
  double sum = 0;
  for (int t = 0; t < rows.size(); ++t)
    if (rows.holds(t, fits)) sum += duals.sigma[t];
  return sum;
}

// The Lagrangian bound of the sign-corrected duals (valid for any duals with
// these signs, so it does not rest on Clp's tolerances): for a plan's point
// y (artificials 0, z its max OT in [z_lower, z_upper]),
//   f(y) = sum_j d_j y_j + sum_rows dual (A y) >= b.dual + sum_routes rc_r y_r + d_z z
// with rc_r >= min_rc over at most NV chosen routes and d_z = w_max - sum mu.
double lagrangian_bound(const Master& m, const VehicleRows& rows, const Duals& duals, double min_rc, int nv) {
  double b = 0;  // b.dual: cover rows 1, max rows 0, vehicle rows their vehicles, cut rows 1
  for (size_t u = 1; u < duals.pi.size(); ++u) b += duals.pi[u];
  for (int t = 0; t < rows.size(); ++t) b -= duals.sigma[t] * rows.vehicles(t);
  for (const auto& [cut, value] : duals.cuts) b -= value;
  double mu = 0;
  for (double v : duals.mu) mu += v;
  const double d_z = m.w_max() - mu;
  const double z_term = d_z >= 0 ? d_z * m.z_lower() : d_z * m.z_upper();  // -inf without an upper bound
  return b + nv * std::min(0.0, min_rc) + z_term;
}

class Pricer : public SequenceVisitor {
 public:
  Pricer(const Instance& inst, const VehicleRows& rows, const Duals& duals, double mean_factor, double cap,
         bool triangle, size_t limit)
      : rows_(rows), duals_(duals), mean_factor_(mean_factor), cap_(cap), triangle_(triangle), limit_(limit) {
    const int n = inst.num_users();
    for (int v = 0; v < inst.num_vehicles(); ++v) {
      max_seats_.wheelchair = std::max(max_seats_.wheelchair, int64_t{inst.wheelchair_seats(v)});
      max_seats_.normal = std::max(max_seats_.normal, int64_t{inst.normal_seats(v)});
    }
    pair_mask_ = partner_masks<UserMask>(inst, user_bit);
    seats_.assign(n + 1, SeatCount{});
    for (int u = 1; u <= n; ++u) {
      seats_[u] = segment_of(inst, u).seats;
      if (seats_[u].wheelchair + seats_[u].normal < 1) every_user_takes_a_seat_ = false;
      if (duals.pi[u] > 0) by_pi_.push_back(u);
    }
    std::sort(by_pi_.begin(), by_pi_.end(), [&](int a, int b) { return duals.pi[a] > duals.pi[b]; });
  }

  Visit visit(const std::vector<int>& order, UserMask users, const RouteSegment& seg, const RouteFigures& f) override {
    const auto [pi, mu] = dual_sums(duals_, order);
    const double factor = mean_factor_ + mu;
    const double vehicles = cached_vehicle_term(seg.seats) + cut_term(duals_, users);
    if (f.timing_feasible && f.ot <= cap_) {
      const double rc = factor * f.ot - pi + vehicles;
      min_rc_ = std::min(min_rc_, rc);
      if (rc < -kRcEps) {
        Column& c = found_[users];
        if (c.order.empty() || rc < c.rc) c = {order, users, f.ot, seg.seats, rc};
        if (found_.size() >= limit_) return Visit::Stop;
      }
    }
    // As the enumeration: with the triangle inequality a late return or an OT above the cap stays so.
    if (triangle_ && (!f.timing_feasible || f.ot > cap_)) return Visit::Prune;
    const double ot_floor = triangle_ ? f.ot : 0;
    const double bound = factor * ot_floor - pi - completion(users, seg.seats) + vehicles;
    return bound >= 0 ? Visit::Prune : Visit::Extend;
  }

  double min_rc() const { return min_rc_; }
  std::vector<Column> found() const {
    std::vector<Column> out;
    for (const auto& [mask, c] : found_) out.push_back(c);
    std::sort(out.begin(), out.end(),
              [](const Column& a, const Column& b) { return a.rc != b.rc ? a.rc < b.rc : a.users < b.users; });
    return out;
  }

 private:
  // sum over the vehicle rows holding a route of these seats of -dual: grows as fewer vehicles fit.
  double cached_vehicle_term(const SeatCount& seats) {
    const VehicleRows::KindSet fits = rows_.fits(seats);
    const auto it = vehicle_term_.find(fits);
    if (it != vehicle_term_.end()) return it->second;
    return vehicle_term_.emplace(fits, vehicle_term(rows_, duals_, fits)).first->second;
  }

  // At most the cover duals that appending users can add: the largest
  // positive ones of users not on board, compatible with those who are, who
  // fit the seats left on the largest vehicle, as many as seats are left
  // (every user takes a seat; otherwise all of them).
  double completion(UserMask users, const SeatCount& used) const {
    const SeatCount left{max_seats_.wheelchair - used.wheelchair, max_seats_.normal - used.normal};
    int64_t room = every_user_takes_a_seat_ ? left.wheelchair + left.normal : static_cast<int64_t>(by_pi_.size());
    UserMask conflicts = 0;
    for (UserMask rest = users; rest; rest &= rest - 1) conflicts |= pair_mask_[__builtin_ctzll(rest) + 1];
    double sum = 0;
    for (int u : by_pi_) {
      if (room <= 0) break;
      if ((users | conflicts) & user_bit(u)) continue;
      if (!seats_fit(seats_[u], left)) continue;
      sum += duals_.pi[u];
      --room;
    }
    return sum;
  }

  const VehicleRows& rows_;
  const Duals& duals_;
  double mean_factor_, cap_;
  bool triangle_;
  size_t limit_;
  SeatCount max_seats_;
  bool every_user_takes_a_seat_ = true;
  std::vector<UserMask> pair_mask_;
  std::vector<SeatCount> seats_;
  std::vector<int> by_pi_;
  std::map<VehicleRows::KindSet, double> vehicle_term_;
  std::unordered_map<UserMask, Column> found_;
  double min_rc_ = kInf;
};

// Every seat count some vehicle can carry: the needs whose fits-sets generate the vehicle rows.
std::vector<SeatCount> all_needs(const Instance& inst) {
  SeatCount most, users;  // the largest vehicle's seats; all users' seats together
  for (int v = 0; v < inst.num_vehicles(); ++v) {
    most.wheelchair = std::max(most.wheelchair, int64_t{inst.wheelchair_seats(v)});
    most.normal = std::max(most.normal, int64_t{inst.normal_seats(v)});
  }
  for (int u = 1; u <= inst.num_users(); ++u) users += segment_of(inst, u).seats;
  most.wheelchair = std::min(most.wheelchair, users.wheelchair);
  most.normal = std::min(most.normal, users.normal);
  std::vector<SeatCount> needs;
  for (int64_t w = 0; w <= most.wheelchair; ++w)
    for (int64_t n = 0; n <= most.normal; ++n) needs.push_back({w, n});
  return needs;
}

// The three-user subset-row cuts most violated by the master's point (by
// more than 1e-4), at most `limit`, none already in the master.
std::vector<UserMask> violated_cuts(Master& m, int n, int limit) {
  const std::vector<double> x = m.lp().values();
  std::vector<std::pair<UserMask, double>> used;  // routes at a positive value
  for (size_t k = 0; k < m.columns().size(); ++k)
    if (const double v = x[m.first_route_column() + static_cast<int>(k)]; v > 1e-9)
      used.push_back({m.columns()[k].users, v});
  std::vector<std::pair<double, UserMask>> found;
  for (int a = 1; a <= n; ++a)
    for (int b = a + 1; b <= n; ++b) {
      const UserMask ab = user_bit(a) | user_bit(b);
      double pair_sum = 0;  // only triples whose pairs appear together somewhere can be violated
      for (const auto& [users, v] : used)
        if ((users & ab) == ab) pair_sum += v;
      if (pair_sum <= 1e-9) continue;
      for (int c = b + 1; c <= n; ++c) {
        const UserMask cut = ab | user_bit(c);
        double lhs = 0;
        for (const auto& [users, v] : used)
          if (__builtin_popcountll(users & cut) >= 2) lhs += v;
        if (lhs > 1 + 1e-4) found.push_back({lhs, cut});
      }
    }
  std::sort(found.begin(), found.end(),
            [](const auto& p, const auto& q) { return p.first != q.first ? p.first > q.first : p.second < q.second; });
  std::vector<UserMask> out;
  for (const auto& [lhs, cut] : found) {
    if (static_cast<int>(out.size()) >= limit) break;
    if (std::find(m.cuts().begin(), m.cuts().end(), cut) == m.cuts().end()) out.push_back(cut);
  }
  return out;
}

// No route's OT exceeds this: travel + stay is the time from leaving the
// facility (at the earliest day_start - the longest leg out) to returning (by
// the latest arrive_by at the latest), each minute weighted at most max(w_t, w_s).
double largest_route_ot(const Instance& inst, const Objective& objective) {
  double leg = 0;
  for (int u = 1; u <= inst.num_users(); ++u) leg = std::max(leg, inst.travel(0, u));
  const double span = inst.day_end() - inst.day_start() + leg;
  return objective.route_cost_bound(span) * (1 + 1e-9) + 1e-9;
}

std::optional<Column> column_of(const Instance& inst, const Objective& objective, const std::vector<int>& order,
                                double cap) {
  if (order.empty()) return std::nullopt;
  const RouteSegment seg = segment_of(inst, order);
  const RouteFigures f = route_figures(inst, objective, seg);
  if (!f.timing_feasible || f.ot > cap) return std::nullopt;
  UserMask users = 0;
  for (int u : order) users |= user_bit(u);
  return Column{order, users, f.ot, seg.seats, 0};
}

}  // namespace

ColumnGenerationResult column_generation_bound(const Instance& inst, const ColumnGenerationOptions& o,
                                               StopToken& stop) {
  const auto start = std::chrono::steady_clock::now();
  if (inst.num_users() > kMaxUsers)
    throw InputError("users", "column generation prices routes as 64-bit user sets: at most " +
                                  std::to_string(kMaxUsers) + " users, this day has " +
                                  std::to_string(inst.num_users()));
  ColumnGenerationResult r;
  const int n = inst.num_users(), nv = inst.num_vehicles();
  if (n == 0) {
    r.converged = true;
    r.bound = 0;
    return r;
  }
  r.triangle = triangle_inequality_holds(inst);
  // Hall's rows over every seat count a route can have; a fleet with too many of them gets the one row
  // "at most NV routes" (fewer rows: a weaker but still valid relaxation).
  const VehicleRows rows = [&] {
    try {
      return VehicleRows(inst, all_needs(inst));
    } catch (const InputError&) {
      r.all_vehicle_rows = false;
      return VehicleRows(inst, {SeatCount{}});
    }
  }();
  Master master(inst, o.objective, rows, o.z_lower, std::min(o.ot_cap, largest_route_ot(inst, o.objective)));
  std::unordered_map<UserMask, double> in_master;  // user set -> least OT among its columns
  auto offer = [&](const Column& c) {
    const auto it = in_master.find(c.users);
    if (it != in_master.end() && it->second <= c.ot) return false;
    in_master[c.users] = c.ot;
    master.add(c);
    return true;
  };
  if (o.initial)
    for (const Route& route : o.initial->routes)
      if (auto c = column_of(inst, o.objective, route.users, o.ot_cap)) offer(*c);
  for (int u = 1; u <= n; ++u)
    if (auto c = column_of(inst, o.objective, {u}, o.ot_cap)) offer(*c);

  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (!stop.stop_requested()) {
    const Status s = master.lp().solve(stop);
    if (s != Status::Optimal) {
      if (s != Status::Interrupted)
        throw InternalError(std::string("column generation: the master LP ended ") + to_string(s));
      break;
    }
    ++r.iterations;
    r.lp_value = master.lp().objective();
    const Duals duals = read_duals(inst, master, rows);
    // The reduced costs of the master's columns must be Clp's: a wrong row or dual sign would make the bound
    // wrong. (Pricing then uses the duals with their signs corrected: lagrangian_bound.)
    {
      const std::vector<double> clp = master.lp().reduced_costs();
      const std::vector<double> raw = master.lp().row_duals();
      const std::vector<Column>& columns = master.columns();
      for (size_t k = 0; k < columns.size(); k += 1 + columns.size() / 64) {
        const double rc = master.reduced_cost(k, raw);
        const double theirs = clp[master.first_route_column() + static_cast<int>(k)];
        if (std::abs(rc - theirs) > 1e-6 * std::max(1.0, std::abs(theirs)))
          throw InternalError("column generation: reduced cost " + std::to_string(rc) + " but Clp's " +
                              std::to_string(theirs));
      }
    }
    Pricer pricer(inst, rows, duals, master.mean_factor(), o.ot_cap, r.triangle,
                  static_cast<size_t>(std::max(1, o.columns_per_pass)));
    const int first = 1 + (r.iterations - 1) % n;  // a different first user each pass: columns from all over
    const bool complete = for_each_sequence(inst, o.objective, pricer, stop, r.sequences, first);
    if (stop.stop_requested()) break;
    const std::vector<Column> found = pricer.found();
    if (complete) {
      ++r.complete_passes;
      r.bound = std::max(r.bound, lagrangian_bound(master, rows, duals, pricer.min_rc(), nv));
    }
    bool added = false;
    for (const Column& c : found) added = offer(c) || added;
    if (o.on_progress) {
      ProgressEvent e;
      e.seconds = stop.elapsed_s();
      e.iteration = r.iterations;
      e.bound = r.bound;
      o.on_progress(e);
    }
    if (!added) {  // nothing new below -kRcEps: solved over all routes when the pass was complete
      r.converged = complete;
      if (!complete || r.cut_rounds >= o.cut_rounds) break;
      // Then subset-row cuts that the LP's point violates, and solve again.
      const std::vector<UserMask> violated = violated_cuts(master, n, o.cuts_per_round);
      if (violated.empty()) break;
      for (UserMask cut : violated) master.add_cut(cut);
      ++r.cut_rounds;
      r.cuts += violated.size();
    }
  }
  r.columns = master.columns().size();
  r.seconds = seconds();
  return r;
}

MaxTermSplit max_term_split_bound(const Instance& inst, const ColumnGenerationOptions& o, double root_bound,
                                  double upper_bound, int solves, StopToken& stop) {
  MaxTermSplit r;
  r.bound = root_bound;
  if (!(o.objective.max_weight() > 0) || !std::isfinite(o.ot_cap) || !std::isfinite(upper_bound)) return r;
  struct Leaf {
    double lo, hi, bound;
  };
  std::vector<Leaf> leaves{{0.0, o.ot_cap, root_bound}};
  auto least = [&] {
    size_t k = 0;
    for (size_t j = 1; j < leaves.size(); ++j)
      if (leaves[j].bound < leaves[k].bound) k = j;
    return k;
  };
  while (r.solves + 2 <= solves && !stop.stop_requested()) {
    const size_t k = least();
    const Leaf leaf = leaves[k];
    // No plan better than the upper bound has its max OT here: nothing to gain by splitting it.
    if (leaf.bound >= upper_bound - Objective::kCostEps) break;
    const double mid = (leaf.lo + leaf.hi) / 2;
    leaves.erase(leaves.begin() + static_cast<long>(k));
    for (const auto& [lo, hi] : {std::pair{leaf.lo, mid}, std::pair{mid, leaf.hi}}) {
      ColumnGenerationOptions child = o;
      child.ot_cap = hi;
      child.z_lower = lo;
      child.on_progress = nullptr;
      const ColumnGenerationResult cg = column_generation_bound(inst, child, stop);
      ++r.solves;
      // A child's plans are the parent's too: the parent's bound holds for them as well.
      leaves.push_back({lo, hi, std::max(leaf.bound, cg.bound)});
    }
  }
  r.intervals = static_cast<int>(leaves.size());
  r.bound = std::min(leaves[least()].bound, upper_bound);
  r.bound = std::max(r.bound, root_bound);  // the root's bound holds for every plan
  return r;
}

}  // namespace nctd::exact
