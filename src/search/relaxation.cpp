#include "search/relaxation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/clock.h"
#include "core/diagnose.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "core/limits.h"
#include "core/pairs.h"
#include "search/insertion.h"
#include "search/search.h"

namespace nctd::search {

namespace {

// How long the hints may take, and the user's interrupt.
struct HintBudget {
  std::chrono::steady_clock::time_point deadline;
  const std::atomic<bool>* interrupt = nullptr;
  bool spent() const { return std::chrono::steady_clock::now() >= deadline || (interrupt && interrupt->load()); }
  double seconds_left() const {
    return std::max(0.0, std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count());
  }
};

// Does the user fit into the plan on the relaxed day (same nodes, same vehicle indices, maybe one more)? By
// cheapest insertion, and with_search, else by a short search. A change that makes the day invalid (a pickup
// moved past its arrive_by, say) admits nobody. An empty kind: the day unchanged.
bool admits(const Instance& inst, const std::vector<Route>& routes, int user, const RelaxationHint& hint,
            const HintBudget& budget, bool with_search) {
  std::optional<Instance> relaxed;
  try {
    relaxed.emplace(relaxed_spec(inst, user, hint), inst.travel_matrix());
  } catch (const InputError&) {
    return false;
  }
  std::vector<Route> trial = routes;
  if (insert_cheapest(*relaxed, trial, user)) return true;
  if (!with_search) return false;
  // Insertion keeps the routes' orders; a short search from the partial plan may re-order them to make room.
  SearchOptions opt;
  opt.initial = Solution{};
  opt.initial->routes = routes;
  StopLimits limits;
  limits.max_iterations = kHintSearchIterations;
  limits.time_limit_s = budget.seconds_left();
  StopToken stop(limits, budget.interrupt);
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
    if (hint.like_vehicle >= 0) {  // a copy of a vehicle the fleet has
      extra.wheelchair_seats = spec.vehicles[static_cast<size_t>(hint.like_vehicle)].wheelchair_seats;
      extra.normal_seats = spec.vehicles[static_cast<size_t>(hint.like_vehicle)].normal_seats;
    } else {  // the fleet's most seats of each kind, with room for the user's own
      for (const VehicleSpec& v : spec.vehicles) {
        extra.wheelchair_seats = std::max(extra.wheelchair_seats, v.wheelchair_seats);
        extra.normal_seats = std::max(extra.normal_seats, v.normal_seats);
      }
      (u.wheelchair ? extra.wheelchair_seats : extra.normal_seats) =
          std::max(u.wheelchair ? extra.wheelchair_seats : extra.normal_seats, u.seats);
    }
    for (int k = 1; std::any_of(spec.vehicles.begin(), spec.vehicles.end(),
                                [&](const VehicleSpec& v) { return v.id == extra.id; });
         ++k)
      extra.id = "extra-" + std::to_string(k + 1);
    spec.vehicles.push_back(extra);
  }
  return spec;
}

HintOutcome relaxation_hints(const Instance& inst, const std::vector<Route>& routes, const std::atomic<bool>* interrupt,
                             double budget_s) {
  const HintBudget budget{
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(std::min(budget_s, 1e6))),
      interrupt};
  std::vector<bool> served(static_cast<size_t>(inst.num_nodes()), false);
  for (const Route& r : routes)
    for (int u : r.users) served[static_cast<size_t>(u)] = true;
  HintOutcome out;
  const std::vector<Diagnosis> findings = diagnose(inst);
  const VehicleBound bound = vehicle_lower_bound(inst);
  int free_vehicles = inst.num_vehicles();
  for (const Route& r : routes) free_vehicles -= r.vehicle != kNoVehicle && !r.users.empty();
  // Each vehicle type once, in fleet order.
  std::vector<int> types;
  for (int k = 0; k < inst.num_vehicles(); ++k)
    if (std::none_of(types.begin(), types.end(), [&](int t) {
          return inst.wheelchair_seats(t) == inst.wheelchair_seats(k) && inst.normal_seats(t) == inst.normal_seats(k);
        }))
      types.push_back(k);
  // Tries one change; false once the budget is spent (then the outcome says so).
  auto tried = [&](int u, const RelaxationHint& h, bool with_search) {
    if (budget.spent()) {
      out.truncated = true;
      return false;
    }
    return admits(inst, routes, u, h, budget, with_search);
  };
  auto has = [](const UnassignedUser& e, const std::string& kind, int partner = 0) {
    return std::any_of(e.hints.begin(), e.hints.end(), [&](const RelaxationHint& h) {
      return h.kind == kind && (kind != "pair" || h.partner == partner);
    });
  };
  // One kind of hint for one user, by one way of admitting; a kind it already has is not tried again.
  auto window_hint = [&](UnassignedUser& entry, bool with_search) {
    if (has(entry, "window")) return;
    const int u = entry.user;
    for (int shift : kWindowShifts)
      for (const double minutes : {-double(shift), double(shift)}) {
        RelaxationHint h{"window", minutes, 0, -1, ""};
        if (!tried(u, h, with_search)) continue;
        h.detail = "move " + inst.user_id(u) + "'s pickup window " + shift_text(minutes) + " (to " +
                   format_clock(inst.earliest(u) + minutes) + "-" + format_clock(inst.latest(u) + minutes) + ")";
        entry.hints.push_back(std::move(h));
        return;
      }
  };
  auto pair_hints = [&](UnassignedUser& entry, bool with_search) {
    const int u = entry.user;
    for (int partner : partners(inst, u)) {
      RelaxationHint h{"pair", 0, partner, -1, ""};
      if (has(entry, "pair", partner) || !tried(u, h, with_search)) continue;
      h.detail = "let " + inst.user_id(u) + " and " + inst.user_id(partner) + " ride together";
      entry.hints.push_back(std::move(h));
    }
  };
  // One more vehicle: a copy of a type the fleet has, else one with the fleet's most seats of each kind.
  auto vehicle_hint = [&](UnassignedUser& entry, bool with_search) {
    if (has(entry, "vehicle")) return;
    const int u = entry.user;
    std::vector<int> likes = types;
    likes.push_back(-1);
    for (int like : likes) {
      RelaxationHint h{"vehicle", 0, 0, like, ""};
      if (!tried(u, h, with_search)) continue;
      const InstanceSpec spec = relaxed_spec(inst, u, h);
      const VehicleSpec& extra = spec.vehicles.back();
      h.detail = "one more vehicle" + (like >= 0 ? " like " + inst.vehicle_id(like) : std::string()) + " (" +
                 std::to_string(extra.wheelchair_seats) + " wheelchair + " + std::to_string(extra.normal_seats) +
                 " normal seats" + (inst.has_shifts() ? ", available all day" : "") + ") for " + inst.user_id(u);
      entry.hints.push_back(std::move(h));
      return;
    }
  };
  const std::string missed =
      "a short search from this plan serves them on the day as it is: the search missed a place (a longer "
      "--time-limit or --max-iterations should serve them)";
  std::vector<bool> settled;  // the reason is final: a finding, or a missed place
  for (int u = 1; u <= inst.num_users(); ++u) {
    if (served[static_cast<size_t>(u)]) continue;
    UnassignedUser entry{u, "", {}};
    for (const Diagnosis& d : findings)
      if (d.user == u) entry.reason += (entry.reason.empty() ? "" : "; ") + d.message;
    if (entry.reason.empty() && std::find(bound.clique.begin(), bound.clique.end(), u) != bound.clique.end() &&
        bound.vehicles > inst.num_vehicles())
      entry.reason = bound.reason + ", more than the " + std::to_string(inst.num_vehicles()) + " vehicles";
    settled.push_back(!entry.reason.empty());
    out.users.push_back(std::move(entry));
  }
  const std::string no_room = std::string("fits in no route of this plan (seats, windows, the return deadline") +
                              (inst.has_shifts() ? ", a vehicle's shift" : "") + " or a pair) and " +
                              (free_vehicles > 0 ? std::string("on no free vehicle with the others kept")
                                                 : std::string("every vehicle is in use"));
  // Cheapest insertion for everybody first (fast); then, while the budget lasts, the short search: the day
  // unchanged, the pairs, the windows and the vehicle, for every kind a user has no hint of yet.
  for (size_t i = 0; i < out.users.size(); ++i) {
    UnassignedUser& entry = out.users[i];
    if (!settled[i] && tried(entry.user, RelaxationHint{}, false)) {
      entry.reason = missed;
      continue;
    }
    if (entry.reason.empty()) entry.reason = no_room;
    window_hint(entry, false);
    pair_hints(entry, false);
    vehicle_hint(entry, false);
  }
  // A hint found by the search only means something when the search cannot place the user unchanged.
  for (size_t i = 0; i < out.users.size(); ++i) {
    UnassignedUser& entry = out.users[i];
    if (entry.reason == missed || settled[i]) continue;
    if (tried(entry.user, RelaxationHint{}, true)) {
      entry.reason = missed;
      entry.hints.clear();
    }
  }
  for (UnassignedUser& entry : out.users)
    if (entry.reason != missed) pair_hints(entry, true);
  for (UnassignedUser& entry : out.users)
    if (entry.reason != missed) window_hint(entry, true);
  for (UnassignedUser& entry : out.users)
    if (entry.reason != missed) vehicle_hint(entry, true);
  // The least disruptive first: window, pair, vehicle.
  auto rank = [](const RelaxationHint& h) { return h.kind == "window" ? 0 : h.kind == "pair" ? 1 : 2; };
  for (UnassignedUser& entry : out.users)
    std::stable_sort(entry.hints.begin(), entry.hints.end(),
                     [&](const RelaxationHint& a, const RelaxationHint& b) { return rank(a) < rank(b); });
  // One vehicle for everybody left out (the users a short search would place need no change).
  std::vector<int> left_out;
  for (const UnassignedUser& entry : out.users)
    if (entry.reason != missed) left_out.push_back(entry.user);
  if (left_out.size() >= 2 && !inst.is_dropoff()) {
    for (int like : types) {
      if (budget.spent()) {
        out.truncated = true;
        break;
      }
      const Instance relaxed(relaxed_spec(inst, left_out.front(), RelaxationHint{"vehicle", 0, 0, like, ""}),
                             inst.travel_matrix());
      std::vector<Route> trial = routes;
      bool all = true;
      for (int u : left_out) all = all && insert_cheapest(relaxed, trial, u);
      Solution plan;
      plan.routes = trial;
      if (!all || !evaluate(relaxed, plan).feasible) continue;
      std::string ids;
      for (int u : left_out) ids += (ids.empty() ? "" : ", ") + inst.user_id(u);
      out.set_hint = "one more vehicle like " + inst.vehicle_id(like) + " (" +
                     std::to_string(inst.wheelchair_seats(like)) + " wheelchair + " +
                     std::to_string(inst.normal_seats(like)) + " normal seats" +
                     (inst.has_shifts() ? ", available all day" : "") + ") serves all " +
                     std::to_string(left_out.size()) + " users left out: " + ids;
      break;
    }
  }
  // Or, without another vehicle, one more trip per vehicle (docs/PROBLEM.md "Multi-trip"), when a short search
  // then serves everybody: the fleet already there fetches the users left out after its first round.
  if (!left_out.empty() && !inst.is_dropoff() && inst.max_trips() < limits::kMaxTrips && !inst.has_fixed_vehicles() &&
      !Objective::of(inst).prices_deviation() && Objective::of(inst).weights().vehicle == 0 && !budget.spent()) {
    InstanceSpec spec = inst.spec();
    spec.params.max_trips = inst.max_trips() + 1;
    const Instance more_trips(std::move(spec), inst.travel_matrix());
    SearchOptions opt;
    opt.initial = Solution{};
    opt.initial->routes = routes;
    StopLimits limits;
    limits.max_iterations = 4 * kHintSearchIterations;
    limits.time_limit_s = budget.seconds_left();
    StopToken stop(limits, budget.interrupt);
    if (solve_search(more_trips, opt, stop).best) {
      const std::string trips = std::to_string(more_trips.max_trips());
      const std::string hint = (inst.multi_trip() ? trips + " trips" : std::string("a second trip")) +
                               " per vehicle (params.max_trips " + trips + "; nctd import --max-trips " + trips +
                               ") serves every user";
      out.set_hint = out.set_hint.empty() ? hint : out.set_hint + "; or, without another vehicle, " + hint;
    } else if (stop.reason() == StopReason::TimeLimit || stop.reason() == StopReason::Interrupted) {
      out.truncated = true;
    }
  }
  return out;
}

}  // namespace nctd::search
