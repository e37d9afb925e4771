#pragma once
// The paper's MILP (sec. 3) as a LinearProgram: 3-index arcs x^k_ij, pickup
// times t_i, return times t0_k, the s+/s- linearisation of staying time and z
// for MaxOT. See docs in model.cpp for each constraint family.
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "milp/linear_program.h"

namespace nctd::milp {

struct ModelOptions {
  // SPEC §2 (deviation): a vehicle may stay unused. true = the paper's
  // fac_in/fac_out equalities (every vehicle leaves the facility once).
  bool use_all_vehicles = false;
  // false: one M for every big-M constraint (the paper's M = 300), raised to
  // the smallest valid value when the instance needs more. true: each
  // constraint gets the smallest M valid for the variables' bounds.
  bool tight_big_m = false;
  double big_m = 300;
  // Off by default (the paper's model as written): aggregated stay rows per
  // user over the vehicle copies, valid for every plan (docs/EXACT.md,
  // "A stronger paper MILP"), that lift the LP bound:
  //   sum_k s-_ik >= -t_i,  sum_k s-_ik >= -L_i (1 - sum_k x^k_i0),  sum_k s+_ik >= t_i - L_i sum_k x^k_0i.
  bool strengthen = false;
};

// Upper bounds on the model's size, from the day's allowed arcs, in O(N^2)
// without building anything: the MILP refuses days it could not even hold.
struct ModelSize {
  double columns = 0, rows = 0, nonzeros = 0;
};
ModelSize estimate_model_size(const Instance& inst);

// Largest model built (about 50 bytes per nonzero across our rows, CBC's
// copy and its working matrices: some 0.5 GB). The paper's formulation is
// hopeless long before that (no N = 15 day proven in 300 s).
inline constexpr double kMaxModelNonzeros = 10e6;
// The largest big-M the MILP uses (minutes). Beyond it CBC's tolerances times
// M exceed the time tolerance, and its "optimal" and "infeasible" became
// wrong in tests (M = 1e10 called a feasible day infeasible, 1e12 called a
// plan 11 % above the optimum optimal); a day whose times need more is
// refused (Model's constructor), as is --big-m above it.
inline constexpr double kMaxBigM = 1e5;

class Model {
 public:
  Model(const Instance& inst, const ModelOptions& opt, const Objective& objective);
  // With the instance's own weights.
  Model(const Instance& inst, const ModelOptions& opt) : Model(inst, opt, Objective::of(inst)) {}

  const Instance& instance() const { return inst_; }
  const Objective& objective() const { return objective_; }
  const LinearProgram& lp() const { return lp_; }

  // Column indices; x() is -1 for arcs without a variable (i == j, or the
  // visiting restriction forbids i -> j).
  int x(int k, int i, int j) const { return x_[(static_cast<size_t>(k) * nodes_ + i) * nodes_ + j]; }
  int t(int i) const { return t_[i]; }
  int t0(int k) const { return t0_[k]; }
  int s_plus(int j, int k) const { return sp_[static_cast<size_t>(k) * nodes_ + j]; }
  int s_minus(int i, int k) const { return sm_[static_cast<size_t>(k) * nodes_ + i]; }
  int z() const { return z_; }
  // SPEC §8 deviation weight (beyond the paper; only when the objective
  // prices it, else -1): dev_i >= |t_i - TS_i|, and dev_ik = dev_i when k
  // serves i (0 otherwise) for the MaxOT rows.
  int deviation(int i) const { return dev_.empty() ? -1 : dev_[i]; }
  int deviation_on(int i, int k) const { return dev_on_.empty() ? -1 : dev_on_[static_cast<size_t>(k) * nodes_ + i]; }
  // MTZ position column of user i, or -1: only users on a zero-lag arc
  // (task_i + c_ij ~ 0) get one, see model.cpp.
  int order(int i) const { return order_.empty() ? -1 : order_[i]; }

  // Model time = clock minutes - time_shift() (SPEC §4: the day's earliest
  // window opens at 0).
  double time_shift() const { return shift_; }

  // Largest M any constraint needs to be valid for this instance's bounds,
  // the largest M actually written, and whether the requested global M was
  // too small and had to be raised.
  double big_m_required() const { return big_m_required_; }
  double big_m_used() const { return big_m_used_; }
  bool big_m_raised() const { return big_m_raised_; }

 private:
  void build(double global_m);

  const Instance& inst_;
  ModelOptions opt_;
  Objective objective_;
  int nodes_ = 0;
  double shift_ = 0;
  LinearProgram lp_;
  std::vector<int> x_, t_, t0_, sp_, sm_, order_, dev_, dev_on_;
  int z_ = -1;
  double big_m_required_ = 0, big_m_used_ = 0;
  bool big_m_raised_ = false;
};

}  // namespace nctd::milp
