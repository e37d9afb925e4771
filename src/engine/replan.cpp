#include "engine/replan.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "core/clock.h"
#include "core/dropoff.h"
#include "core/errors.h"
#include "core/tolerance.h"
#include "engine/locks.h"
#include "engine/registry.h"
#include "engine/stable_vehicles.h"
#include "io/build_instance.h"
#include "io/travel_providers.h"
#include "search/insertion.h"

namespace nctd::engine {

namespace {

// A stop time told to users moves when it shifts by this much (the schedule prints whole minutes).
constexpr double kRetimeMinutes = 0.5;

struct Stop {
  std::string vehicle;
  double time = 0;
};

// Where and when each user of a scored plan is served, by id.
std::map<std::string, Stop> stops_of(const Instance& day, const Evaluation& ev) {
  std::map<std::string, Stop> stops;
  for (const RouteResult& r : ev.routes)
    for (size_t p = 0; p < r.users.size(); ++p)
      stops[day.user_id(r.users[p])] = {r.vehicle == kNoVehicle ? "" : day.vehicle_id(r.vehicle),
                                        r.schedule.pickups[p]};
  return stops;
}

// The new day's travel times: the old day's own where no user is added (whatever gave them); with added users
// the SPEC §1 default provider, which must be what gave the old day its times (else the new users have none).
Instance build_new_day(const Instance& old_day, const InstanceSpec& spec, const std::vector<int>& old_node_of,
                       bool users_added, const std::function<TravelMatrix(const InstanceSpec&)>& new_day_travel) {
  if (!users_added) {
    const size_t n = old_node_of.size();
    std::vector<double> minutes(n * n);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) minutes[i * n + j] = old_day.travel(old_node_of[i], old_node_of[j]);
    InstanceSpec cut = spec;
    if (cut.travel_minutes) {  // the file's own matrix, cut to the users left
      std::vector<std::vector<double>> rows(n, std::vector<double>(n));
      for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) rows[i][j] = minutes[i * n + j];
      cut.travel_minutes = std::move(rows);
    }
    return Instance(std::move(cut), TravelMatrix(n, std::move(minutes)));
  }
  if (new_day_travel) {  // the road table, read again for the new day's ids
    io::TravelOptions travel;
    travel.table = new_day_travel(spec);
    return io::build_instance(spec, std::move(travel));
  }
  if (old_day.spec().travel_minutes)
    throw InputError("--add",
                     "the day gives its travel times as travel_minutes; an added user has no row in it "
                     "(add the user to the day file with its row, then solve)");
  if (!(io::default_travel_matrix(old_day.spec()) == old_day.travel_matrix()))
    throw InputError("--add",
                     "the day's travel times come from a road table or a detour factor, which have no "
                     "times for an added user; give the --travel-table keyed by id with the added users' rows "
                     "(docs/ROAD_TIMES.md), replan on the coordinates alone, or add the user there");
  return io::build_instance(spec);
}

}  // namespace

