#pragma once
// Subcommands of the nctd CLI. Each add_* registers its CLI11 subcommand and
// returns the action to run when that subcommand was chosen; the action
// returns the process exit code (core/errors.h). Errors are thrown and mapped
// to exit codes once, in main.
#include <CLI/CLI.hpp>
#include <functional>

namespace nctd::cli {

using Action = std::function<int()>;

Action add_generate_command(CLI::App& app);
Action add_check_command(CLI::App& app);
Action add_evaluate_command(CLI::App& app);
Action add_solve_command(CLI::App& app);
Action add_label_command(CLI::App& app);
Action add_train_command(CLI::App& app);
Action add_model_checksum_command(CLI::App& app);
Action add_experiment_command(CLI::App& app);
Action add_import_command(CLI::App& app);
Action add_import_solution_command(CLI::App& app);
Action add_report_command(CLI::App& app);
Action add_export_command(CLI::App& app);
Action add_replan_command(CLI::App& app);
Action add_matrix_command(CLI::App& app);
Action add_serve_command(CLI::App& app);

}  // namespace nctd::cli
