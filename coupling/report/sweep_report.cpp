// The pipeline report (docs/pipeline.md, "What DIR holds"): report.json, report.csv, README.txt
// and the figures.
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "coupling/pipeline/sweep.hpp"
#include "coupling/report/figures.hpp"
#include "coupling/report/run_report.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using coupling::report::finite_or_null;
using coupling::report::optional_json;

// The columns of report.csv, in the order of docs/pipeline.md, then the diagnostics.
const std::vector<std::string> columns = {"surface_tension",
                                          "rpm",
                                          "Fr",
                                          "Bo",
                                          "We",
                                          "We_paper",
                                          "C_E",
                                          "role",
                                          "theta_deg_dem",
                                          "h_max_dem",
                                          "h_max_continuum",
                                          "alpha",
                                          "dem_wall_time",
                                          "continuum_wall_time",
                                          "h_max_rel_error",
                                          "converged",
                                          "status",
                                          "directory",
                                          "theta_deg_predicted",
                                          "h_max_continuum_dem_theta",
                                          "h_max_rel_error_dem_theta",
                                          "prediction_error",
                                          "repose_angle_deg_dem",
                                          "flow_mode"};

json case_json(const CaseOutcome& c, const fs::path& out) {
  return {{"surface_tension", c.spec.surface_tension},
          {"rpm", c.spec.omega_rpm},
          {"Fr", finite_or_null(c.numbers.Fr)},
          {"Bo", finite_or_null(c.numbers.Bo)},
          {"We", finite_or_null(c.numbers.We)},  // null when dry (infinite)
          {"We_paper", finite_or_null(c.numbers.We_paper)},
          {"C_E", finite_or_null(c.numbers.C_E)},
          {"role", c.spec.role},
          {"theta_deg_dem", optional_json(c.theta_deg_dem)},
          {"h_max_dem", optional_json(c.h_max_dem)},
          {"h_max_continuum", optional_json(c.h_max_continuum)},
          {"alpha", optional_json(c.alpha)},
          {"dem_wall_time", optional_json(c.dem_wall_time)},
          {"continuum_wall_time", optional_json(c.continuum_wall_time)},
          {"h_max_rel_error", optional_json(c.h_max_rel_error())},
          {"converged", c.converged ? json(*c.converged) : json(nullptr)},
          {"status", c.status},
          {"directory", fs::relative(c.dir, out).string()},
          {"theta_deg_predicted", optional_json(c.theta_deg_predicted)},
          {"repose_angle_deg_dem", optional_json(c.repose_angle_deg_dem)},
          {"h_max_continuum_dem_theta", optional_json(c.h_max_continuum_dem_theta)},
          {"h_max_rel_error_dem_theta", optional_json(c.h_max_rel_error_dem_theta())},
          {"prediction_error", c.prediction_error.empty() ? json(nullptr) : json(c.prediction_error)},
          {"flow_mode", c.flow_mode ? json(*c.flow_mode) : json(nullptr)}};
}

struct ErrorStats {
  std::optional<double> mean_abs, max_abs, bias;
  int cases = 0;
};

enum class Wetness { any, dry, wet };

bool matches(const CaseOutcome& c, Wetness w) {
  return w == Wetness::any || (w == Wetness::dry) == (c.spec.surface_tension == 0.0);
}

ErrorStats error_stats(const std::vector<CaseOutcome>& cases, const std::string& role,
                       Wetness wetness = Wetness::any,
                       std::optional<double> (CaseOutcome::*error)() const = &CaseOutcome::h_max_rel_error) {
  ErrorStats s;
  double sum_abs = 0.0, sum = 0.0, max_abs = 0.0;
  for (const auto& c : cases) {
    const auto e = (c.*error)();
    if (c.spec.role != role || !e || !matches(c, wetness)) continue;
    sum_abs += std::abs(*e);
    sum += *e;
    max_abs = std::max(max_abs, std::abs(*e));
    ++s.cases;
  }
  if (s.cases > 0) {
    s.mean_abs = sum_abs / s.cases;
    s.max_abs = max_abs;
    s.bias = sum / s.cases;
  }
  return s;
}

// The analysed cases as `grainbridge report` gives them: `runs`, the rows the figure script draws,
// and `fits`, the paper's fits over them, so both come from the same analysis files.
json across_runs_json(const SweepOutcome& o) {
  std::vector<coupling::report::RunRecord> records;
  int unreadable = 0;
  for (const auto& c : o.cases) {
    if (!c.analysed()) continue;
    try {
      records.push_back(coupling::report::read_run_record(c.dir / "analysis.json"));
    } catch (const InputError&) {
      ++unreadable;  // an analysis without the numbers the fits need
    }
  }
  json across = coupling::report::report_json(coupling::report::build_report(std::move(records)));
  across["fits"]["analyses_not_used"] = unreadable;
  return across;
}

