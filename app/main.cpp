// grainbridge: wet granular flow in rotating drums, from DEM to a continuum prediction.
#include <iostream>

#include "app/commands.hpp"
#include "common/error.hpp"

int main(int argc, char** argv) {
  using namespace grainbridge;
  CLI::App app{"grainbridge " GRAINBRIDGE_VERSION
               ": DEM of wet granular flow in rotating drums, coarse-graining, and a mu(I)-with-cohesion "
               "continuum model of the flowing layer"};
  app.set_version_flag("--version", "grainbridge " GRAINBRIDGE_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  cli::add_check_command(app, exit_code);
  cli::add_run_command(app, exit_code);
  cli::add_inspect_command(app, exit_code);
  cli::add_numbers_command(app, exit_code);
  cli::add_coarse_grain_command(app, exit_code);
  cli::add_analyze_command(app, exit_code);
  cli::add_report_command(app, exit_code);
  cli::add_predict_command(app, exit_code);
  cli::add_calibrate_command(app, exit_code);
  cli::add_sweep_command(app, exit_code);
  cli::add_study_command(app, exit_code);
  cli::add_demo_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "grainbridge: error: " << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "grainbridge: run failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "grainbridge: internal error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
