#pragma once
// Runs an accuracy-versus-cost study (docs/study.md): every level through the sweep pipeline
// (DEM runs shared between levels that differ only after the DEM), block estimates for the
// statistical errors, then study.csv, study.json, advice.txt and the Pareto figures.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coupling/pipeline/study_spec.hpp"
#include "coupling/pipeline/sweep.hpp"

namespace grainbridge::pipeline {

// One level's value of one observable with its cost. Per-case observables name their case;
// the calibrated ones (mu_s, mu_2, I_0, kappa_c) are fitted on all of a level's cases ("all").
struct StudyRow {
  std::string knob;
  double value = 0.0;
  bool reference_level = false;
  std::string observable;
  std::string case_name;
  std::optional<double> estimate;
  std::optional<double> error;               // standard error (block averages, or the fit's interval / 1.96)
  std::optional<double> error_interval;      // half-width of the 95 % interval of the estimate
  std::optional<double> reference;           // the estimate at the knob's reference level
  std::optional<double> difference() const;  // estimate - reference
  std::optional<double> difference_error;    // standard error of the difference
  std::optional<double> scaled_difference()
      const;  // |difference|, relative to |reference| for relative observables
  double wall_time =
      0.0;  // s: what the level costs for this observable (DEM scaled to the simulated time used)
  double dem_wall_time = 0.0;  // s: the DEM's share of wall_time
  double cpu_time = 0.0;       // s: the same cost in CPU time, all threads
  std::optional<double> particle_steps_per_second;
  long peak_memory_bytes = 0;
  std::string status = "ok";
};

struct StudyOutcome {
  std::vector<StudyRow> rows;
  std::vector<std::string> commands;
  std::string figures;  // "written" or why not
};

struct StudyRun {
  std::filesystem::path executable;
  std::filesystem::path out;
  bool resume = false;
  int jobs = 1;                 // a level's cases run at once
  std::filesystem::path reuse;  // a study.csv whose levels are taken as measured instead of run
};

StudyOutcome run_study(const StudySpec& spec, const StudyRun& run);

// The columns of study.csv, in order.
const std::vector<std::string>& study_csv_columns();
std::string study_csv(const StudySpec& spec, const StudyOutcome& outcome);

// The measured columns of a study.csv's rows (knob, value, observable, case, estimate, errors,
// costs, status), for `study --reuse`; the reference columns are attached again by the study.
// InputError naming the file, the line and the column on a malformed file.
std::vector<StudyRow> read_study_csv(const std::filesystem::path& file);

// For each knob and observable: the cheapest level within the tolerance of the reference, what
// it saves, and whether the statistics resolve the tolerance; then the DEM-to-continuum cost.
std::string study_advice(const StudySpec& spec, const StudyOutcome& outcome);

// study.csv, study.json, advice.txt (atomically) and the figures into run.out.
void write_study_report(const StudySpec& spec, const StudyRun& run, StudyOutcome& outcome);

}  // namespace grainbridge::pipeline
