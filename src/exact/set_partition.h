#pragma once
// The set-partitioning model over a route pool (issue 11): one binary y_r per
// route, z for the max term.
//
//   min  w_mean / NV * sum_r OT_r y_r + w_max z
//   s.t. sum_{r containing i} y_r = 1                  every user i (cover)
//        sum_{r containing i} OT_r y_r <= z            every user i (max term)
//        sum_{r: fits(r) within T} y_r <= |T|          every union T of fits-sets (vehicles)
//
// The max rows are exact: exactly one chosen route holds i, so the row reads
// OT_(i's route) <= z, and z is at least every chosen route's OT. The vehicle
// rows are Hall's condition for matching the chosen routes to distinct
// vehicles that seat them: fits(r) is the set of vehicle kinds (distinct seat
// counts) with room for r; a set of routes can be matched exactly when no
// union T of their fits-sets holds fewer vehicles than routes whose fits-set
// lies inside T. So a solution is a plan, and its vehicles are found by a
// bipartite matching (assign_vehicles).
#include <optional>
#include <vector>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"
#include "exact/route_pool.h"
#include "milp/linear_program.h"

namespace nctd::exact {

struct SetPartitionModel {
  milp::LinearProgram lp;  // columns 0..routes-1: y_r; last column: z
  int z_column = 0;
  int vehicle_rows = 0;  // Hall rows (the last one bounds the total by NV)
};

// Hall's vehicle rows for routes of the given seat needs: one row per union
// t of their fits-sets, holding the routes whose fits-set lies inside t, at
// most vehicles(t) of them. Throws InputError beyond kMaxVehicleRows rows.
inline constexpr int kMaxVehicleRows = 4096;
class VehicleRows {
 public:
  using KindSet = uint64_t;  // bit k: vehicle kind k (a distinct seat count)
  VehicleRows(const Instance& inst, const std::vector<SeatCount>& needs);
  int size() const { return static_cast<int>(sets_.size()); }
  int vehicles(int row) const { return vehicles_[row]; }
  KindSet fits(const SeatCount& need) const;  // the kinds with room for need
  bool holds(int row, KindSet fits) const { return (fits & ~sets_[row]) == 0; }

  struct Kinds {
    std::vector<SeatCount> capacity;  // per kind
    std::vector<int> count;           // vehicles of that kind
  };

 private:
  Kinds kinds_;
  std::vector<KindSet> sets_;
  std::vector<int> vehicles_;
};

// integer = false: the LP relaxation. Throws InputError when the fleet has so
// many distinct seat counts that Hall's rows would exceed kMaxVehicleRows.
SetPartitionModel build_set_partition(const Instance& inst, const Objective& objective, const RoutePool& pool,
                                      bool integer);

// The LP "minimise total OT" over the pool with the cover and vehicle rows:
// a lower bound on the sum of route OTs of every plan whose routes are all in
// the pool.
milp::LinearProgram build_total_ot_lp(const Instance& inst, const RoutePool& pool);

// Distinct vehicles for the routes, each seating its route (augmenting
// paths); nullopt when none exists.
std::optional<std::vector<int>> assign_vehicles(const Instance& inst, const std::vector<SeatCount>& needs);

// The plan of a 0/1 column vector of build_set_partition (y_r > 0.5);
// nullopt when the chosen routes cannot be matched to vehicles.
std::optional<Solution> plan_from_columns(const Instance& inst, const RoutePool& pool,
                                          const std::vector<double>& values);

// The pool's route of each of the plan's non-empty routes (by user set);
// nullopt when one is not in the pool.
std::optional<std::vector<size_t>> pool_routes_of_plan(const RoutePool& pool, const Solution& plan);

// The columns of a plan whose every route's user set is in the pool (the
// pool's order of it, at most the plan's OT); nullopt otherwise.
std::optional<std::vector<double>> columns_of_plan(const SetPartitionModel& model, const RoutePool& pool,
                                                   const Solution& plan);

}  // namespace nctd::exact
