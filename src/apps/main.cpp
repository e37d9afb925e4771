// nctd: plans the daily pick-up runs of nursing-care facilities.
#include <fmt/core.h>

#include <exception>
#include <map>

#include "apps/commands.h"
#include "core/errors.h"
#include "engine/registry.h"
#include "learn/model_method.h"

int main(int argc, char** argv) {
  CLI::App app{
      "nctd - nursing-care transport dispatch: plans which vehicle fetches which user, in what order and when.\n"
      "Exit codes: 0 ok / feasible, 1 infeasible plan, 2 bad input (nothing written), 3 internal error,\n"
      "4 no feasible plan found, 5 interrupted (solve: the best plan so far was written; label: the finished\n"
      "labels are kept). docs/RELIABILITY.md"};
  app.require_subcommand(1);
  // The learned dispatcher's method; its LibTorch half loads on first use.
  nctd::engine::register_method(nctd::learn::plugin_model_method());
  for (auto& m : nctd::learn::plugin_rl_methods()) nctd::engine::register_method(std::move(m));
  app.set_version_flag("--version", "nctd " NCTD_VERSION);
  std::map<CLI::App*, nctd::cli::Action> actions;
  auto add = [&](nctd::cli::Action (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    nctd::cli::Action act = adder(app);
    actions[app.get_subcommands({}).at(before)] = std::move(act);
  };
  add(nctd::cli::add_generate_command);
  add(nctd::cli::add_import_command);
  add(nctd::cli::add_import_solution_command);
  add(nctd::cli::add_check_command);
  add(nctd::cli::add_evaluate_command);
  add(nctd::cli::add_report_command);
  add(nctd::cli::add_export_command);
  add(nctd::cli::add_solve_command);
  add(nctd::cli::add_replan_command);
  add(nctd::cli::add_matrix_command);
  add(nctd::cli::add_label_command);
  add(nctd::cli::add_train_command);
  add(nctd::cli::add_model_checksum_command);
  add(nctd::cli::add_experiment_command);
  add(nctd::cli::add_serve_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: printed by CLI11
    // Errors of CLI11's own checks in nctd's one form, like every other input error.
    fmt::print(stderr, "nctd: error: {}\nRun with --help for more information.\n", e.what());
    return nctd::kExitInputError;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
    return nctd::kExitInputError;
  } catch (const nctd::InputError& e) {
    fmt::print(stderr, "nctd: error: {}\n", e.what());
    return e.exit_code();
  } catch (const nctd::Error& e) {
    fmt::print(stderr, "nctd: internal error: {}\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "nctd: internal error: {}\n", e.what());
    return nctd::kExitInternal;
  }
}
