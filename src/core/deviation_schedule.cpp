#include "core/deviation_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/errors.h"
#include "core/objective.h"
#include "core/tolerance.h"

namespace nctd {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Slopes are sums of +-w_stay and +-2 w_dev: one within a few ulps of them is
// zero (so the tolerances scale with the weights, which may reach 1e6).
constexpr double kSlopeEps = 1e-12;

// A convex piecewise-linear function on [lo, hi] (hi may be +inf): its value
// at lo, its slope right of lo, and the points inside where the slope rises.
struct Convex {
  double lo = 0, hi = kInf;
  double at_lo = 0;
  double slope = 0;
  std::vector<std::pair<double, double>> kinks;  // (x, rise > 0), lo < x < hi, ascending
  double slope_eps = kSlopeEps;                  // a slope within it is flat

  void add_linear(double a) {
    at_lo += a * lo;
    slope += a;
  }
  // + w * |t - c|
  void add_abs(double w, double c) {
    at_lo += w * std::fabs(lo - c);
    if (c <= lo) {
      slope += w;
      return;
    }
    slope -= w;
    if (c < hi) {
      auto at = std::upper_bound(kinks.begin(), kinks.end(), c, [](double x, const auto& k) { return x < k.first; });
      kinks.insert(at, {c, 2 * w});
    }
  }
  double value(double x) const {
    double v = at_lo, s = slope, at = lo;
    for (const auto& [k, rise] : kinks) {
      if (k >= x) break;
      v += s * (k - at);
      at = k;
      s += rise;
    }
    return v + s * (x - at);
  }
  // Narrows the domain to [lo, hi] ∩ [new_lo, new_hi]; false when that is
  // empty by more than the time tolerance (a gap within it collapses to a point).
  bool restrict(double new_lo, double new_hi) {
    new_lo = std::max(new_lo, lo);
    new_hi = std::min(new_hi, hi);
    if (new_lo > new_hi) {
      if (new_lo - new_hi > kTimeEps) return false;
      new_hi = new_lo;
    }
    if (new_lo > lo) {
      at_lo = value(new_lo);
      size_t folded = 0;
      while (folded < kinks.size() && kinks[folded].first <= new_lo) slope += kinks[folded++].second;
      kinks.erase(kinks.begin(), kinks.begin() + static_cast<std::ptrdiff_t>(folded));
      lo = new_lo;
    }
    hi = new_hi;
    while (!kinks.empty() && kinks.back().first >= hi) kinks.pop_back();
    return true;
  }
  // The interval of minimisers [left, right].
  std::pair<double, double> argmin() const {
    double s = slope, at = lo;
    size_t i = 0;
    while (s < -slope_eps) {
      if (i == kinks.size()) return {hi, hi};
      at = kinks[i].first;
      s += kinks[i++].second;
    }
    const double left = at;
    while (s <= slope_eps) {
      if (i == kinks.size()) return {left, hi};
      at = kinks[i].first;
      s += kinks[i++].second;
    }
    return {left, at};
  }
  // Becomes t -> min over u <= t - shift of this(u): the cost of the users
  // so far when the next one is fetched at t, the vehicle waiting as needed.
  // In place (the search calls this for every scored move).
  void prefix_min_shift(double shift) {
    const double left = argmin().first;
    if (left <= lo) {  // non-decreasing: flat from the start
      slope = 0;
      kinks.clear();
    } else {
      double before = slope;
      size_t keep = 0;
      for (; keep < kinks.size() && kinks[keep].first < left; ++keep) {
        before += kinks[keep].second;
        kinks[keep].first += shift;
      }
      kinks.resize(keep);
      kinks.push_back({left + shift, -before});  // flat from the minimiser on
    }
    lo += shift;
    hi = kInf;
  }
};

// The route's chain: bounds per pickup, requested times, and the least gap
// s_j (task + travel) from pickup j to pickup j+1.
struct Chain {
  std::vector<double> lo, hi, requested, gap;
  double w_stay = 0, w_dev = 0;
};

// Minimises w_stay * (t_m - t_1) + w_dev * sum |t_j - TS_j| over the chain
// by the forward dynamic program; the last pickup takes its earliest
// optimum and each earlier one the latest optimum that reaches the next.
// Scratch reused across calls (no allocation per scored move), one per thread.
struct Scratch {
  Chain chain, fixed;
  Convex g;
  std::vector<double> latest_best, t, tt, offset, reach, candidates;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

bool solve_chain(const Chain& c, std::vector<double>& t, double& value) {
  const size_t m = c.lo.size();
  Scratch& s = scratch();
  std::vector<double>& latest_best = s.latest_best;
  latest_best.resize(m);
  Convex& g = s.g;
  g.kinks.clear();
  g.at_lo = g.slope = 0;
  g.slope_eps = kSlopeEps * std::max(1.0, c.w_stay + 2 * c.w_dev);
  g.lo = c.lo[0];
  g.hi = c.hi[0];
  if (g.lo > g.hi) {
    if (g.lo - g.hi > kTimeEps) return false;
    g.hi = g.lo;
  }
  g.add_linear(-c.w_stay);
  g.add_abs(c.w_dev, c.requested[0]);
  for (size_t j = 1; j < m; ++j) {
    latest_best[j - 1] = g.argmin().second;
    g.prefix_min_shift(c.gap[j - 1]);
    g.add_abs(c.w_dev, c.requested[j]);
    if (!g.restrict(c.lo[j], c.hi[j])) return false;
  }
  g.add_linear(c.w_stay);
  t.resize(m);
  t[m - 1] = g.argmin().first;
  value = g.value(t[m - 1]);
  for (size_t j = m - 1; j-- > 0;) t[j] = std::min(t[j + 1] - c.gap[j], latest_best[j]);
  return true;
}

}  // namespace

double deviation_of(const Instance& inst, std::span<const int> users, std::span<const double> pickups) {
  double d = 0;
  for (size_t p = 0; p < users.size(); ++p) d += std::fabs(pickups[p] - inst.requested(users[p]));
  return d;
}

DeviationChoice deviation_schedule(const Instance& inst, double w_stay, double w_dev, std::span<const int> users,
                                   std::vector<double>* pickups, const VehicleShift& shift) {
  inst.require_pickup_form("the deviation schedule");
  DeviationChoice out;
  const size_t m = users.size();
  if (m == 0) {
    if (pickups) pickups->clear();
    return out;
  }
  Scratch& s = scratch();
  Chain& c = s.chain;
  c.lo.clear();
  c.hi.clear();
  c.requested.clear();
  c.gap.clear();
  c.w_stay = w_stay;
  c.w_dev = w_dev;
  double min_arrive_by = kInf;
  for (size_t p = 0; p < m; ++p) {
    const int u = users[p];
    c.lo.push_back(inst.earliest(u));
    c.hi.push_back(inst.latest(u));
    c.requested.push_back(inst.requested(u));
    if (p + 1 < m) c.gap.push_back(inst.task(u) + inst.travel(u, users[p + 1]));
    min_arrive_by = std::min(min_arrive_by, inst.arrive_by(u));
  }
  const int last = users.back();
  const double tail = inst.task(last) + inst.travel(last, 0);  // last pickup to the return
  c.hi[m - 1] = std::min({c.hi[m - 1], min_arrive_by - inst.params().beta - tail, shift.end - tail});
  c.lo[0] = std::max(c.lo[0], shift.start + inst.travel(0, users.front()));
  // Ride limits as t_j >= T - reach_j (T: the last pickup); the last user's own ride is fixed by the sequence.
  std::vector<double>& reach = s.reach;
  reach.assign(m, kInf);
  bool rides = false;
  for (size_t p = 0; p + 1 < m; ++p) {
    reach[p] = inst.max_ride(users[p]) - tail;
    rides = rides || std::isfinite(reach[p]);
  }

  std::vector<double>& t = s.t;
  double value = 0;
  bool found = solve_chain(c, t, value);
  // The limits' optimum is the one without them whenever that keeps them (and then the same tie choice).
  bool kept = found;
  for (size_t p = 0; kept && rides && p + 1 < m; ++p) kept = t[m - 1] - t[p] <= reach[p] + kTimeEps;
  if (!kept && rides) {
    found = false;
    // The last pickup at each value an optimal vertex can give it (see the header).
    std::vector<double>& offset = s.offset;  // tasks and travel from pickup 0 to pickup p, without waiting
    offset.assign(m, 0);
    for (size_t p = 1; p < m; ++p) offset[p] = offset[p - 1] + c.gap[p - 1];
    std::vector<double>& candidates = s.candidates;
    candidates.assign(1, c.hi[m - 1]);
    for (size_t k = 0; k < m; ++k)
      for (double anchor : {c.lo[k], c.hi[k], c.requested[k]}) {
        candidates.push_back(anchor + offset[m - 1] - offset[k]);
        for (size_t j = 0; j + 1 < m; ++j)
          if (std::isfinite(reach[j])) candidates.push_back(anchor + offset[j] - offset[k] + reach[j]);
      }
    std::sort(candidates.begin(), candidates.end());
    Chain& fixed = s.fixed;
    fixed = c;
    std::vector<double>& tt = s.tt;
    double best = kInf;
    const double tie = Objective::kCostEps * std::max(1.0, w_stay + w_dev);  // costs scale with the weights
    for (double last_pickup : candidates) {
      if (last_pickup < c.lo[m - 1] - kTimeEps || last_pickup > c.hi[m - 1] + kTimeEps) continue;
      last_pickup = std::clamp(last_pickup, c.lo[m - 1], std::max(c.lo[m - 1], c.hi[m - 1]));
      for (size_t p = 0; p + 1 < m; ++p) fixed.lo[p] = std::max(c.lo[p], last_pickup - reach[p]);
      fixed.lo[m - 1] = fixed.hi[m - 1] = last_pickup;
      double v = 0;
      if (solve_chain(fixed, tt, v) && v < best - tie) {
        best = v;
        t = tt;
        value = v;
        found = true;
      }
    }
  }
  if (!found)
    throw InternalError("the deviation schedule was asked for a route that has no schedule (users " +
                        inst.user_id(users.front()) + " .. " + inst.user_id(last) + ")");
  double inner = 0;
  for (double g : c.gap) inner += g;
  out.waiting = std::max(0.0, t[m - 1] - t[0] - inner);
  out.deviation = deviation_of(inst, users, t);
  if (pickups) pickups->assign(t.begin(), t.end());
  return out;
}

}  // namespace nctd
