#pragma once
// Shared output of the commands that produce a plan (solve, evaluate): the
// full solution JSON (to a file, atomically, or to stdout with "-") and the
// human-readable schedule on the terminal.
#include <cstdio>
#include <optional>
#include <string>

#include "core/evaluator.h"
#include "core/instance.h"
#include "core/solution.h"
#include "io/output_target.h"
#include "search/relaxation.h"

namespace nctd::cli {

// Prints the per-vehicle schedule: HH:MM pickups, wheelchair marks, waits,
// return times, per-vehicle OT, the objective and every violation.
void print_plan(std::FILE* out, const Instance& inst, const Solution& sol, const Evaluation& ev);

// Writes the JSON (if json_out is given; checked when the command started)
// and prints the plan (to stderr when the JSON goes to stdout, or not at all
// when quiet).
// A partial plan's unassigned users (solve --allow-unassigned) go into the
// JSON as "unassigned" and are printed after the schedule with their hints;
// set_hint (one change for them all) as "unassigned_set_hint".
void emit_plan(const Instance& inst, const Solution& sol, const Evaluation& ev,
               const std::optional<io::OutputTarget>& json_out, bool quiet,
               const std::vector<search::UnassignedUser>& unassigned = {}, const std::string& set_hint = "");

// Exit code for a scored plan: 0 feasible, 1 infeasible.
int plan_exit_code(const Evaluation& ev);

}  // namespace nctd::cli
