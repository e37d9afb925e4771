#pragma once
// The parts of a written plan that come from the engine rather than the
// evaluator, in one form for the CLI and the service: the users a partial
// plan leaves out (solve --allow-unassigned) and what a replan changed.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/instance.h"
#include "engine/replan.h"
#include "search/relaxation.h"

namespace nctd::engine {

// [{"user", "reason", "hints": [{"kind", "detail"[, "minutes" | "partner"]}]}]
nlohmann::json unassigned_json(const Instance& inst, const std::vector<search::UnassignedUser>& users);

// [{"kind", "user"[, "from": {"vehicle", "time"}][, "to": {...}]}]
nlohmann::json changes_json(const std::vector<PlanChange>& changes);

}  // namespace nctd::engine
