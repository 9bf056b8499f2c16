#pragma once
// analysis.json (docs/analysis.md, "analysis.json"): writing it from the drum analysis, and reading
// the per-run record the report tabulates.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/drum_analysis.hpp"
#include "common/scales.hpp"

namespace grainbridge::coupling::report {

// Fr, Bo, We, We_paper (labelled), C_E and lambda; an infinite We (dry) is written as null.
// A number, or null when it is absent or not finite (JSON has no inf or NaN).
nlohmann::json finite_or_null(double value);
nlohmann::json optional_json(const std::optional<double>& value);

nlohmann::json numbers_json(const DimensionlessNumbers& numbers, double lambda);
nlohmann::json drum_state_json(const DrumState& state);

nlohmann::json fields_analysis_json(const analysis::DrumFieldAnalysis& analysis);
nlohmann::json clusters_json(const analysis::ClusterStatistics& stats, double mean_diameter);
nlohmann::json parameters_json(const analysis::DrumAnalysisOptions& options);

// One row of the report.
struct RunRecord {
  std::string source;  // the analysis.json it came from
  std::optional<double> omega_rpm, surface_tension, Fr, Bo, We, We_paper, C_E, alpha;
  std::optional<std::array<double, 2>> alpha_interval;
  std::optional<double> surface_slope_deg;  // the central slope (the layer model's theta)
  std::optional<std::string> flow_mode;
  double theta_deg = 0.0;  // repose_angle_deg
  double h_max = 0.0, h_max_d = 0.0;
};

// InputError naming the file and key when a required key (repose_angle_deg, h_max) is missing.
RunRecord read_run_record(const std::filesystem::path& analysis_json);

}  // namespace grainbridge::coupling::report
