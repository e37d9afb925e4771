#include "learn/rl_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/route_segment.h"

namespace nctd::learn {

namespace {

// The continued fraction of the regularised incomplete beta I_x(a, b)
// (modified Lentz), valid for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr int kMaxTerms = 300;
  constexpr double kEps = 1e-15, kTiny = 1e-300;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return h;
}

double regularised_incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1 - front * beta_continued_fraction(b, a, 1 - x) / b;
}

}  // namespace

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw InputError("df", "degrees of freedom must be positive");
  if (std::isnan(t)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double x = df / (df + t * t);
  const double tail = 0.5 * regularised_incomplete_beta(df / 2, 0.5, x);  // P(T > |t|)
  return t > 0 ? 1 - tail : tail;
}

PairedTTest paired_t_test_lower(const std::vector<double>& candidate, const std::vector<double>& baseline) {
  if (candidate.size() != baseline.size())
    throw InputError("costs", "a paired test needs as many baseline costs (" + std::to_string(baseline.size()) +
                                  ") as candidate costs (" + std::to_string(candidate.size()) + ")");
  if (candidate.size() < 2) throw InputError("costs", "a paired t-test needs at least two days");
  PairedTTest r;
  r.n = static_cast<int>(candidate.size());
  double sum = 0;
  for (int i = 0; i < r.n; ++i) sum += candidate[i] - baseline[i];
  r.mean_difference = sum / r.n;
  double squares = 0;
  for (int i = 0; i < r.n; ++i) {
    const double e = candidate[i] - baseline[i] - r.mean_difference;
    squares += e * e;
  }
  const double sd = std::sqrt(squares / (r.n - 1));
  if (sd == 0) {  // every difference equal: certain either way, or no difference at all
    r.t = r.mean_difference < 0   ? -std::numeric_limits<double>::infinity()
          : r.mean_difference > 0 ? std::numeric_limits<double>::infinity()
                                  : 0;
    r.p = r.mean_difference < 0 ? 0 : r.mean_difference > 0 ? 1 : 0.5;
    return r;
  }
  r.t = r.mean_difference / (sd / std::sqrt(static_cast<double>(r.n)));
  r.p = student_t_cdf(r.t, r.n - 1);
  return r;
}

bool candidate_replaces_baseline(const std::vector<double>& candidate, const std::vector<double>& baseline,
                                 double alpha) {
  const PairedTTest t = paired_t_test_lower(candidate, baseline);
  return t.mean_difference < 0 && t.p < alpha;
}

std::vector<double> shared_baseline_advantages(const std::vector<double>& costs) {
  if (costs.empty()) return {};
  double mean = 0;
  for (double c : costs) mean += c;
  mean /= static_cast<double>(costs.size());
  std::vector<double> a;
  a.reserve(costs.size());
  for (double c : costs) a.push_back(mean - c);
  return a;
}

RolloutCost rollout_cost(const Instance& inst, const Solution& decoded, const Objective& objective,
                         double vehicle_penalty) {
  RolloutCost r;
  double sum = 0, max = 0;
  int routes = 0, routed = 0;
  for (const Route& route : decoded.routes) {
    if (route.users.empty()) continue;
    ++routes;
    routed += static_cast<int>(route.users.size());
    const double ot = route_cost(inst, objective, route.users, route_timing(inst, segment_of(inst, route.users)));
    sum += ot;
    max = std::max(max, ot);
  }
  r.objective = objective.plan_cost(sum, max, inst.num_vehicles());
  r.extra_routes = std::max(0, routes - inst.num_vehicles());
  r.unrouted = inst.num_users() - routed;
  r.cost = r.objective + vehicle_penalty * (r.extra_routes + r.unrouted);
  return r;
}

Features augmented(const Features& f, int k) {
  if (k < 0 || k >= kAugmentations)
    throw InputError("augmentation",
                     "index " + std::to_string(k) + " is not in 0.." + std::to_string(kAugmentations - 1));
  Features out = f;
  for (int i = 0; i < f.num_nodes; ++i) {
    const float x = f.at(i, 0), y = f.at(i, 1);
    float u = (k & 4) ? y : x, v = (k & 4) ? x : y;  // swap the axes
    if (k & 1) u = 1 - u;                            // mirror east-west
    if (k & 2) v = 1 - v;                            // mirror north-south
    out.node[static_cast<size_t>(i) * Features::kPerNode + 0] = u;
    out.node[static_cast<size_t>(i) * Features::kPerNode + 1] = v;
  }
  return out;
}

}  // namespace nctd::learn
