#pragma once
// Small hand-built instances for the MILP tests: an explicit travel matrix and
// per-user pickup/task/wheelchair/seats, all arrive_by loose unless given.
#include <string>
#include <vector>

#include "core/instance.h"
#include "milp/milp.h"

namespace nctd::testing {

struct SmallUser {
  double pickup;
  double task = 0;
  bool wheelchair = false;
  int seats = 1;
  double arrive_by = 0;  // 0 = pickup + 120
};

inline InstanceSpec matrix_instance(std::vector<std::vector<double>> travel, const std::vector<SmallUser>& users,
                                    const std::vector<VehicleSpec>& vehicles) {
  InstanceSpec s;
  s.name = "hand";
  for (size_t i = 0; i < users.size(); ++i) {
    UserSpec u;
    u.id = "u" + std::to_string(i + 1);
    u.pickup = users[i].pickup;
    u.task = users[i].task;
    u.wheelchair = users[i].wheelchair;
    u.seats = users[i].seats;
    u.arrive_by = users[i].arrive_by > 0 ? users[i].arrive_by : users[i].pickup + 120;
    s.users.push_back(u);
  }
  s.vehicles = vehicles;
  s.travel_minutes = std::move(travel);
  return s;
}

// Options for exact, quiet, deterministic test solves without a heuristic.
inline milp::MilpOptions exact_options() {
  milp::MilpOptions o;
  o.warm_start_heuristic = false;
  return o;
}

// solve_milp with a time limit (60 s: the tests' instances are solved long before).
inline milp::MilpResult solve_milp_within(const Instance& inst, const milp::MilpOptions& o, double seconds = 60) {
  StopToken stop({.time_limit_s = seconds});
  return milp::solve_milp(inst, o, stop);
}

}  // namespace nctd::testing
