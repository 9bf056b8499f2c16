#include "coupling/pipeline/pipeline_command.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "common/output_path.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/pipeline/child_process.hpp"
#include "coupling/pipeline/output_lock.hpp"
#include "coupling/pipeline/sweep.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

void add_pipeline_options(CLI::App* sub, PipelineOptions& o, bool out_required) {
  auto* out =
      sub->add_option("--out", o.out, "output directory (report.json, report.csv, README.txt, cases/)");
  if (out_required) out->required();
  sub->add_option("--threads", o.threads, "DEM threads per case (default: the run's default)")
      ->check(cli::thread_count());
  sub->add_option("--jobs", o.jobs,
                  "cases run at once, each with --threads (e.g. --jobs 2 --threads 1 on 2 cores)")
      ->check(cli::whole_number_in(1, 1000000));
  sub->add_option("--steps", o.steps, "DEM steps per case instead of the scene's duration (a shortened run)")
      ->check(cli::whole_number_in(1, static_cast<std::int64_t>(dem::max_steps)));  // run's --steps
  sub->add_flag("--resume", o.resume, "keep the steps whose outputs already exist in --out");
  sub->add_option("--exe", o.executable,
                  "program that runs the steps (default: $GRAINBRIDGE_PIPELINE_EXE or this one)");
}

// One task, the gathering after the tasks, and writing the tasks' scripts are three ways to run:
// --gather with --only-case had run the task alone, and --emit ignored --only-case.
void add_cluster_options(CLI::App* sub, PipelineOptions& o) {
  auto* only_case =
      sub->add_option("--only-case", o.only_case,
                      "run this case's DEM, coarse-graining and analysis alone (one cluster task)");
  auto* gather =
      sub->add_flag("--gather", o.gather,
                    "calibrate, predict and report from the cases' finished steps, running none of "
                    "their DEM or analysis (the last job after the --only-case tasks)");
  sub->add_option("--emit", o.emit,
                  "KIND DIR: write the cluster scripts into DIR instead of running; KIND slurm "
                  "(a job array and a dependent report job) or commands (one line per case)")
      ->expected(2)
      ->excludes(only_case)
      ->excludes(gather);
  only_case->excludes(gather);
}

std::optional<fs::path> find_case_file(const fs::path& relative) {
  if (fs::exists(fs::current_path() / relative)) return fs::current_path() / relative;
  std::error_code ec;
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (int up = 0; !ec && up < 4 && !dir.empty(); ++up, dir = dir.parent_path())
    if (fs::exists(dir / relative)) return dir / relative;
  return std::nullopt;
}

namespace {

std::string cell(const std::optional<double>& v, double scale, int precision) {
  if (!v || !std::isfinite(*v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << scale * *v;
  return s.str();
}

}  // namespace

std::string prediction_table(const SweepOutcome& o) {
  std::ostringstream s;
  s << std::left << std::setw(22) << "case" << std::setw(6) << "role" << std::right << std::setw(6) << "C_E"
    << std::setw(10) << "theta DEM" << std::setw(10) << "theta fit" << std::setw(11) << "h_max DEM"
    << std::setw(11) << "h_max cont" << std::setw(8) << "error" << std::setw(13) << "(DEM theta)"
    << "  status\n";
  for (const auto& c : o.cases) {
    const auto d = c.numbers.C_E > 0.0 ? std::optional<double>(c.numbers.C_E) : std::nullopt;
    s << std::left << std::setw(22) << c.spec.name() << std::setw(6) << c.spec.role << std::right
      << std::setw(6) << cell(d, 1.0, 2) << std::setw(10) << cell(c.theta_deg_dem, 1.0, 1) << std::setw(10)
      << cell(c.theta_deg_predicted, 1.0, 1) << std::setw(9) << cell(c.h_max_dem, 1e3, 2) << "mm"
      << std::setw(9) << cell(c.h_max_continuum, 1e3, 2) << "mm" << std::setw(7)
      << cell(c.h_max_rel_error(), 100.0, 1) << "%" << std::setw(12)
      << cell(c.h_max_rel_error_dem_theta(), 100.0, 1) << "%  " << c.status << "\n";
  }
  return s.str();
}

int run_and_report(SweepSpec spec, const PipelineOptions& o) {
  if (o.threads > 0) spec.threads = o.threads;
  if (o.steps > 0) spec.steps = o.steps;
  SweepRun run;
  run.executable = o.executable.empty() ? pipeline_executable() : fs::path(o.executable);
  if (!fs::exists(run.executable))
    throw InputError("option --exe: " + run.executable.string() + " not found");
  check_directory_path(o.out, "--out");
  run.out = fs::absolute(o.out);
  run.resume = o.resume;
  run.only_case = o.only_case;
  run.gather = o.gather;
  run.jobs = o.jobs;
  // A name that is no case is refused by run_sweep, with the list of cases, and locks nothing.
  std::optional<OutputLock> lock;
  if (o.only_case.empty())
    lock.emplace(run.out);
  else if (std::any_of(spec.cases.begin(), spec.cases.end(),
                       [&](const SweepCase& c) { return c.name() == o.only_case; }))
    lock.emplace(run.out, o.only_case);
  else
    fs::create_directories(run.out);
  if (!o.only_case.empty()) {
    const auto outcome = run_sweep(spec, run);
    const auto& c = outcome.cases.front();
    std::cout << c.spec.name() << ": " << c.status << " (" << c.dir.string() << ")\n";
    return c.ok() ? 0 : 1;
  }
  std::cout << "grainbridge " << spec.name << ": " << spec.cases.size() << " case(s) into "
            << run.out.string() << "\n";
  auto outcome = run_sweep(spec, run);
  write_report(spec, run, outcome);
  int failed = 0;
  for (const auto& c : outcome.cases) failed += c.ok() ? 0 : 1;
  std::cout << prediction_table(outcome);
  std::cout << "rheology: " << outcome.rheology_source << " (" << outcome.calibration_status << ")\n"
            << "results: " << (run.out / "report.json").string() << ", report.csv, README.txt (figures "
            << outcome.figures << ")\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace grainbridge::pipeline
