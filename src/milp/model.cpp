#include "milp/model.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace nctd::milp {

namespace {

std::string node_name(int i) { return std::to_string(i); }

}  // namespace

ModelSize estimate_model_size(const Instance& inst) {
  const double n = inst.num_users(), k = inst.num_vehicles();
  double arcs = 2 * n;  // facility legs
  for (int i = 1; i <= inst.num_users(); ++i)
    for (int j = 1; j <= inst.num_users(); ++j)
      if (i != j && inst.arc_allowed(i, j)) ++arcs;
  ModelSize s;
  s.columns = k * arcs + n + k + 2 * k * n + 1 + n;  // x, t, t0, s+/s-, z, MTZ positions at most
  s.rows = 2 * n + 2 * k + k * n + 2 * k + k * inst.spec().incompatible.size() + arcs + 8 * k * n + k + arcs;
  // Each x^k_ij enters the cover, flow, facility, capacity, arrival, stay
  // (3 + 3), time, MTZ, incompatibility and MaxOT rows: at most 16 times.
  s.nonzeros = 16 * k * arcs + 12 * k * n + 3 * arcs;
  return s;
}

Model::Model(const Instance& inst, const ModelOptions& opt, const Objective& objective)
    : inst_(inst), opt_(opt), objective_(objective) {
  inst.require_pickup_form("the MILP");
  nodes_ = inst.num_nodes();
  shift_ = inst.day_start();
  build(opt.big_m);
  // A too-small M silently cuts optima (SPEC §4). We raise it rather than
  // refuse: the model stays the paper's, only with a valid constant.
  if (big_m_required_ > kMaxBigM)
    throw InputError("--method",
                     "the MILP of this day needs a big-M of " + std::to_string(std::lround(big_m_required_)) +
                         " minutes (its times span that far), above " + std::to_string(std::lround(kMaxBigM)) +
                         ", beyond which CBC's answers cannot be trusted; use --method search");
  if (!opt.tight_big_m && big_m_required_ > opt.big_m) {
    build(std::ceil(big_m_required_));
    big_m_raised_ = true;
  }
}

