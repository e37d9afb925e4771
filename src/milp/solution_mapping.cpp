#include "milp/solution_mapping.h"

#include <algorithm>
#include <cmath>

#include "core/evaluator.h"

namespace nctd::milp {

std::vector<double> encode_solution(const Model& model, const Solution& sol) {
  const Instance& in = model.instance();
  const LinearProgram& lp = model.lp();
  std::vector<double> v(lp.num_cols(), 0.0);
  // Columns not set below (x of unused arcs, s of unlinked users) stay 0;
  // t of users of no route (an incomplete plan) sit at their window opening.
  for (int i = 1; i <= in.num_users(); ++i) {
    v[model.t(i)] = lp.col_lb[model.t(i)];
    if (model.order(i) >= 0) v[model.order(i)] = lp.col_lb[model.order(i)];
    if (model.deviation(i) >= 0) v[model.deviation(i)] = std::fabs(in.earliest(i) - in.requested(i));
  }
  auto set = [&](int col, double value) {
    if (col >= 0) v[col] = value;
  };
  double max_ot = 0;
  for (const Route& r : sol.routes) {
    if (r.users.empty() || r.vehicle == kNoVehicle) continue;
    const int k = r.vehicle;
    const RouteSchedule s = route_schedule(in, model.objective(), r.users, in.shift(k));
    const size_t m = r.users.size();
    set(model.x(k, 0, r.users.front()), 1);
    set(model.x(k, r.users.back(), 0), 1);
    for (size_t p = 0; p < m; ++p) {
      const int u = r.users[p];
      set(model.t(u), s.pickups[p] - model.time_shift());
      set(model.order(u), double(p + 1));
      const double dev = std::fabs(s.pickups[p] - in.requested(u));
      set(model.deviation(u), dev);
      set(model.deviation_on(u, k), dev);
      if (p > 0) set(model.s_plus(u, k), s.pickups[p] - model.time_shift());
      if (p + 1 < m) {
        set(model.x(k, u, r.users[p + 1]), 1);
        set(model.s_minus(u, k), -(s.pickups[p] - model.time_shift()));
      }
    }
    set(model.t0(k), s.return_time - model.time_shift());
    max_ot = std::max(max_ot, operating_time(model.objective(), s));
  }
  v[model.z()] = max_ot;
  return v;
}

std::optional<Solution> decode_solution(const Model& model, const std::vector<double>& values, std::string* error) {
  const Instance& in = model.instance();
  const int n = in.num_users();
  auto on = [&](int k, int i, int j) {
    const int c = model.x(k, i, j);
    return c >= 0 && values[c] > 0.5;
  };
  Solution sol;
  std::vector<int> seen(n + 1, 0);
  int covered = 0;
  for (int k = 0; k < in.num_vehicles(); ++k) {
    Route r{k, {}};
    int at = 0;
    // Follow the unique successor until back at the facility; the step cap
    // guards against a malformed vector.
    for (int step = 0; step <= n; ++step) {
      int next = -1;
      for (int j = 0; j <= n && next < 0; ++j)
        if (j != at && on(k, at, j)) next = j;
      if (next <= 0) break;
      if (seen[next]++) {
        if (error) *error = "user " + in.user_id(next) + " is visited twice in the MILP solution";
        return std::nullopt;
      }
      ++covered;
      r.users.push_back(next);
      at = next;
    }
    if (!r.users.empty()) sol.routes.push_back(std::move(r));
  }
  if (covered != n) {
    if (error)
      *error = "the MILP solution's arcs reach " + std::to_string(covered) + " of " + std::to_string(n) +
               " users from the facility (a subtour)";
    return std::nullopt;
  }
  return sol;
}

}  // namespace nctd::milp
