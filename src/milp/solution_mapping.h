#pragma once
// Between a plan (nctd::Solution) and the MILP's column values.
#include <optional>
#include <string>
#include <vector>

#include "core/solution.h"
#include "milp/model.h"

namespace nctd::milp {

// Column values of a plan: x from its routes, t from core's min-waiting
// schedule (shifted), t0 the return times (0 for unused vehicles), s+/s- as
// their definitions say, z = max OT. Consistent with every row when the plan
// is feasible per nctd::evaluate; check with LinearProgram::max_violation.
std::vector<double> encode_solution(const Model& model, const Solution& sol);

// Routes read from x (value > 0.5), one per used vehicle, in vehicle order.
// nullopt (with *error set) when x does not form routes from the facility
// covering every user once (e.g. a subtour of zero-duration arcs).
std::optional<Solution> decode_solution(const Model& model, const std::vector<double>& values, std::string* error);

}  // namespace nctd::milp
