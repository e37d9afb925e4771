#include "search/relaxation.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/clock.h"
#include "core/errors.h"
#include "search/insertion.h"
#include "search/search.h"

namespace nctd::search {

namespace {

// Does the user fit into the plan on the relaxed day (same nodes, same vehicle indices, maybe one more)?
// A change that makes the day invalid (a pickup moved past its arrive_by, say) admits nobody.
bool admits(const Instance& inst, const std::vector<Route>& routes, int user, const RelaxationHint& hint) {
  std::optional<Instance> relaxed;
  try {
    relaxed.emplace(relaxed_spec(inst, user, hint), inst.travel_matrix());
  } catch (const InputError&) {
    return false;
  }
  std::vector<Route> trial = routes;
  if (insert_cheapest(*relaxed, trial, user)) return true;
  // Insertion keeps the routes' orders; a short search from the partial plan may re-order them to make room.
  SearchOptions opt;
  opt.initial = Solution{};
  opt.initial->routes = routes;
  StopLimits limits;
  limits.max_iterations = kHintSearchIterations;
  StopToken stop(limits);
  const SearchResult r = solve_search(*relaxed, opt, stop);
  const std::optional<Solution>& plan = r.best ? r.best : r.best_partial;
  if (!plan) return false;
  std::vector<bool> served(static_cast<size_t>(inst.num_nodes()), false);
  for (const Route& route : plan->routes)
    for (int u : route.users) served[static_cast<size_t>(u)] = true;
  if (!served[static_cast<size_t>(user)]) return false;
  for (const Route& route : routes)
    for (int u : route.users)
      if (!served[static_cast<size_t>(u)]) return false;
  return true;
}

std::string shift_text(double minutes) {
  return std::to_string(static_cast<int>(std::abs(minutes))) + " min " + (minutes < 0 ? "earlier" : "later");
}

}  // namespace

InstanceSpec relaxed_spec(const Instance& inst, int user, const RelaxationHint& hint) {
  InstanceSpec spec = inst.spec();
  UserSpec& u = spec.users[static_cast<size_t>(user - 1)];
  if (hint.kind == "window") {
    if (u.pickup) *u.pickup += hint.minutes;
    if (u.window) u.window = std::make_pair(u.window->first + hint.minutes, u.window->second + hint.minutes);
  } else if (hint.kind == "pair") {
    const std::string& a = u.id;
    const std::string& b = inst.user_id(hint.partner);
    std::erase_if(spec.incompatible,
                  [&](const auto& p) { return (p.first == a && p.second == b) || (p.first == b && p.second == a); });
  } else if (hint.kind == "vehicle") {
    VehicleSpec extra{"extra-1", 0, 0};
    for (const VehicleSpec& v : spec.vehicles) {
      extra.wheelchair_seats = std::max(extra.wheelchair_seats, v.wheelchair_seats);
      extra.normal_seats = std::max(extra.normal_seats, v.normal_seats);
    }
    // Room for the user's own seats, however the fleet is built.
    (u.wheelchair ? extra.wheelchair_seats : extra.normal_seats) =
        std::max(u.wheelchair ? extra.wheelchair_seats : extra.normal_seats, u.seats);
    for (int k = 1; std::any_of(spec.vehicles.begin(), spec.vehicles.end(),
                                [&](const VehicleSpec& v) { return v.id == extra.id; });
         ++k)
      extra.id = "extra-" + std::to_string(k + 1);
    spec.vehicles.push_back(extra);
  }
  return spec;
}

std::vector<UnassignedUser> relaxation_hints(const Instance& inst, const std::vector<Route>& routes) {
  std::vector<bool> served(static_cast<size_t>(inst.num_nodes()), false);
  for (const Route& r : routes)
    for (int u : r.users) served[static_cast<size_t>(u)] = true;
  std::vector<UnassignedUser> out;
  for (int u = 1; u <= inst.num_users(); ++u) {
    if (served[static_cast<size_t>(u)]) continue;
    UnassignedUser entry{u, {}};
    for (int shift : kWindowShifts) {
      bool found = false;
      for (const double minutes : {-double(shift), double(shift)}) {
        RelaxationHint h{"window", minutes, 0, ""};
        if (!admits(inst, routes, u, h)) continue;
        h.detail = "move " + inst.user_id(u) + "'s pickup window " + shift_text(minutes) + " (to " +
                   format_clock(inst.earliest(u) + minutes) + "-" + format_clock(inst.latest(u) + minutes) + ")";
        entry.hints.push_back(std::move(h));
        found = true;
        break;
      }
      if (found) break;
    }
    for (int partner : inst.incompatible_with(u)) {
      RelaxationHint h{"pair", 0, partner, ""};
      if (!admits(inst, routes, u, h)) continue;
      h.detail = "let " + inst.user_id(u) + " and " + inst.user_id(partner) + " ride together";
      entry.hints.push_back(std::move(h));
    }
    RelaxationHint vehicle{"vehicle", 0, 0, ""};
    if (admits(inst, routes, u, vehicle)) {
      const InstanceSpec spec = relaxed_spec(inst, u, vehicle);
      const VehicleSpec& extra = spec.vehicles.back();
      vehicle.detail = "one more vehicle (" + std::to_string(extra.wheelchair_seats) + " wheelchair + " +
                       std::to_string(extra.normal_seats) + " normal seats) for " + inst.user_id(u);
      entry.hints.push_back(std::move(vehicle));
    }
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace nctd::search
