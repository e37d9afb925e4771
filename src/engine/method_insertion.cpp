// The cheapest-insertion construction (search/insertion.h) as a registered method.
#include "engine/registry.h"
#include "search/insertion.h"

namespace nctd::engine {

MethodInfo insertion_method() {
  MethodInfo m;
  m.name = "insertion";
  m.plans_shifts = true;
  m.summary = "cheapest feasible insertion (the constructive heuristic the generators use; instant)";
  m.run = [](const MethodContext& c) {
    MethodOutcome out;
    out.plan = search::construct_cheapest_insertion(c.instance);
    out.status = out.plan ? Status::Feasible : Status::NoSolution;
    return out;
  };
  return m;
}

}  // namespace nctd::engine
