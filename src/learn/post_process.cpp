#include "learn/post_process.h"

#include "search/repair.h"

namespace nctd::learn {

PostProcessed post_process(const Instance& inst, const Solution& decoded, const Objective& objective) {
  PostProcessed out;
  search::RepairResult r = search::repair_vehicle_number(inst, decoded.routes);
  out.repaired = r.dropped_routes > 0;
  out.plan.routes = std::move(r.routes);
  out.evaluation = evaluate(inst, out.plan, objective);
  return out;
}

}  // namespace nctd::learn
