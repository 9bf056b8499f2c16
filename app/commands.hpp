#pragma once
// The subcommands of the `grainbridge` program. Each add_* function registers one subcommand on
// the application; its callback does the work and sets `exit_code` (0 success, 1 failed run).
// Bad input is reported by throwing grainbridge::InputError (exit 2), a failed or unstable run by
// grainbridge::RunError (exit 1); main() turns both into a message and the exit status.
#include <CLI/CLI.hpp>

namespace grainbridge::cli {

void add_check_command(CLI::App& app, int& exit_code);         // dem: validate a scene
void add_run_command(CLI::App& app, int& exit_code);           // dem: run a scene
void add_inspect_command(CLI::App& app, int& exit_code);       // io: what a file holds
void add_numbers_command(CLI::App& app, int& exit_code);       // Fr, Bo, We, C_E
void add_coarse_grain_command(CLI::App& app, int& exit_code);  // particles -> fields
void add_analyze_command(CLI::App& app, int& exit_code);       // repose angle, flow depth, clusters
void add_report_command(CLI::App& app, int& exit_code);        // table and figures over runs
void add_predict_command(CLI::App& app, int& exit_code);       // continuum drum layer model
void add_calibrate_command(CLI::App& app, int& exit_code);     // fit the rheology to fields
void add_sweep_command(CLI::App& app, int& exit_code);         // DEM vs continuum across C_E
void add_study_command(CLI::App& app, int& exit_code);         // accuracy against cost
void add_demo_command(CLI::App& app, int& exit_code);          // the whole pipeline, small

}  // namespace grainbridge::cli
