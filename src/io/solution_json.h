#pragma once
// The solution file of SPEC §7 ("format": "nctd-solution/1"), both ways.
//
// Reading accepts the minimal form (format, instance, routes of vehicle +
// users) and the full form solution_to_json writes; the computed fields
// (pickups, return, travel, stay, ot, objective, feasible, violations) are
// accepted and ignored, since the evaluator recomputes them. Provenance
// (method, seed, runtime_ms, status, stats) is read back into the Solution.
// Only ids are checked here: a user listed twice or a vehicle given two
// routes is a plan violation for the evaluator to report, not an input error.
#include <nlohmann/json.hpp>
#include <string>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/solution.h"

namespace nctd::io {

inline constexpr const char* kSolutionFormat = "nctd-solution/1";

// Throws InputError(path, rule): unknown ids, wrong types, unknown keys, or an
// "instance" name other than inst.name(). "vehicle": null maps to kNoVehicle.
Solution parse_solution(const nlohmann::json& j, const Instance& inst);

Solution load_solution(const std::string& path, const Instance& inst);

// The full form: one entry per route of sol (its order), with the schedule
// and costs of ev = evaluate(inst, sol), the objective, feasibility,
// violations and provenance ("status"/"stats" only when non-empty; a
// non-finite stat, e.g. an infinite gap, is written as null and read back as NaN).
nlohmann::json solution_to_json(const Instance& inst, const Solution& sol, const Evaluation& ev);

}  // namespace nctd::io