// Formulation (paper sec. 3), times shifted by day_start(); eps of the paper's
// (sp1)-(sm3) is 0 (the bounds are exact).
void Model::build(double global_m) {
  const Instance& in = inst_;
  const Params& p = in.params();
  const Weights& w = objective_.weights();
  const int n = in.num_users(), K = in.num_vehicles();
  lp_ = LinearProgram{};
  x_.assign(static_cast<size_t>(K) * nodes_ * nodes_, -1);
  t_.assign(nodes_, -1);
  t0_.assign(K, -1);
  sp_.assign(static_cast<size_t>(K) * nodes_, -1);
  sm_.assign(static_cast<size_t>(K) * nodes_, -1);
  order_.clear();
  dev_.clear();
  dev_on_.clear();
  big_m_required_ = 0;
  big_m_used_ = 0;

  // Every big-M goes through here: `required` is the least M for which the
  // constraint is slack whenever its binaries switch it off.
  auto big_m = [&](double required) {
    required = std::max(0.0, required);
    big_m_required_ = std::max(big_m_required_, required);
    const double m = opt_.tight_big_m ? required : global_m;
    big_m_used_ = std::max(big_m_used_, m);
    return m;
  };

  auto E = [&](int i) { return in.earliest(i) - shift_; };
  auto L = [&](int i) { return in.latest(i) - shift_; };
  auto G = [&](int j) { return in.arrive_by(j) - p.beta - shift_; };  // latest return with j on board
  double return_ub = 0;
  for (int j = 1; j <= n; ++j) return_ub = std::max(return_ub, G(j));

  // --- columns ---
  // The objective's weights on the sum and the max of the OT_k (w_mean / K and w_max, or 1 and 0 for the total).
  const double mean_w = objective_.sum_weight(K);
  // OT_k's coefficient on x^k_ij: travel plus the arc's constant part of stay, and the vehicle's cost on the
  // arc that leaves the facility (docs/VRPTW.md).
  auto arc_ot = [&](int i, int j) {
    double stay = 0;
    if (i == 0 && j != 0) stay = in.task(j);
    if (i != 0 && j != 0) stay = in.task(j) - in.task(i) - in.travel(i, j);
    return w.travel * in.travel(i, j) + w.stay * stay + (i == 0 && j != 0 ? w.vehicle : 0.0);
  };
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < nodes_; ++i)
      for (int j = 0; j < nodes_; ++j) {
        if (i == j || !in.arc_allowed(i, j)) continue;  // visiting restriction: no variable
        x_[(static_cast<size_t>(k) * nodes_ + i) * nodes_ + j] = lp_.add_col(
            "x_k" + std::to_string(k) + "_" + node_name(i) + "_" + node_name(j), 0, 1, mean_w * arc_ot(i, j), true);
      }
  for (int i = 1; i <= n; ++i) t_[i] = lp_.add_col("t_" + node_name(i), E(i), L(i), 0, false);
  for (int k = 0; k < K; ++k) t0_[k] = lp_.add_col("t0_k" + std::to_string(k), 0, return_ub, 0, false);
  // s+_jk = t_j when j has a user predecessor on k, else 0; s-_ik = -t_i when
  // i has a user successor on k, else 0. Their bounds need M >= L (checked below).
  for (int k = 0; k < K; ++k)
    for (int j = 1; j <= n; ++j) {
      sp_[static_cast<size_t>(k) * nodes_ + j] =
          lp_.add_col("sp_" + node_name(j) + "_k" + std::to_string(k), 0, L(j), mean_w * w.stay, false);
      sm_[static_cast<size_t>(k) * nodes_ + j] =
          lp_.add_col("sm_" + node_name(j) + "_k" + std::to_string(k), -L(j), 0, mean_w * w.stay, false);
    }
  z_ = lp_.add_col("z", 0, kInf, objective_.max_weight(), false);
  // Deviation (SPEC §8): dev_i is at most the farther window bound from TS_i; each user is on one route, so the
  // mean term takes sum_i dev_i, the MaxOT row of k only those k serves (dev_ik).
  auto TS = [&](int i) { return in.requested(i) - shift_; };
  auto max_dev = [&](int i) { return std::max(std::fabs(TS(i) - E(i)), std::fabs(L(i) - TS(i))); };
  if (objective_.prices_deviation()) {
    dev_.assign(nodes_, -1);
    for (int i = 1; i <= n; ++i)
      dev_[i] = lp_.add_col("dev_" + node_name(i), 0, max_dev(i), mean_w * w.deviation, false);
    if (objective_.max_weight() > 0) {
      dev_on_.assign(static_cast<size_t>(K) * nodes_, -1);
      for (int k = 0; k < K; ++k)
        for (int i = 1; i <= n; ++i)
          dev_on_[static_cast<size_t>(k) * nodes_ + i] =
              lp_.add_col("dev_" + node_name(i) + "_k" + std::to_string(k), 0, max_dev(i), 0, false);
    }
  }

  // --- helpers for sums of arcs ---
  auto arcs_into = [&](int k, int j, bool users_only) {  // x^k_ij over i
    std::vector<Term> ts;
    for (int i = users_only ? 1 : 0; i < nodes_; ++i)
      if (int c = x(k, i, j); c >= 0) ts.push_back({c, 1.0});
    return ts;
  };
  auto arcs_out_of = [&](int k, int i, bool users_only) {  // x^k_ij over j
    std::vector<Term> ts;
    for (int j = users_only ? 1 : 0; j < nodes_; ++j)
      if (int c = x(k, i, j); c >= 0) ts.push_back({c, 1.0});
    return ts;
  };
  auto scaled = [](std::vector<Term> ts, double f) {
    for (Term& t : ts) t.coef *= f;
    return ts;
  };
  auto join = [](std::vector<Term> a, const std::vector<Term>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::string ks = "_k";

  // --- cover: in- and out-degree 1 over all vehicles (facility included) ---
  for (int j = 1; j <= n; ++j) {
    std::vector<Term> in_terms, out_terms;
    for (int k = 0; k < K; ++k) {
      in_terms = join(in_terms, arcs_into(k, j, false));
      out_terms = join(out_terms, arcs_out_of(k, j, false));
    }
    lp_.add_row("in_" + node_name(j), in_terms, 1, 1);
    lp_.add_row("out_" + node_name(j), out_terms, 1, 1);
  }
  // --- facility: each vehicle leaves at most once (exactly once in the
  // paper's form) and comes back as often as it leaves ---
  for (int k = 0; k < K; ++k) {
    const std::string kk = ks + std::to_string(k);
    const std::vector<Term> out0 = arcs_out_of(k, 0, false), in0 = arcs_into(k, 0, false);
    if (opt_.use_all_vehicles) {
      lp_.add_row("fac_out" + kk, out0, 1, 1);
      lp_.add_row("fac_in" + kk, in0, 1, 1);
    } else {
      lp_.add_row("fac_out" + kk, out0, -kInf, 1);
      lp_.add_row("fac_in" + kk, join(in0, scaled(out0, -1)), 0, 0);
    }
    // --- flow conservation per user and vehicle ---
    for (int j = 1; j <= n; ++j)
      lp_.add_row("flow_" + node_name(j) + kk, join(arcs_into(k, j, false), scaled(arcs_out_of(k, j, false), -1)), 0,
                  0);
  }
  // --- capacity: seats of each kind taken by the users on k (companions count) ---
  for (int k = 0; k < K; ++k) {
    std::vector<Term> wheel, normal;
    for (int j = 1; j <= n; ++j) {
      std::vector<Term>& seats_of_kind = in.wheelchair(j) ? wheel : normal;
      seats_of_kind = join(seats_of_kind, scaled(arcs_into(k, j, false), in.seats(j)));
    }
    lp_.add_row("capW" + ks + std::to_string(k), wheel, -kInf, in.wheelchair_seats(k));
    lp_.add_row("capN" + ks + std::to_string(k), normal, -kInf, in.normal_seats(k));
  }
  // --- incompatibility: xhat_ik + xhat_jk <= 1 ---
  for (int i = 1; i <= n; ++i)
    for (int j : in.incompatible_with(i)) {
      if (j <= i) continue;
      for (int k = 0; k < K; ++k)
        lp_.add_row("inc_" + node_name(i) + "_" + node_name(j) + ks + std::to_string(k),
                    join(arcs_into(k, i, false), arcs_into(k, j, false)), -kInf, 1);
    }
  // --- time (timedep1): t_i + task_i + c_ij - M(1 - sum_k x^k_ij) <= t_j for
  // user arcs. Arcs from the facility get none: the departure time is free
  // (SPEC §3, the vehicle leaves in time), which is why the paper's t_0 is absent.
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) {
      if (i == j || !in.arc_allowed(i, j)) continue;
      const double lag = in.task(i) + in.travel(i, j);
      const double m = big_m(L(i) + lag - E(j));
      std::vector<Term> ts{{t(i), 1.0}, {t(j), -1.0}};
      for (int k = 0; k < K; ++k) ts.push_back({x(k, i, j), m});
      lp_.add_row("time_" + node_name(i) + "_" + node_name(j), ts, -kInf, m - lag);
    }
  // --- zero-lag arcs: when task_i + c_ij is (close to) 0 the time rows allow
  // t_i = t_j, so a cycle of such arcs (two users at one address, task 0)
  // would pass as a subtour. MTZ position rows on those arcs alone close the
  // gap: a cycle with any positive-lag arc already breaks the time order.
  constexpr double kZeroLag = 1e-3;
  auto zero_lag = [&](int i, int j) { return in.task(i) + in.travel(i, j) <= kZeroLag; };
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) {
      if (i == j || !in.arc_allowed(i, j) || !zero_lag(i, j)) continue;
      if (order_.empty()) order_.assign(nodes_, -1);
      for (int u : {i, j})
        if (order_[u] < 0) order_[u] = lp_.add_col("u_" + node_name(u), 1, n, 0, false);
    }
  for (int i = 1; i <= n && !order_.empty(); ++i)
    for (int j = 1; j <= n; ++j) {
      if (i == j || !in.arc_allowed(i, j) || !zero_lag(i, j)) continue;
      // u_i - u_j + n * sum_k x^k_ij <= n - 1
      std::vector<Term> ts{{order_[i], 1.0}, {order_[j], -1.0}};
      for (int k = 0; k < K; ++k) ts.push_back({x(k, i, j), double(n)});
      lp_.add_row("mtz_" + node_name(i) + "_" + node_name(j), ts, -kInf, n - 1);
    }
  for (int k = 0; k < K; ++k) {
    const std::string kk = ks + std::to_string(k);
    for (int i = 1; i <= n; ++i) {
      // --- arrival (timearr1): t_i + task_i + c_i0 - M(1 - x^k_i0) <= t0_k ---
      const double lag = in.task(i) + in.travel(i, 0);
      const double m1 = big_m(L(i) + lag - 0.0);
      lp_.add_row("arr_lo_" + node_name(i) + kk, {{t(i), 1.0}, {t0(k), -1.0}, {x(k, i, 0), m1}}, -kInf, m1 - lag);
      // --- arrival (timearr2): t0_k <= TG_i - beta + M(1 - xhat_ik) ---
      const double m2 = big_m(return_ub - G(i));
      lp_.add_row("arr_hi_" + node_name(i) + kk, join({{t0(k), 1.0}}, scaled(arcs_into(k, i, false), m2)), -kInf,
                  m2 + G(i));
      // --- ride limit (SPEC §8, beyond the paper): t0_k - t_i <= R_i + M(1 - xhat_ik) ---
      // t0_k only bounds the return from above, and the min-waiting schedule the evaluator takes gives each
      // user its shortest ride, so a plan that passes here passes there.
      if (std::isfinite(in.max_ride(i))) {
        const double m3 = big_m(return_ub - E(i) - in.max_ride(i));
        lp_.add_row("ride_" + node_name(i) + kk, join({{t0(k), 1.0}, {t(i), -1.0}}, scaled(arcs_into(k, i, false), m3)),
                    -kInf, in.max_ride(i) + m3);
      }
      // --- fixed vehicle (SPEC §8 Locks): no other vehicle visits i ---
      if (in.fixed_vehicle(i) >= 0 && in.fixed_vehicle(i) != k)
        lp_.add_row("fixed_" + node_name(i) + kk, arcs_into(k, i, false), -kInf, 0);
      // --- shift start (docs/PROBLEM.md): a first pickup no earlier than start + c_0i: t_i >= start + c_0i -
      // M(1 - x^k_0i) ---
      const VehicleShift& shift = in.shift(k);
      if (std::isfinite(shift.start) && x(k, 0, i) >= 0) {
        const double earliest = shift.start - shift_ + in.travel(0, i);
        const double m4 = big_m(earliest - E(i));
        if (earliest > E(i))
          lp_.add_row("shift_start_" + node_name(i) + kk, {{t(i), -1.0}, {x(k, 0, i), m4}}, -kInf, m4 - earliest);
      }
    }
    // --- shift end: back by it when k leaves at all: t0_k <= end + M(1 - sum_j x^k_0j) ---
    if (const double end = in.shift(k).end - shift_; end < return_ub) {
      const double m5 = big_m(return_ub - end);
      lp_.add_row("shift_end" + kk, join({{t0(k), 1.0}}, scaled(arcs_out_of(k, 0, false), m5)), -kInf, end + m5);
    }
    // --- stay linearisation (sp1)-(sm3); y = sum_i x^k_ij over users i ---
    for (int j = 1; j <= n; ++j) {
      const std::vector<Term> pred = arcs_into(k, j, true), succ = arcs_out_of(k, j, true);
      const int sp = s_plus(j, k), sm = s_minus(j, k);
      const std::string jk = node_name(j) + kk;
      // Required M for each: the largest slack needed when y = 0 (or y = 1 for
      // sp1/sm1), from t_j in [E_j, L_j] and s+ = 0 / s- = 0 when switched off.
      const double m_sp1 = big_m(L(j)), m_sp2 = big_m(-E(j)), m_sp3 = big_m(L(j));
      lp_.add_row("sp1_" + jk, join({{sp, 1.0}}, scaled(pred, -m_sp1)), -kInf, 0);
      lp_.add_row("sp2_" + jk, join({{sp, 1.0}, {t(j), -1.0}}, scaled(pred, m_sp2)), -kInf, m_sp2);
      lp_.add_row("sp3_" + jk, join({{sp, 1.0}, {t(j), -1.0}}, scaled(pred, -m_sp3)), -m_sp3, kInf);
      const double m_sm1 = big_m(L(j)), m_sm2 = big_m(-E(j)), m_sm3 = big_m(L(j));
      lp_.add_row("sm1_" + jk, join({{sm, 1.0}}, scaled(succ, m_sm1)), 0, kInf);
      lp_.add_row("sm2_" + jk, join({{sm, 1.0}, {t(j), 1.0}}, scaled(succ, -m_sm2)), -m_sm2, kInf);
      lp_.add_row("sm3_" + jk, join({{sm, 1.0}, {t(j), 1.0}}, scaled(succ, m_sm3)), -kInf, m_sm3);
    }
    // --- MaxOT: z >= OT_k ---
    std::vector<Term> ot{{z_, 1.0}};
    for (int i = 0; i < nodes_; ++i)
      for (int j = 0; j < nodes_; ++j)
        if (int c = x(k, i, j); c >= 0) ot.push_back({c, -arc_ot(i, j)});
    for (int j = 1; j <= n; ++j) {
      ot.push_back({s_plus(j, k), -w.stay});
      ot.push_back({s_minus(j, k), -w.stay});
      if (int d = deviation_on(j, k); d >= 0) ot.push_back({d, -w.deviation});
    }
    lp_.add_row("maxot" + kk, ot, 0, kInf);
    // --- deviation on k: dev_jk >= dev_j - M(1 - xhat_jk) ---
    for (int j = 1; j <= n && !dev_on_.empty(); ++j) {
      const double m = max_dev(j);
      lp_.add_row("devk_" + node_name(j) + kk,
                  join({{deviation_on(j, k), 1.0}, {deviation(j), -1.0}}, scaled(arcs_into(k, j, false), -m)), -m,
                  kInf);
    }
  }
  // --- deviation (SPEC §8): dev_i >= t_i - TS_i and dev_i >= TS_i - t_i ---
  for (int i = 1; i <= n && !dev_.empty(); ++i) {
    lp_.add_row("dev_lo_" + node_name(i), {{deviation(i), 1.0}, {t(i), -1.0}}, -TS(i), kInf);
    lp_.add_row("dev_hi_" + node_name(i), {{deviation(i), 1.0}, {t(i), 1.0}}, TS(i), kInf);
  }
  if (opt_.strengthen) {
    // --- aggregated stay rows (ModelOptions::strengthen; validity in docs/EXACT.md). In a plan exactly one
    // vehicle k serves i, so sum_k s-_ik is -t_i (i has a user successor) or 0, and sum_k s+_ik is t_i (a
    // user predecessor) or 0; sum_k x^k_i0 = 1 exactly when i is last, sum_k x^k_0i = 1 when it is first.
    for (int i = 1; i <= n; ++i) {
      std::vector<Term> sm_sum, sp_sum, last, first;
      for (int k = 0; k < K; ++k) {
        sm_sum.push_back({s_minus(i, k), 1.0});
        sp_sum.push_back({s_plus(i, k), 1.0});
        if (int c = x(k, i, 0); c >= 0) last.push_back({c, -L(i)});
        if (int c = x(k, 0, i); c >= 0) first.push_back({c, L(i)});
      }
      lp_.add_row("agg_sm_t_" + node_name(i), join(sm_sum, {{t(i), 1.0}}), 0, kInf);  // sum s- + t_i >= 0
      lp_.add_row("agg_sm_last_" + node_name(i), join(sm_sum, last), -L(i), kInf);    // sum s- - L_i x_i0 >= -L_i
      lp_.add_row("agg_sp_first_" + node_name(i), join(join(sp_sum, {{t(i), -1.0}}), first), 0,
                  kInf);  // sum s+ - t_i + L_i x_0i >= 0
    }
  }
}

}  // namespace nctd::milp
