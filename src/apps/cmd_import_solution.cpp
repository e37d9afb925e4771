// nctd import-solution DAY --mps model.mps --sol FILE: another solver's solution of the MILP nctd exported, as a
// plan the evaluator scores (milp/solution_file.h, issue 16).
#include <fmt/core.h>

#include <cmath>

#include "apps/commands.h"
#include "apps/output_options.h"
#include "apps/plan_output.h"
#include "apps/travel_options.h"
#include "apps/weights_option.h"
#include "core/evaluator.h"
#include "core/fmt_detail.h"
#include "io/exchange.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "milp/solution_file.h"

namespace nctd::cli {

Action add_import_solution_command(CLI::App& app) {
  struct Args {
    std::string instance, mps, sol, vroom, output, weights;
    bool quiet = false;
    io::LoadOptions travel;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "import-solution",
      "Read another solver's solution of the MILP that `nctd solve --method milp --export model.mps` wrote for\n"
      "this day, and score the plan it describes with the evaluator (SPEC §3). The solution file may be CBC's\n"
      "(`cbc model.mps solve solu FILE`), HiGHS's (`--solution_file`), Gurobi's (.sol) or SCIP's (`write\n"
      "solution`); the layout is recognised. The MPS file must be this day's MILP: the same columns, objective\n"
      "coefficients and bounds (give --weights when it was exported with other weights). The plan's routes are\n"
      "the arcs set to 1; the pickup times are the evaluator's.\n"
      "Or --vroom FILE: VROOM's output for the day `nctd export --format vroom` wrote (job i is user i; jobs it\n"
      "left unassigned are violations). Exit 0 feasible, 1 infeasible, 2 bad input. docs/VRPTW.md (Exchange)");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("--mps", args->mps, "the exported model (solve --method milp --export)");
  cmd->add_option("--sol", args->sol, "the solver's solution file, with --mps");
  cmd->add_option("--vroom", args->vroom, "VROOM's solution JSON, instead of --mps/--sol");
  CLI::Option* output =
      cmd->add_option("-o,--output", args->output, "write the scored plan JSON here ('-' for stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "do not print the schedule");
  add_weights_option(*cmd, args->weights, "the objective weights the model was exported with, e.g. stay=0.5");
  add_travel_options(*cmd, args->travel);
  return [args, output] {
    if (args->vroom.empty() && (args->mps.empty() || args->sol.empty()))
      throw InputError(args->mps.empty() ? "--mps" : "--sol", "give --mps and --sol, or --vroom");
    if (!args->vroom.empty() && (!args->mps.empty() || !args->sol.empty()))
      throw InputError("--vroom", "give --mps and --sol, or --vroom, not both");
    const auto json_out = given_output(*output, "-o", args->output,
                                       {args->instance, args->mps, args->sol, args->vroom, args->travel.travel_table});
    const Instance inst = io::load_instance(args->instance, args->travel);
    const Objective objective = objective_for(inst, args->weights);
    if (!args->vroom.empty()) {
      const io::VroomSolution v = io::parse_vroom_solution(io::read_text_file(args->vroom), args->vroom, inst);
      const Evaluation ev = evaluate(inst, v.plan, objective);
      emit_plan(inst, v.plan, ev, json_out, args->quiet);
      size_t routed = 0;
      for (const Route& r : v.plan.routes) routed += r.users.size();
      fmt::print(stderr,
                 "VROOM solution: {} routes, {} users in no route ({} listed unassigned), cost {}; the evaluator's "
                 "objective: {}\n",
                 v.plan.routes.size(), static_cast<size_t>(inst.num_users()) - routed, v.unassigned,
                 v.cost ? detail::fmtnum(*v.cost) + " s" : "not given", detail::fmtnum(ev.objective));
      return plan_exit_code(ev);
    }
    const milp::ImportedSolution imported = milp::import_solver_solution(inst, objective, args->mps, args->sol);
    const Evaluation ev = evaluate(inst, imported.plan, objective);
    emit_plan(inst, imported.plan, ev, json_out, args->quiet);
    const milp::SolverSolution& f = imported.file;
    std::string line = fmt::format(
        "{} solution{}: objective {}; the evaluator's: {}", f.solver, f.status.empty() ? "" : " (" + f.status + ")",
        f.objective ? detail::fmtnum(*f.objective) : "not given", detail::fmtnum(ev.objective));
    // The evaluator takes the routes and computes their min-waiting times: never more than the solver's value for
    // a solution that keeps every row, less when the solver's times wait longer than they need to.
    if (f.objective && std::fabs(*f.objective - ev.objective) > 1e-6 * std::max(1.0, std::fabs(ev.objective)))
      line += ev.objective < *f.objective ? " (lower: the solver's pickup times wait longer than needed)"
                                          : " (higher: the solver's values break a row within its tolerance)";
    fmt::print(stderr, "{}\n", line);
    return plan_exit_code(ev);
  };
}

}  // namespace nctd::cli
