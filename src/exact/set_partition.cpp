#include "exact/set_partition.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <unordered_map>

#include "core/errors.h"

namespace nctd::exact {

namespace {

VehicleRows::Kinds vehicle_kinds(const Instance& inst) {
  VehicleRows::Kinds k;
  std::map<std::pair<int64_t, int64_t>, int> index;
  for (int v = 0; v < inst.num_vehicles(); ++v) {
    const SeatCount c = capacity_of(inst, v);
    const auto [it, inserted] = index.try_emplace({c.wheelchair, c.normal}, static_cast<int>(k.capacity.size()));
    if (inserted) {
      k.capacity.push_back(c);
      k.count.push_back(0);
    }
    ++k.count[it->second];
  }
  return k;
}

}  // namespace

VehicleRows::VehicleRows(const Instance& inst, const std::vector<SeatCount>& needs) : kinds_(vehicle_kinds(inst)) {
  if (kinds_.capacity.size() > 63)
    throw InputError("vehicles", "the exact method handles at most 63 distinct seat counts");
  std::set<KindSet> generators;
  for (const SeatCount& need : needs) generators.insert(fits(need));
  std::set<KindSet> unions;
  for (KindSet g : generators) {
    std::vector<KindSet> added{g};
    for (KindSet u : unions) added.push_back(u | g);
    unions.insert(added.begin(), added.end());
    if (unions.size() > static_cast<size_t>(kMaxVehicleRows))
      throw InputError("vehicles", "the fleet's seat counts give more than " + std::to_string(kMaxVehicleRows) +
                                       " vehicle rows (Hall's condition); use --method search");
  }
  for (KindSet t : unions) {
    int vehicles = 0;
    for (size_t k = 0; k < kinds_.count.size(); ++k)
      if (t & (KindSet{1} << k)) vehicles += kinds_.count[k];
    sets_.push_back(t);
    vehicles_.push_back(std::min(vehicles, inst.num_vehicles()));
  }
}

VehicleRows::KindSet VehicleRows::fits(const SeatCount& need) const {
  KindSet s = 0;
  for (size_t k = 0; k < kinds_.capacity.size(); ++k)
    if (seats_fit(need, kinds_.capacity[k])) s |= KindSet{1} << k;
  return s;
}

namespace {

// Cover and vehicle rows over columns 0..routes-1.
void add_cover_and_vehicle_rows(const Instance& inst, const RoutePool& pool, milp::LinearProgram& lp,
                                int* vehicle_rows) {
  const int n = inst.num_users();
  std::vector<std::vector<milp::Term>> cover(n + 1);
  for (size_t r = 0; r < pool.routes.size(); ++r)
    for (int u : pool.routes[r].order) cover[u].push_back({static_cast<int>(r), 1.0});
  for (int u = 1; u <= n; ++u) lp.add_row("cover_" + inst.user_id(u), std::move(cover[u]), 1, 1);
  std::vector<SeatCount> needs;
  for (const PoolRoute& r : pool.routes) needs.push_back(r.seats);
  const VehicleRows rows(inst, needs);
  std::vector<VehicleRows::KindSet> fits;
  for (const PoolRoute& r : pool.routes) fits.push_back(rows.fits(r.seats));
  int count = 0;
  for (int t = 0; t < rows.size(); ++t) {
    std::vector<milp::Term> terms;
    for (size_t r = 0; r < pool.routes.size(); ++r)
      if (rows.holds(t, fits[r])) terms.push_back({static_cast<int>(r), 1.0});
    lp.add_row("vehicles_" + std::to_string(count++), std::move(terms), -milp::kInf, rows.vehicles(t));
  }
  if (vehicle_rows) *vehicle_rows = count;
}

}  // namespace

SetPartitionModel build_set_partition(const Instance& inst, const Objective& objective, const RoutePool& pool,
                                      bool integer) {
  SetPartitionModel m;
  const double sum_weight = objective.sum_weight(inst.num_vehicles());
  for (size_t r = 0; r < pool.routes.size(); ++r)
    m.lp.add_col("y_" + std::to_string(r), 0, 1, sum_weight * pool.routes[r].ot, integer);
  m.z_column = m.lp.add_col("z", 0, milp::kInf, objective.max_weight(), false);
  add_cover_and_vehicle_rows(inst, pool, m.lp, &m.vehicle_rows);
  const int n = inst.num_users();
  std::vector<std::vector<milp::Term>> max_rows(n + 1);
  for (size_t r = 0; r < pool.routes.size(); ++r)
    for (int u : pool.routes[r].order) max_rows[u].push_back({static_cast<int>(r), pool.routes[r].ot});
  for (int u = 1; u <= n; ++u) {
    max_rows[u].push_back({m.z_column, -1.0});
    m.lp.add_row("max_" + inst.user_id(u), std::move(max_rows[u]), -milp::kInf, 0);
  }
  return m;
}

milp::LinearProgram build_total_ot_lp(const Instance& inst, const RoutePool& pool) {
  milp::LinearProgram lp;
  for (size_t r = 0; r < pool.routes.size(); ++r) lp.add_col("y_" + std::to_string(r), 0, 1, pool.routes[r].ot, false);
  add_cover_and_vehicle_rows(inst, pool, lp, nullptr);
  return lp;
}

std::optional<std::vector<int>> assign_vehicles(const Instance& inst, const std::vector<SeatCount>& needs) {
  const int nv = inst.num_vehicles();
  std::vector<int> route_of(nv, -1), vehicle_of(needs.size(), -1);
  std::function<bool(int, std::vector<char>&)> augment = [&](int r, std::vector<char>& seen) {
    for (int v = 0; v < nv; ++v) {
      if (seen[v] || !seats_fit(inst, needs[r], v)) continue;
      seen[v] = 1;
      if (route_of[v] < 0 || augment(route_of[v], seen)) {
        route_of[v] = r;
        vehicle_of[r] = v;
        return true;
      }
    }
    return false;
  };
  for (size_t r = 0; r < needs.size(); ++r) {
    std::vector<char> seen(nv, 0);
    if (!augment(static_cast<int>(r), seen)) return std::nullopt;
  }
  return vehicle_of;
}

std::optional<Solution> plan_from_columns(const Instance& inst, const RoutePool& pool,
                                          const std::vector<double>& values) {
  std::vector<const PoolRoute*> chosen;
  for (size_t r = 0; r < pool.routes.size(); ++r)
    if (values[r] > 0.5) chosen.push_back(&pool.routes[r]);
  std::vector<SeatCount> needs;
  for (const PoolRoute* r : chosen) needs.push_back(r->seats);
  const std::optional<std::vector<int>> vehicles = assign_vehicles(inst, needs);
  if (!vehicles) return std::nullopt;
  Solution plan;
  for (size_t k = 0; k < chosen.size(); ++k) plan.routes.push_back({(*vehicles)[k], chosen[k]->order});
  std::sort(plan.routes.begin(), plan.routes.end(),
            [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
  return plan;
}

std::optional<std::vector<size_t>> pool_routes_of_plan(const RoutePool& pool, const Solution& plan) {
  std::unordered_map<UserMask, size_t> index;
  for (size_t r = 0; r < pool.routes.size(); ++r) index.emplace(pool.routes[r].users, r);
  std::vector<size_t> chosen;
  for (const Route& route : plan.routes) {
    if (route.users.empty()) continue;
    UserMask users = 0;
    for (int u : route.users) users |= user_bit(u);
    const auto it = index.find(users);
    if (it == index.end()) return std::nullopt;
    chosen.push_back(it->second);
  }
  return chosen;
}

std::optional<std::vector<double>> columns_of_plan(const SetPartitionModel& model, const RoutePool& pool,
                                                   const Solution& plan) {
  const std::optional<std::vector<size_t>> chosen = pool_routes_of_plan(pool, plan);
  if (!chosen) return std::nullopt;
  std::vector<double> x(model.lp.num_cols(), 0.0);
  double max_ot = 0;
  for (size_t r : *chosen) {
    x[r] = 1;
    max_ot = std::max(max_ot, pool.routes[r].ot);
  }
  x[model.z_column] = max_ot;
  return x;
}

}  // namespace nctd::exact
