// nctd evaluate DAY PLAN: scores a (minimal or full) solution with the shared evaluator.
#include "apps/commands.h"
#include "apps/output_options.h"
#include "apps/plan_output.h"
#include "apps/travel_options.h"
#include "apps/weights_option.h"
#include "core/evaluator.h"
#include "io/instance_json.h"
#include "io/solution_json.h"

namespace nctd::cli {

Action add_evaluate_command(CLI::App& app) {
  struct Args {
    std::string instance, solution, output, weights;
    bool quiet = false, recompute = false;
    io::LoadOptions travel;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score a plan against its day with the shared evaluator (SPEC §2-3): recomputes the min-waiting schedule,\n"
      "per-vehicle travel/stay/OT, MeanOT, MaxOT, OT and every violation. The plan may be minimal (vehicle + user\n"
      "ids per route). A route's \"pickups\" (times promised to its users, as the full form writes them) are held\n"
      "fixed: a time before the window opens, after it closes, or that the stop before cannot make is a\n"
      "violation; a route without them gets the min-waiting schedule (--recompute-pickups: ignore every given\n"
      "time). Exit 0 feasible, 1 infeasible, 2 bad input.");
  cmd->add_option("instance", args->instance, "day file (nctd-instance/1 JSON)")->required();
  cmd->add_option("solution", args->solution, "plan file (nctd-solution/1 JSON)")->required();
  CLI::Option* output =
      cmd->add_option("-o,--output", args->output, "write the full scored solution JSON here ('-' for stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "do not print the schedule");
  cmd->add_flag("--recompute-pickups", args->recompute,
                "ignore the plan's pickup times and compute the objective's schedule instead (SPEC §3's min-waiting "
                "one; with a deviation weight the one docs/DEVIATION.md defines)");
  add_weights_option(*cmd, args->weights, "score with these objective weights, e.g. travel=1,stay=0");
  add_travel_options(*cmd, args->travel);
  return [args, output] {
    const auto json_out =
        given_output(*output, "-o", args->output, {args->instance, args->solution, args->travel.travel_table});
    const Instance inst = io::load_instance(args->instance, args->travel);
    Solution sol = io::load_solution(args->solution, inst);
    if (args->recompute)
      for (Route& r : sol.routes) r.pickups.clear();
    const Objective objective = objective_for(inst, args->weights);
    const Evaluation ev = evaluate(inst, sol, objective);
    emit_plan(inst, sol, ev, json_out, args->quiet);
    return plan_exit_code(ev);
  };
}

}  // namespace nctd::cli
