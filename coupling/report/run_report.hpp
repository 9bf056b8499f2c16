#pragma once
// The report across runs (`grainbridge report`): one row per analysed run and the paper's fits,
// theta against C_E, the collapsing lambda and Pearson's r of h_max with alpha.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coupling/report/analysis_json.hpp"
#include "coupling/report/fits.hpp"

namespace grainbridge::coupling::report {

struct RunReport {
  std::vector<RunRecord> runs;
  std::optional<LineWithR2> theta_vs_C_E;  // runs with C_E as recorded (lambda of each analysis)
  std::optional<LambdaFit> lambda_fit;     // runs with Bo and Fr
  std::optional<double> pearson_h_max_alpha;
  std::size_t runs_with_alpha = 0;
};

RunReport build_report(std::vector<RunRecord> runs);

std::string report_csv(const RunReport& report);
nlohmann::json report_json(const RunReport& report);

// Writes DIR/report.csv and DIR/report.json atomically (creating DIR).
void write_report(const RunReport& report, const std::filesystem::path& dir);

}  // namespace grainbridge::coupling::report
