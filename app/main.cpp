// grainbridge: wet granular flow in rotating drums, from DEM to a continuum prediction.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "dem/parallel/communicator.hpp"

namespace {

// CLI11 reads a first word that names no command as a stray argument and asks for a subcommand.
std::optional<std::string> unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
  const std::string word = argv[1];
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == word) return std::nullopt;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return "'" + word + "' is not a command; the commands are " + names + " (grainbridge --help)";
}

}  // namespace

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
  // Under mpirun an error every rank meets (bad input, an unstable step) is reported by rank 0 and
  // ends each rank with its code. An error of one rank alone (an internal one, or rank 0's output
  // mid-run) ends all ranks at once, as the others would wait for it in the next exchange.
  const dem::Communicator& comm = dem::Communicator::world();
  auto fail = [&](const char* kind, const std::exception& e, int code) {
    const bool agreed = dynamic_cast<const InputError*>(&e) != nullptr ||
                        dynamic_cast<const dem::AgreedError*>(&e) != nullptr;
    if (comm.rank() == 0 || !agreed) {
      std::cerr << "grainbridge: " << kind << e.what();
      if (comm.parallel() && !agreed) std::cerr << " [rank " << comm.rank() << " of " << comm.size() << "]";
      std::cerr << "\n" << std::flush;
    }
    if (comm.parallel() && !agreed) comm.abort(code);
    return code;
  };
  if (comm.parallel() && (argc < 2 || std::string(argv[1]) != "run")) {
    if (comm.rank() == 0)
      std::cerr << "grainbridge: error: under mpirun only `grainbridge run` is spread over the ranks; "
                   "start other commands without mpirun\n";
    return 2;
  }
  if (const auto unknown = unknown_command(app, argc, argv)) {
    if (comm.rank() == 0) std::cerr << "grainbridge: error: " << *unknown << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    return fail("error: ", e, 2);
  } catch (const RunError& e) {
    return fail("run failed: ", e, 1);
  } catch (const dem::AgreedError& e) {
    return fail(e.exit_code() == 2 ? "error: " : "run failed: ", e, e.exit_code());
  } catch (const std::filesystem::filesystem_error& e) {  // the disk or a path, not a bug
    return fail("run failed: ", e, 1);
  } catch (const std::exception& e) {
    return fail("internal error: ", e, 1);
  }
  // A result printed into a full disk or a closed pipe is lost: that is a failed run, not a success.
  if (!(std::cout << std::flush)) {
    std::cerr << "grainbridge: run failed: could not write to standard output\n";
    return 1;
  }
  return exit_code;
}
