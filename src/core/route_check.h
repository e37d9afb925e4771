#pragma once
// The route rules of SPEC §2 and §8 as one table (docs/RULES.md): each rule
// a small entry that reads one route (its users, its vehicle, the schedule
// the evaluator chose and the route's segment) and reports its violations,
// with, where the rule needs them, its words for a drop-off day and its
// pre-flight findings for the diagnosis. The evaluator checks every route
// with the table (nctd::evaluate stays the single source of truth), the
// drop-off mirror retells the violations with it (core/dropoff.cpp) and
// the diagnosis asks each rule what no plan can meet (core/diagnose.cpp).
//
// The search does not read the table: it keeps the fast forms of the same
// rules, the segment fold (core/route_segment.h), the seat rule
// (core/route_rules.h) and the pairs kernel (core/pairs.h), and every plan
// it returns is judged here.
#include <span>
#include <string>
#include <vector>

#include "core/diagnose.h"
#include "core/evaluator.h"
#include "core/instance.h"
#include "core/route_segment.h"

namespace nctd {

// One route as the rules read it.
struct RouteUnderCheck {
  const Instance& inst;  // pick-up form
  int vehicle;           // vehicle index, or kNoVehicle
  std::span<const int> users;
  const RouteSchedule& schedule;  // the evaluator's: pickups, return time
  const RouteSegment& segment;    // segment_of(inst, users)
  bool given_times;               // the pickups are the plan's own times (Route::pickups)
  const std::string& vehicle_name;
};

// Where a rule reports. With nobody listening (feasibility only), the first
// violation ends the check.
class ViolationSink {
 public:
  explicit ViolationSink(std::vector<Violation>* out) : out_(out) {}
  // Records v; true when the check should stop.
  bool report(Violation v) {
    ok_ = false;
    if (out_) out_->push_back(std::move(v));
    return out_ == nullptr;
  }
  bool ok() const { return ok_; }

 private:
  std::vector<Violation>* out_;
  bool ok_ = true;
};

// What the diagnosis hands the rules: the day as given, its pick-up form,
// and the least time from each node of the pick-up form back to the
// facility over allowed arcs (tasks of homes passed on the way included).
struct DiagnosisView {
  const Instance& day;
  const Instance& inst;
  std::span<const double> least_time_home;
};

struct RouteRule {
  ViolationKind kind;  // the kind it reports
  const char* name;    // the kind's name in plans and messages (to_string)
  // Reports the route's violations to sink; true when the sink asked to stop.
  bool (*check)(const RouteUnderCheck& route, ViolationSink& sink);
  // Optional. The violation, found on the pick-up form, told in drop-off
  // words and times (route: its result mapped back, core/dropoff.cpp);
  // without it the words stay the same.
  std::string (*dropoff_detail)(const Instance& day, const Violation& v, const RouteResult& route) = nullptr;
  // Optional. Findings no plan can avoid: over the whole fleet, then per user.
  void (*diagnose_fleet)(const DiagnosisView& view, std::vector<Diagnosis>& out) = nullptr;
  void (*diagnose_user)(const DiagnosisView& view, int user, std::vector<Diagnosis>& out) = nullptr;
};

// The rules, in the order the evaluator reports their violations.
std::span<const RouteRule> route_rules();
// The rule reporting `kind`, or nullptr (plan-level kinds: cover, duplicates, vehicle number).
const RouteRule* route_rule(ViolationKind kind);

// Checks one route with every rule, in table order; appends to out when
// given (nullptr: stops at the first violation). Returns whether the route
// keeps every rule. An empty route keeps them all.
bool check_route(const Instance& inst, int vehicle, std::span<const int> users, const RouteSchedule& schedule,
                 bool given_times, std::vector<Violation>* out);

}  // namespace nctd
