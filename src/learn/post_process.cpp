#include "learn/post_process.h"

#include "search/repair.h"

namespace nctd::learn {

PostProcessed post_process(const Instance& inst, const Solution& decoded, const Objective& objective) {
  PostProcessed out;
  search::RepairResult r = search::repair_vehicle_number(inst, decoded.routes);
  out.repaired = r.dropped_routes > 0;
  for (const Route& route : decoded.routes) out.decoded_routes += route.users.empty() ? 0 : 1;
  out.dropped_routes = r.dropped_routes;
  out.failed_user = r.failed_user;
  out.plan.routes = std::move(r.routes);
  out.evaluation = evaluate(inst, out.plan, objective);
  return out;
}

std::string describe(const Instance& inst, const PostProcessed& p) {
  std::string s = std::to_string(p.decoded_routes) + " routes for " + std::to_string(inst.num_vehicles()) + " vehicles";
  if (p.dropped_routes > 0) s += "; Algorithm 3 dropped " + std::to_string(p.dropped_routes);
  if (p.failed_user > 0)
    s += (p.dropped_routes > 0 ? " and" : "; Algorithm 3") + std::string(" could not re-insert ") +
         inst.user_id(p.failed_user);
  if (p.feasible())
    s += "; feasible";
  else if (!p.evaluation.violations.empty())
    s += "; infeasible (" + std::string(to_string(p.evaluation.violations.front().kind)) + ")";
  return s;
}

}  // namespace nctd::learn
