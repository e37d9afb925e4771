#pragma once
// The report's driver sheets (issue 34, "driver sheet v2"; docs/DISPATCH.md): one printed A4 page per vehicle that
// a driver can drive from. Its heading names the date, the vehicle and the driver; a small map shows the route;
// per stop it gives who (name, id, the roster's address, phone and other columns), wheelchair and seats, the
// time the user asked for, the time the plan promises, when to be ready at the door, the notes, and boxes to
// tick (picked up / absent); then the facility arrival and the return deadline.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "report/plan_view.h"

namespace nctd::report {

// What a sheet is asked to show beyond the plan.
struct SheetOptions {
  // Minutes before the promised pickup a user is asked to be ready (be_ready_at; nctd report --ready-margin).
  double ready_margin = 5;
};

// Every sheet of the plan, in route order: <section class="sheet" data-route="R">.
std::string driver_sheets(const PlanView& v, const SheetOptions& options);

// A roster's extra columns in the order a driver reads them: the address first, then the phone, then the rest
// by name. Which names count as address and phone (English or Japanese headers) is docs/DISPATCH.md's list.
std::vector<std::pair<std::string, std::string>> extras_for_driver(const std::map<std::string, std::string>& extra);

}  // namespace nctd::report
