#pragma once
// What calibration leaves behind: the rheology TOML in the layout of docs/continuum.md ("Rheology
// parameters and continuum predictions"), read by `grainbridge predict --rheology`, with the 95 %
// intervals as comments; and calibration.json with parameters, intervals and cells per case.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "continuum/drum_layer_model.hpp"
#include "coupling/calibration/calibration.hpp"

namespace grainbridge::calibration {

// Written when no flowing or bed cells were found: the layer model's own defaults.
inline const double default_phi_layer = continuum::LayerProblem{}.phi_layer;
inline const double default_phi_bed = continuum::LayerProblem{}.phi_bed;

std::string rheology_toml(const CalibrationResult& result);
nlohmann::json calibration_json(const CalibrationResult& result);
nlohmann::json estimate_json(const Estimate& e);

// Where a failed fit's report goes: beside `json_path`, "calibration.failed.json" for
// "calibration.json", so that a failure never overwrites the report of an earlier good fit that
// its rheology file names.
std::filesystem::path failure_report_path(const std::filesystem::path& json_path);

// Writes both files atomically and removes an earlier failure report; when a fit failed, only the
// failure report (with its "error"), leaving an earlier good pair as it was.
void write_calibration(const CalibrationResult& result, const std::filesystem::path& rheology_path,
                       const std::filesystem::path& json_path);

}  // namespace grainbridge::calibration