ReplanResult replan(const Instance& old_day, const Solution& old_plan, const ReplanRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  if (old_day.multi_trip())  // routes under way are locked, and locks do not plan second trips yet
    throw InputError("params.max_trips", "replan keeps one trip per vehicle for now; this day allows " +
                                             std::to_string(old_day.max_trips()) + " (docs/PROBLEM.md, Multi-trip)");
  // The plan as driven: the request's weights choose its times (a deviation weight moves them).
  const Evaluation old_ev =
      evaluate(old_day, old_plan,
               Objective(request.solve.weights ? *request.solve.weights : Objective::weights_of(old_day.params())));
  if (!old_ev.feasible)
    throw InputError("plan", "the plan breaks a rule on its day (" + std::string(to_string(old_ev.violations[0].kind)) +
                                 ": " + old_ev.violations[0].detail + "); replan starts from a feasible plan");
  const double now = request.now;
  const std::string now_text = format_clock(now, true);

  // Which routes are under way, and who is cancelled.
  std::vector<bool> under_way(old_ev.routes.size(), false);
  std::vector<int> route_of(static_cast<size_t>(old_day.num_nodes()), -1);
  for (size_t r = 0; r < old_ev.routes.size(); ++r) {
    const RouteResult& rr = old_ev.routes[r];
    under_way[r] = !rr.users.empty() && rr.schedule.depart <= now + kTimeEps;
    for (int u : rr.users) route_of[static_cast<size_t>(u)] = static_cast<int>(r);
  }
  std::set<int> cancelled;
  for (const std::string& id : request.cancel) {
    const auto u = old_day.find_user(id);
    if (!u) throw InputError("--cancel", "unknown user id \"" + id + "\"");
    const int r = route_of[static_cast<size_t>(*u)];
    if (r >= 0 && under_way[static_cast<size_t>(r)] && old_day.is_dropoff()) {  // aboard since the vehicle left
      const RouteResult& rr = old_ev.routes[static_cast<size_t>(r)];
      throw InputError("--cancel", "user " + id + " is on board " + old_day.vehicle_id(rr.vehicle) +
                                       ", which left the facility at " + format_clock(rr.schedule.depart, true) +
                                       ", before --now " + now_text);
    }
    if (r >= 0 && under_way[static_cast<size_t>(r)]) {
      const RouteResult& rr = old_ev.routes[static_cast<size_t>(r)];
      const size_t p = static_cast<size_t>(std::find(rr.users.begin(), rr.users.end(), *u) - rr.users.begin());
      if (rr.schedule.pickups[p] <= now + kTimeEps)
        throw InputError("--cancel", "user " + id + " was " + (old_day.is_dropoff() ? "dropped off" : "picked up") +
                                         " at " + format_clock(rr.schedule.pickups[p], true) + ", before --now " +
                                         now_text);
    }
    cancelled.insert(*u);
  }

  // The new day: the old users less the cancelled ones, then the added ones.
  InstanceSpec spec = old_day.spec();
  spec.users.clear();
  std::vector<int> old_node_of = {0};  // new node -> old node (0: the facility, or an added user)
  std::vector<int> new_node_of(static_cast<size_t>(old_day.num_nodes()), 0);
  for (int u = 1; u <= old_day.num_users(); ++u)
    if (!cancelled.count(u)) {
      spec.users.push_back(old_day.user(u));
      old_node_of.push_back(u);
      new_node_of[static_cast<size_t>(u)] = static_cast<int>(old_node_of.size()) - 1;
    }
  for (const UserSpec& added : request.add) {
    if (old_day.find_user(added.id))
      throw InputError("--add", "user id \"" + added.id + "\" is already in the day (cancel it first to replace it)");
    spec.users.push_back(added);
  }
  std::erase_if(spec.incompatible, [&](const auto& pair) {
    for (const std::string& id : {pair.first, pair.second})
      if (const auto u = old_day.find_user(id); u && cancelled.count(*u)) return true;
    return false;
  });
  const Instance new_day = build_new_day(old_day, spec, old_node_of, !request.add.empty(), request.new_day_travel);

  // The routes under way, on the new day's nodes, with their times, a cancelled stop not reached taken off.
  Solution lock;
  std::vector<bool> vehicle_under_way(static_cast<size_t>(old_day.num_vehicles()), false);
  int under_way_routes = 0;
  for (size_t r = 0; r < old_ev.routes.size(); ++r) {
    if (!under_way[r]) continue;
    const RouteResult& rr = old_ev.routes[r];
    Route kept(rr.vehicle, {});
    for (size_t p = 0; p < rr.users.size(); ++p)
      if (!cancelled.count(rr.users[p])) {
        kept.users.push_back(new_node_of[static_cast<size_t>(rr.users[p])]);
        kept.pickups.push_back(rr.schedule.pickups[p]);
      }
    kept.locked = true;
    vehicle_under_way[static_cast<size_t>(rr.vehicle)] = true;
    lock.routes.push_back(std::move(kept));
    ++under_way_routes;
  }

  // The planning day: the users not under way reachable from now on (their windows open at now + c(0, i) at
  // the earliest; TS kept, so the visiting restriction is the day's).
  std::vector<bool> on_lock(static_cast<size_t>(new_day.num_nodes()), false);
  for (const Route& r : lock.routes)
    for (int u : r.users) on_lock[static_cast<size_t>(u)] = true;
  InstanceSpec planning = new_day.spec();
  std::string unreachable;
  for (int u = 1; u <= new_day.num_users(); ++u) {
    if (on_lock[static_cast<size_t>(u)]) continue;
    UserSpec& us = planning.users[static_cast<size_t>(u - 1)];
    const double reach = now + new_day.travel(0, u);
    if (reach <= new_day.earliest(u)) continue;
    if (reach > new_day.latest(u) + kTimeEps) {
      unreachable += (unreachable.empty() ? "" : "; ") + us.id + " (window closes " +
                     format_clock(new_day.latest(u), true) + ", a vehicle leaving at " + now_text + " arrives " +
                     format_clock(reach, true) + ")";
      continue;
    }
    us.pickup = new_day.requested(u);
    us.window = std::make_pair(reach, std::max(reach, new_day.latest(u)));
  }
  if (!unreachable.empty())
    throw InputError("--now", "no vehicle can still reach: " + unreachable + "; cancel them, or move their windows");
  const Instance planning_day(std::move(planning), new_day.travel_matrix());

  const Objective objective(request.solve.weights ? *request.solve.weights : Objective::weights_of(new_day.params()));
  const LockedDay locked = lock_routes(planning_day, lock.routes, objective);

  // The few-changes plan: each route not under way as it was (less the cancelled, keeping its times), the added
  // users inserted where they cost least. Insertion runs on the rest of the day (lock_routes: the free users and
  // vehicles only, so no vehicle under way is opened), on its pick-up form.
  ReplanResult result;
  std::optional<Solution> few;
  if (!locked.rest) {  // everybody left is on a route under way
    few = lock;
    result.few_changes_objective = evaluate(planning_day, lock, objective).objective;
  } else {
    const Instance& rest = *locked.rest;
    std::vector<int> rest_user(static_cast<size_t>(new_day.num_nodes()), 0), rest_vehicle(old_day.num_vehicles(), -1);
    for (size_t i = 1; i < locked.user_of_rest.size(); ++i)
      rest_user[static_cast<size_t>(locked.user_of_rest[i])] = static_cast<int>(i);
    for (size_t i = 0; i < locked.vehicle_of_rest.size(); ++i)
      rest_vehicle[static_cast<size_t>(locked.vehicle_of_rest[i])] = static_cast<int>(i);
    std::vector<Route> routes;  // on the rest's pick-up form
    for (size_t r = 0; r < old_ev.routes.size(); ++r) {
      if (under_way[r] || old_ev.routes[r].users.empty()) continue;
      const RouteResult& rr = old_ev.routes[r];
      Route kept(rest_vehicle[static_cast<size_t>(rr.vehicle)], {});
      for (size_t p = 0; p < rr.users.size(); ++p)
        if (!cancelled.count(rr.users[p])) {
          kept.users.push_back(rest_user[static_cast<size_t>(new_node_of[static_cast<size_t>(rr.users[p])])]);
          kept.pickups.push_back(rr.schedule.pickups[p]);
        }
      if (!kept.users.empty()) routes.push_back(rest.is_dropoff() ? to_pickup_form(rest, kept) : kept);
    }
    bool all_in = true;
    const int first_added = new_day.num_users() - static_cast<int>(request.add.size()) + 1;
    for (int u = first_added; u <= new_day.num_users() && all_in; ++u) {
      const std::vector<Route> before = routes;
      all_in = search::insert_cheapest(rest.pickup_form(), routes, rest_user[static_cast<size_t>(u)]);
      for (size_t r = 0; r < before.size() && all_in; ++r)
        if (routes[r].users != before[r].users) routes[r].pickups.clear();  // a route that takes a user is retimed
    }
    if (all_in) {
      Solution part;
      for (const Route& r : routes) part.routes.push_back(rest.is_dropoff() ? from_pickup_form(rest, r) : r);
      Solution whole = join_locked(locked, part);
      const Evaluation ev = evaluate(planning_day, whole, objective);
      if (ev.feasible) {
        few = std::move(whole);
        result.few_changes_objective = ev.objective;
      }
    }
  }

  // The re-optimised plan: the method on the planning day, the routes under way locked, warm-started. A method
  // that cannot plan under locks (milp, exact) re-plans only a day with nothing under way.
  SolveRequest solve_request = request.solve;
  std::string why;
  solve_request.method = resolved_method(planning_day, request.solve, &why);  // none named: the default
  if (!why.empty()) result.notes.push_back(why);
  solve_request.lock.reset();
  if (!lock.routes.empty()) solve_request.lock = lock;
  solve_request.initial.reset();
  if (few && find_method(solve_request.method).reads("warm-start")) {
    Solution warm = *few;
    for (Route& r : warm.routes) r.pickups.clear();
    solve_request.initial = std::move(warm);
  }
  const auto before = stops_of(old_day, old_ev);
  // Users a candidate plan of the planning day would have to call: moved, or retimed by call_minutes or more.
  auto calls_of = [&](const Solution& candidate) {
    const Evaluation ev = evaluate(planning_day, candidate, objective);
    int calls = 0;
    for (const auto& [id, is] : stops_of(planning_day, ev))
      if (const auto was = before.find(id); was != before.end())
        calls += is.vehicle != was->second.vehicle || std::fabs(is.time - was->second.time) >= request.call_minutes;
    return calls;
  };
  if (few) result.few_changes_calls = calls_of(*few);
  std::optional<SolveReport> report;
  if (solve_request.lock && !find_method(solve_request.method).plans_under_locks) {
    if (!few)
      throw InputError("--method", "--method " + solve_request.method +
                                       " cannot plan around the routes under way, and the routes not under way "
                                       "cannot take the added users; use --method search");
    result.notes.push_back("--method " + solve_request.method +
                           " cannot plan around the routes under way: the routes were kept, not re-optimised");
  } else {
    report = solve(planning_day, solve_request);
    for (const std::string& note : report->notes) result.notes.push_back(note);
    if (report->solution && report->status != Status::Partial) {
      std::map<std::string, EarlierStop> earlier;
      for (const auto& [id, was] : before) earlier[id] = {was.vehicle, was.time};
      report->solution = keep_vehicles(planning_day, *report->solution, earlier, objective, request.call_minutes);
      result.reoptimised_objective = report->evaluation->objective;
      result.reoptimised_calls = calls_of(*report->solution);
    }
  }

  // Which plan: the kept routes unless the re-optimised plan is worth its changes.
  std::string kept_because;
  if (few && result.reoptimised_objective) {
    const double kept = *result.few_changes_objective, re = *result.reoptimised_objective;
    const int extra_calls = *result.reoptimised_calls - *result.few_changes_calls;
    if (re > kept * (1 - request.min_gain))
      kept_because = fmt::format("it saves less than --min-gain {:g} %", request.min_gain * 100);
    else if (re + request.change_cost * *result.reoptimised_calls >=
             kept + request.change_cost * *result.few_changes_calls)
      kept_because = fmt::format("it saves {:.3f}, less than --change-cost {:g} x {} more user{} to call", kept - re,
                                 request.change_cost, extra_calls, extra_calls == 1 ? "" : "s");
    else if (request.max_changes && *result.reoptimised_calls > *request.max_changes)
      kept_because = fmt::format("it would call {} users, more than --max-changes {}", *result.reoptimised_calls,
                                 *request.max_changes);
  }
  Solution chosen;
  if (few && (!result.reoptimised_objective || !kept_because.empty())) {
    chosen = *few;
    if (!kept_because.empty())
      result.notes.push_back("kept the routes rather than the re-optimised plan: " + kept_because);
  } else if (result.reoptimised_objective) {
    chosen = *report->solution;
    result.reoptimised = true;
  } else {
    throw InputError("replan", "no plan serves every user from " + now_text +
                                   " on: neither the current routes with the added users inserted nor the method (" +
                                   solve_request.method + ", " + to_string(report->status) + ") found one");
  }

  // Every route carries its times (the planning day's schedule), so the new day holds them as promised.
  const Evaluation planned = evaluate(planning_day, chosen, objective);
  if (!planned.feasible) throw InternalError("replan: the chosen plan fails its planning day");
  for (size_t r = 0; r < chosen.routes.size(); ++r) {
    chosen.routes[r].pickups = planned.routes[r].schedule.pickups;
    chosen.routes[r].locked = chosen.routes[r].vehicle != kNoVehicle && !chosen.routes[r].users.empty() &&
                              vehicle_under_way[static_cast<size_t>(chosen.routes[r].vehicle)];
  }
  chosen.method = "replan+" + solve_request.method;
  chosen.status = Status::Feasible;
  result.evaluation = evaluate(new_day, chosen, objective);
  if (!result.evaluation.feasible)
    throw InternalError("replan: the plan fails the new day (" +
                        std::string(to_string(result.evaluation.violations[0].kind)) + ": " +
                        result.evaluation.violations[0].detail + ")");

  // What changed, user by user.
  const auto after = stops_of(new_day, result.evaluation);
  for (int u = 1; u <= old_day.num_users(); ++u) {
    const std::string& id = old_day.user_id(u);
    const Stop& was = before.at(id);
    if (cancelled.count(u)) {
      result.changes.push_back({"cancelled", id, was.vehicle, "", was.time, 0, true, false});
      continue;
    }
    const Stop& is = after.at(id);
    if (is.vehicle != was.vehicle)
      result.changes.push_back({"moved", id, was.vehicle, is.vehicle, was.time, is.time, true, true, true});
    else if (std::fabs(is.time - was.time) >= kRetimeMinutes)
      result.changes.push_back({"retimed", id, was.vehicle, is.vehicle, was.time, is.time, true, true,
                                std::fabs(is.time - was.time) >= request.call_minutes});
    else
      ++result.users_kept;
  }
  for (const UserSpec& added : request.add) {
    const Stop& is = after.at(added.id);
    result.changes.push_back({"added", added.id, "", is.vehicle, 0, is.time, false, true, true});
  }
  result.day.emplace(new_day);
  result.plan = std::move(chosen);
  result.routes_under_way = under_way_routes;
  auto figure = [](const std::optional<double>& v) { return v ? fmt::format("{:.3f}", *v) : std::string("none"); };
  auto count = [](const std::optional<int>& v) { return v ? std::to_string(*v) : std::string("-"); };
  result.notes.push_back(fmt::format(
      "objective keeping the routes {} ({} to call), re-optimised {} ({} to call): {} (--min-gain {:g} %, "
      "--change-cost {:g}{})",
      figure(result.few_changes_objective), count(result.few_changes_calls), figure(result.reoptimised_objective),
      count(result.reoptimised_calls), result.reoptimised ? "re-optimised" : "kept the routes", request.min_gain * 100,
      request.change_cost, request.max_changes ? fmt::format(", --max-changes {}", *request.max_changes) : ""));
  result.plan.runtime_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace nctd::engine