json summary_json(const SweepOutcome& o) {
  const auto test = error_stats(o.cases, "test");
  const auto train = error_stats(o.cases, "train");
  int ok = 0;
  for (const auto& c : o.cases) ok += c.ok() ? 1 : 0;
  json by_kind = json::object();
  for (const auto& role : {"train", "test"})
    for (const auto& [name, w] : {std::pair{"dry", Wetness::dry}, std::pair{"wet", Wetness::wet}}) {
      const auto line = error_stats(o.cases, role, w);
      const auto own = error_stats(o.cases, role, w, &CaseOutcome::h_max_rel_error_dem_theta);
      by_kind[std::string(role) + "_" + name] = {{"cases", line.cases},
                                                 {"max_abs", optional_json(line.max_abs)},
                                                 {"mean_abs", optional_json(line.mean_abs)},
                                                 {"max_abs_dem_theta", optional_json(own.max_abs)}};
    }
  return {{"h_max_rel_error_by_kind", by_kind},
          {"h_max_rel_error_test_mean", optional_json(test.mean_abs)},
          {"h_max_rel_error_test_max", optional_json(test.max_abs)},
          {"h_max_rel_error_test_bias", optional_json(test.bias)},
          {"test_cases_compared", test.cases},
          {"h_max_rel_error_train_mean", optional_json(train.mean_abs)},
          {"h_max_rel_error_train_max", optional_json(train.max_abs)},
          {"train_cases_compared", train.cases},
          {"cases", o.cases.size()},
          {"cases_ok", ok}};
}

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string quoted = "\"";
    for (char ch : s) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return quoted + "\"";
  }
  return v.dump();
}

std::string readme(const SweepSpec& spec, const SweepRun& run, const SweepOutcome& o) {
  std::ostringstream s;
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  s << "grainbridge pipeline: " << spec.name << "\n" << std::string(20 + spec.name.size(), '=') << "\n\n";
  if (!spec.description.empty()) s << spec.description << "\n\n";
  s << "Finished " << std::put_time(std::gmtime(&now), "%Y-%m-%d %H:%M:%S UTC") << " with "
    << run.executable.string() << ".\n"
    << "Base scene: " << spec.base_scene.string() << "\n"
    << "Cases: " << o.cases.size()
    << " (surface tension x drum speed); each in cases/<name>/ with its scene.toml,\n"
    << "run/ (DEM output), fields.h5 (coarse-grained), analysis.json, predict/ and logs/.\n\n"
    << "Rheology used for the predictions: "
    << (o.rheology.empty() ? std::string("none") : o.rheology.string()) << " (" << o.rheology_source
    << "; calibration " << o.calibration_status << ").\n"
    << "Predictions take theta from the calibrated theta(C_E) line (theta_deg_predicted), as a prediction "
       "for a\n"
    << "new (gamma, omega) must; h_max_continuum_dem_theta is the same model at the DEM's own theta, which\n"
    << "tests the rheology and the layer model without the angle.\n\n"
    << "Files: report.json (cases, calibration, summary), report.csv (one row per case), figures ("
    << o.figures
    << ").\nh_max_rel_error = (h_max_continuum - h_max_dem) / h_max_dem; the summary means are of "
       "|error|.\n\n"
    << "Case status:\n";
  for (const auto& c : o.cases)
    s << "  " << c.spec.name() << " [" << c.spec.role << "]: " << c.status << "\n";
  s << "\nCommands run:\n";
  for (const auto& c : o.commands) s << "  " << c << "\n";
  return s.str();
}

std::string draw_figures(const SweepRun& run) {
  coupling::report::FigureRequest request;
  request.report_json = run.out / "report.json";
  request.out_dir = run.out;
  request.script = coupling::report::find_figure_script();
  request.log = run.out / "logs" / "figures.log";
  if (const auto failure = coupling::report::draw_figures(request)) return "not drawn: " + *failure;
  return "written by " + request.script->string();
}

}  // namespace

json report_json(const SweepSpec& spec, const SweepOutcome& o) {
  json j;
  j["name"] = spec.name;
  j["base_scene"] = spec.base_scene.string();
  j["cases"] = json::array();
  for (const auto& c : o.cases) j["cases"].push_back(case_json(c, c.dir.parent_path().parent_path()));
  j["calibration"] = o.calibration.is_null() ? json::object() : o.calibration;
  j["calibration"]["source"] = o.rheology_source;
  j["calibration"]["status"] = o.calibration_status;
  j["calibration"]["rheology_file"] = o.rheology.string();
  j["summary"] = summary_json(o);
  const json across = across_runs_json(o);
  j["runs"] = across["runs"];
  j["fits"] = across["fits"];
  return j;
}

std::string report_csv(const SweepOutcome& o) {
  std::ostringstream s;
  for (std::size_t k = 0; k < columns.size(); ++k) s << (k ? "," : "") << columns[k];
  s << "\n";
  for (const auto& c : o.cases) {
    const json row = case_json(c, c.dir.parent_path().parent_path());
    for (std::size_t k = 0; k < columns.size(); ++k) s << (k ? "," : "") << csv_cell(row[columns[k]]);
    s << "\n";
  }
  return s.str();
}

void write_report(const SweepSpec& spec, const SweepRun& run, SweepOutcome& o) {
  fs::create_directories(run.out / "logs");
  write_text_atomically(run.out / "report.json", report_json(spec, o).dump(2) + "\n");
  write_text_atomically(run.out / "report.csv", report_csv(o));
  o.figures = draw_figures(run);
  write_text_atomically(run.out / "README.txt", readme(spec, run, o));
}

}  // namespace grainbridge::pipeline
