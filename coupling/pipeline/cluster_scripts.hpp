#pragma once
// A sweep spread over a cluster (docs/pipeline.md, "On a cluster"): one task per case, each the
// same resumable `sweep --only-case`, and a final `sweep --resume` that finds every case done and
// calibrates, predicts and reports.
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/pipeline/pipeline_command.hpp"
#include "coupling/pipeline/sweep_spec.hpp"

namespace grainbridge::pipeline {

// The command line that runs one case (a cluster task), and the one that gathers the report.
std::string case_command(const std::filesystem::path& spec_file, const PipelineOptions& o,
                         const std::string& case_name);
std::string report_command(const std::filesystem::path& spec_file, const PipelineOptions& o);

// kind "slurm": DIR/cases.slurm (a job array, one case per task), DIR/report.slurm and
// DIR/submit.sh (submits both, the report after every task has ended). kind "commands":
// DIR/commands.txt (one line per case) and DIR/report_command.txt. Returns the files written;
// InputError for another kind.
std::vector<std::filesystem::path> emit_cluster_scripts(const SweepSpec& spec,
                                                        const std::filesystem::path& spec_file,
                                                        const PipelineOptions& o, const std::string& kind,
                                                        const std::filesystem::path& dir);

}  // namespace grainbridge::pipeline
