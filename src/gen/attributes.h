#pragma once
// Per-instance user attributes and fleet, shared by every family (SPEC §5 and
// the paper's Table "userattr"). Choices of this project (docs/GENERATORS.md):
//   - wheelchair users: uniform count in [1, max_wheelchair], uniform users;
//   - incompatible pairs: uniform count in [1, max_pairs], distinct pairs;
//   - task time (min, integer): walking users 1-5, wheelchair users 4-8;
//   - fleet: each vehicle drawn as 1W+4N (45%), 0W+5N (35%) or 2W+4N (20%),
//     then repaired so that the wheelchair seats exceed the wheelchair users
//     by one (upgrading 0W+5N -> 1W+4N first, then 1W+4N -> 2W+4N, in vehicle
//     order). Any remaining shortfall (e.g. too few normal seats) is caught
//     by the feasibility check of generate(), which then regenerates.
#include <string>
#include <utility>
#include <vector>

#include "core/instance.h"
#include "core/rng.h"

namespace nctd::gen {

struct AttributeLimits {
  int max_wheelchair = 1;
  int max_pairs = 1;
  int vehicles = 1;
};

// N = 20 / 30 / 50: the paper's table (4/4/5, 6/6/7, 10/10/12); otherwise
// max(1, N/5) wheelchair users and pairs (never more pairs than C(N,2)) and
// max(1, ceil(N/4)) vehicles.
AttributeLimits attribute_limits(int users);

// Marks wheelchair users and sets every user's task time.
void assign_wheelchairs_and_tasks(Rng& rng, std::vector<UserSpec>& users, int max_wheelchair);

std::vector<std::pair<std::string, std::string>> draw_incompatible_pairs(Rng& rng, const std::vector<UserSpec>& users,
                                                                         int max_pairs);

std::vector<VehicleSpec> draw_fleet(Rng& rng, int vehicles, const std::vector<UserSpec>& users);

}  // namespace nctd::gen
