#pragma once
// `nctd report`: one self-contained, offline HTML page of a scored plan (no
// external file, font or script): the KPIs, an SVG map of the routes (a
// colour per vehicle, wheelchair users marked), a timeline per vehicle, and a
// printable sheet per driver (report/driver_sheet.h; one A4 page each when
// printed, after the KPIs and a page with the map and the timeline). Every
// user of the day appears in it: served users in their route, the rest as
// unassigned.
#include <string>
#include <vector>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/solution.h"
#include "report/driver_sheet.h"

namespace nctd::report {

// What a plan file says beyond its routes (nctd report reads it from the
// plan, or works it out): why each unassigned user is left out and what one
// change would admit them, and one change for them all.
struct LeftOut {
  std::string user, reason;
  std::vector<std::string> hints;
};
// One user to phone after a replan (the plan file's `call_list`, nctd replan): who, and the vehicle and time
// before and after (empty / negative when there was none: an added user; a cancelled one has no "now").
struct Call {
  std::string user, kind;  // kind: moved, retimed, added, cancelled
  std::string was_vehicle, now_vehicle;
  double was_time = -1, now_time = -1;
  bool call = true;  // on the call list; false: a change the drivers' sheets carry, no call needed
};

struct ReportNotes {
  std::vector<LeftOut> left_out;
  std::string set_hint;
  std::vector<Call> calls;  // from a replan's plan file: its changes, the calls to make with a box to tick
};

std::string html_report(const Instance& inst, const Solution& sol, const Evaluation& ev, const ReportNotes& notes = {},
                        const SheetOptions& options = {});

// Text made safe inside HTML and SVG elements and attribute values.
std::string html_escape(const std::string& text);

// The colour of the k-th route on the map, the timeline and the sheets.
std::string route_colour(int k);

}  // namespace nctd::report
