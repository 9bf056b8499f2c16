#pragma once
// What `sweep` and `demo` share on the command line: options, running and the final message.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coupling/pipeline/sweep_spec.hpp"

namespace grainbridge::pipeline {

struct PipelineOptions {
  std::string out;
  std::string executable;  // default: $GRAINBRIDGE_PIPELINE_EXE or this program
  int threads = 0;
  int jobs = 1;    // cases run at once
  long steps = 0;  // 0: the scene's full duration
  bool resume = false;
  std::string only_case;          // run one case's DEM and analysis, no calibration or report
  bool gather = false;            // calibrate, predict and report from the cases' finished steps
  std::vector<std::string> emit;  // {"slurm" | "commands", DIR}: write the cluster scripts instead
};

void add_pipeline_options(CLI::App* sub, PipelineOptions& options, bool out_required);
// --only-case and --emit, which only `sweep` has.
void add_cluster_options(CLI::App* sub, PipelineOptions& options);

// Applies the command-line overrides, runs the sweep, writes the report and prints where it is.
// Returns the exit status: 0 when every case succeeded, 1 otherwise (the report is written anyway).
int run_and_report(SweepSpec spec, const PipelineOptions& options);

// The table printed at the end of a sweep: case, C_E, theta DEM and from the fitted line, h_max DEM
// and continuum, the error, and the error with the DEM's theta.
struct SweepOutcome;
std::string prediction_table(const SweepOutcome& outcome);

// cases/NAME found in the working directory or above the program's directory.
std::optional<std::filesystem::path> find_case_file(const std::filesystem::path& relative);

}  // namespace grainbridge::pipeline
