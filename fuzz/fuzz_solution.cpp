// libFuzzer target: the solution reader against one fixed day (the SPEC §3
// worked example), as `nctd evaluate` runs it: parse_json_text,
// parse_solution, evaluate, solution_to_json. An InputError is the one
// expected way to refuse a plan; anything else is a finding. Whatever the
// reader accepts, the evaluator must score, and the full form it writes must
// read back as the same routes (with the pickup times they were scored with)
// and score the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/solution_json.h"

namespace {

constexpr const char* kWorkedExample = R"({"format": "nctd-instance/1", "name": "worked-example",
  "users": [
    {"id": "a", "pickup": "08:00", "arrive_by": "09:00", "task": 2, "wheelchair": false},
    {"id": "b", "pickup": "08:10", "arrive_by": "09:00", "task": 3, "wheelchair": true},
    {"id": "c", "pickup": "08:05", "arrive_by": "09:00", "task": 2, "wheelchair": false},
    {"id": "d", "pickup": "08:40", "arrive_by": "09:00", "task": 1, "wheelchair": false}],
  "vehicles": [{"id": "v1", "wheelchair_seats": 1, "normal_seats": 2},
               {"id": "v2", "wheelchair_seats": 0, "normal_seats": 3},
               {"id": "v3", "wheelchair_seats": 0, "normal_seats": 2}],
  "incompatible": [["a", "d"]],
  "travel_minutes": [[0,5,8,6,10],[5,0,4,9,12],[8,4,0,7,6],[6,9,7,0,5],[10,12,6,5,0]]})";

const nctd::Instance& day() {
  static const nctd::Instance inst =
      nctd::io::build_instance(nctd::io::parse_instance(nctd::io::parse_json_text(kWorkedExample)));
  return inst;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nctd::Instance& inst = day();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nctd::Solution sol = nctd::io::parse_solution(nctd::io::parse_json_text(text), inst);
    const nctd::Evaluation ev = nctd::evaluate(inst, sol);
    const std::string written = nctd::io::solution_to_json(inst, sol, ev).dump(2);
    const nctd::Solution back = nctd::io::parse_solution(nctd::io::parse_json_text(written), inst);
    // The written form keeps every route (vehicle, users, lock) and carries the pickup times it was scored
    // with, so that reading it back scores the same.
    if (back.routes.size() != sol.routes.size()) std::abort();
    for (size_t r = 0; r < sol.routes.size(); ++r)
      if (back.routes[r].vehicle != sol.routes[r].vehicle || back.routes[r].users != sol.routes[r].users ||
          back.routes[r].locked != sol.routes[r].locked || back.routes[r].pickups != ev.routes[r].schedule.pickups)
        std::abort();  // the written form lost or changed a route
    const nctd::Evaluation again = nctd::evaluate(inst, back);
    if (again.feasible != ev.feasible || again.violations.size() != ev.violations.size() ||
        std::fabs(again.objective - ev.objective) > 1e-9 * (1 + std::fabs(ev.objective)))
      std::abort();  // reading the written plan back changed its score
  } catch (const nctd::InputError&) {
  }
  return 0;
}
