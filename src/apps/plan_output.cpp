#include "apps/plan_output.h"

#include <fmt/core.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/clock.h"
#include "core/errors.h"
#include "engine/plan_json.h"
#include "io/solution_json.h"
#include "report/plan_view.h"

namespace nctd::cli {

void print_plan(std::FILE* out, const Instance& inst, const Solution& sol, const Evaluation& ev) {
  fmt::print(out, "{} for {}{}: {}\n", inst.is_dropoff() ? "Drop-off plan" : "Plan",
             inst.name().empty() ? "(unnamed day)" : inst.name(),
             sol.method.empty() ? "" : fmt::format(" (method {}, {:.0f} ms)", sol.method, sol.runtime_ms),
             ev.feasible ? "feasible" : "INFEASIBLE");
  std::vector<bool> listed(inst.num_vehicles(), false);
  // One column width for "id name" over the day, so that the schedule lines up (at least 12).
  auto who_of = [&](int u) {
    const UserSpec& spec = inst.user(u);
    return spec.name.empty() ? inst.user_id(u) : inst.user_id(u) + " " + spec.name;
  };
  size_t width = 12;
  for (int u = 1; u <= inst.num_users(); ++u) width = std::max(width, who_of(u).size());
  for (const RouteResult& r : ev.routes) {
    std::string vname = r.vehicle == kNoVehicle ? "(no vehicle)" : inst.vehicle_id(r.vehicle);
    if (inst.multi_trip() && r.trip > 0) vname += fmt::format(" trip {}", r.trip);  // docs/PROBLEM.md, Multi-trip
    if (r.vehicle != kNoVehicle) listed[r.vehicle] = true;
    if (r.users.empty()) continue;
    const std::string seats = r.vehicle == kNoVehicle ? std::string("-")
                                                      : fmt::format("{}W+{}N", inst.wheelchair_seats(r.vehicle),
                                                                    inst.normal_seats(r.vehicle));
    const auto& s = r.schedule;
    fmt::print(out, "\n  {} ({}): {} user{}, leaves {}{}, returns {}{}, OT {:.2f} (travel {:.2f}, stay {:.2f})\n",
               vname, seats, r.users.size(), r.users.size() == 1 ? "" : "s", format_clock(s.depart),
               inst.is_dropoff() ? " (not before " + format_clock(report::route_bound(inst, r.users)) + ")" : "",
               format_clock(s.return_time),
               inst.is_dropoff() ? "" : " (due " + format_clock(report::route_bound(inst, r.users)) + ")", r.ot,
               s.travel, s.stay);
    for (size_t p = 0; p < r.users.size(); ++p) {
      const int u = r.users[p];
      std::string wait;
      if (p > 0) {
        const int prev = r.users[p - 1];
        const double w = s.pickups[p] - (s.pickups[p - 1] + inst.task(prev) + inst.travel(prev, u));
        if (w > 0.05) wait = fmt::format("  waits {:.1f} min", w);
      }
      // The name and the notes (nctd import) when the day has them: what a driver needs at the door.
      const UserSpec& spec = inst.user(u);
      fmt::print(out, "    {}  {:<{}} {}  requested {}  ride {:>2.0f} min{}{}\n", format_clock(s.pickups[p]), who_of(u),
                 width, inst.wheelchair(u) ? "[wheelchair]" : "            ", format_clock(inst.requested(u)),
                 s.rides[p], wait, spec.notes.empty() ? "" : "  | " + spec.notes);
    }
  }
  std::vector<std::string> unused;
  for (int k = 0; k < inst.num_vehicles(); ++k) {
    bool used = false;
    for (const RouteResult& r : ev.routes) used |= r.vehicle == k && !r.users.empty();
    if (!used) unused.push_back(inst.vehicle_id(k));
  }
  if (!unused.empty()) {
    std::string names;
    for (const auto& n : unused) names += (names.empty() ? "" : ", ") + n;
    fmt::print(out, "\n  unused: {}\n", names);
  }
  fmt::print(out, "\nMeanOT {:.3f}  MaxOT {:.3f}  OT {:.3f}  (vehicles used {}/{})\n", ev.mean_ot, ev.max_ot, ev.ot,
             ev.vehicles_used, inst.num_vehicles());
  if (ev.weights.deviation > 0)  // SPEC §8: the OT above includes w_dev * these minutes
    fmt::print(out, "Deviation from the requested {} times: {:.1f} min in all (weight {})\n",
               inst.is_dropoff() ? "drop-off" : "pickup", ev.deviation, ev.weights.deviation);
  if (!ev.violations.empty()) {
    fmt::print(out, "{} violation{}:\n", ev.violations.size(), ev.violations.size() == 1 ? "" : "s");
    for (const Violation& v : ev.violations) fmt::print(out, "  {:<20} {}\n", to_string(v.kind), v.detail);
  }
}

void emit_plan(const Instance& inst, const Solution& sol, const Evaluation& ev,
               const std::optional<io::OutputTarget>& json_out, bool quiet,
               const std::vector<search::UnassignedUser>& unassigned, const std::string& set_hint) {
  if (json_out) {
    nlohmann::json j = io::solution_to_json(inst, sol, ev);
    if (!unassigned.empty()) j["unassigned"] = engine::unassigned_json(inst, unassigned);
    if (!set_hint.empty()) j["unassigned_set_hint"] = set_hint;
    json_out->write(j.dump(2) + "\n");
  }
  if (quiet) return;
  std::FILE* out = json_out && json_out->is_stdout() ? stderr : stdout;
  print_plan(out, inst, sol, ev);
  if (unassigned.empty()) return;
  fmt::print(out, "\n{} user{} left out; what would admit each (one change at a time, the least first):\n",
             unassigned.size(), unassigned.size() == 1 ? "" : "s");
  for (const search::UnassignedUser& u : unassigned) {
    fmt::print(out, "  {} ({}):\n   ", inst.user_id(u.user), u.reason);
    if (u.hints.empty())
      fmt::print(out, " no single relaxation (window move up to {} min, a pair, a vehicle)\n",
                 std::end(search::kWindowShifts)[-1]);
    for (size_t i = 0; i < u.hints.size(); ++i) fmt::print(out, "{}{}\n", i == 0 ? " " : "    or ", u.hints[i].detail);
  }
  if (!set_hint.empty()) fmt::print(out, "for them all at once: {}\n", set_hint);
}

int plan_exit_code(const Evaluation& ev) { return ev.feasible ? kExitOk : kExitInfeasible; }

}  // namespace nctd::cli
