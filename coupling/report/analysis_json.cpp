#include "coupling/report/analysis_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace grainbridge::coupling::report {

using nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json optional_json(const std::optional<double>& v) { return v ? finite_or_null(*v) : json(nullptr); }

namespace {

json points_json(const analysis::Polyline& line) {
  json out = json::array();
  for (const auto& p : line) out.push_back({p.x(), p.y()});
  return out;
}

std::optional<double> optional_number(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return it->get<double>();
}

}  // namespace

json numbers_json(const DimensionlessNumbers& n, double lambda) {
  return {
      {"Fr", n.Fr},
      {"Bo", n.Bo},
      {"We", finite_or_null(n.We)},
      {"We_paper", finite_or_null(n.We_paper)},
      {"We_paper_convention", "omega inserted in rpm, as the paper computes it: We_paper = (60/2pi)^2 We"},
      {"C_E", n.C_E},
      {"lambda", lambda}};
}

json drum_state_json(const DrumState& s) {
  return {{"omega_rpm", s.omega_rpm},
          {"omega", rpm_to_rad_per_s(s.omega_rpm)},
          {"surface_tension", s.surface_tension},
          {"drum_radius", s.drum_radius},
          {"particle_radius", s.particle_radius},
          {"density", s.density},
          {"contact_angle_deg", s.contact_angle_deg},
          {"gravity", s.gravity}};
}

json fields_analysis_json(const analysis::DrumFieldAnalysis& a) {
  return {{"repose_angle_deg", a.repose.repose_angle_deg},
          {"surface_slope_deg", a.repose.surface_slope_deg},
          {"x_at_repose_angle", a.repose.x_at_maximum},
          {"straight_slope_deg", a.repose.straight_slope_deg},
          {"straight_part", {a.repose.straight_from, a.repose.straight_to}},
          {"h_max", a.depth.h_max},
          {"h_max_d", a.depth.h_max / a.mean_diameter},
          {"x_at_h_max", a.depth.x_at_h_max},
          {"mean_diameter", a.mean_diameter},
          {"bed_solid_fraction", a.surface.bed_solid_fraction},
          {"surface_level", a.surface.level},
          {"critical_shear_rate", a.regions.critical_rate},
          {"surface", points_json(a.surface.points)},
          {"interface", points_json(a.regions.interface)},
          {"interface_columns",
           {{"surface", a.regions.surface_columns},
            {"interface", a.regions.interface.size()},
            {"under_plug", a.regions.plug_columns}}},
          {"shear_band_top", points_json(a.regions.shear_band_top)},
          {"flow_depth", points_json(a.depth.profile)}};
}

json clusters_json(const analysis::ClusterStatistics& stats, double mean_diameter) {
  std::size_t in_band = 0;
  double depth_sum = 0.0;
  for (const auto& c : stats.clusters) in_band += c.in_shear_band, depth_sum += c.depth_below_surface;
  const double count = static_cast<double>(stats.clusters.size());
  json out = {
      {"sizes", stats.sizes},
      {"count", stats.clusters.size()},
      {"frames_averaged", stats.frames_averaged},
      {"frames_searched", stats.frames_searched},
      {"in_shear_band_fraction", count > 0 ? json(in_band / count) : json(nullptr)},
      {"mean_depth_below_surface", count > 0 ? json(depth_sum / count) : json(nullptr)},
      {"mean_depth_below_surface_d", count > 0 ? json(depth_sum / count / mean_diameter) : json(nullptr)}};
  return out;
}

json parameters_json(const analysis::DrumAnalysisOptions& o) {
  return {{"level_fraction", o.surface.level_fraction},
          {"bed_percentile", o.surface.bed_percentile},
          {"half_window_d", o.repose.half_window_d},
          {"central_fraction", o.repose.central_fraction},
          {"omega", o.interface.omega},
          {"critical_factor", o.interface.critical_factor},
          {"shear_frame", analysis::shear_frame_name(o.shear_frame)},
          {"shear_band_fraction", o.interface.shear_band_fraction},
          {"max_skin_depth_d", o.max_skin_depth_d},
          {"segment_length_d", o.depth.segment_length_d},
          {"max_step_slope", o.depth.max_step_slope}};
}

// The report's numbers within what a drum analysis can give: an angle in [0, 90] deg, depths,
// speeds and dimensionless numbers finite and not negative. An edited or broken analysis.json
// (theta = 1e300, gamma = -1) had entered the fits as it was.
void check_ranges(const RunRecord& r, const std::filesystem::path& path) {
  const auto fail = [&](const char* key, double v, const char* expected) {
    std::ostringstream s;
    s << path.string() << ": key '" << key << "' = " << v << ": expected " << expected;
    throw InputError(s.str());
  };
  if (!(r.theta_deg >= 0.0 && r.theta_deg <= 90.0))
    fail("repose_angle_deg", r.theta_deg, "an angle in [0, 90] deg");
  const std::pair<const char*, std::optional<double>> non_negative[] = {
      {"h_max", r.h_max},
      {"h_max_d", r.h_max_d},
      {"surface_tension", r.surface_tension},
      {"Fr", r.Fr},
      {"Bo", r.Bo},
      {"We", r.We},
      {"We_paper", r.We_paper},
      {"C_E", r.C_E}};
  for (const auto& [key, v] : non_negative)
    if (v && !(std::isfinite(*v) && *v >= 0.0)) fail(key, *v, "a finite number >= 0");
  if (r.omega_rpm && !(std::isfinite(*r.omega_rpm) && *r.omega_rpm > 0.0))
    fail("omega_rpm", *r.omega_rpm, "a finite number > 0");
  if (r.surface_slope_deg && !(*r.surface_slope_deg >= -90.0 && *r.surface_slope_deg <= 90.0))
    fail("surface_slope_deg", *r.surface_slope_deg, "an angle in [-90, 90] deg");
}

template <class Required>
void fill_record(const json& j, RunRecord& r, const Required& required) {
  r.theta_deg = required("repose_angle_deg");
  r.h_max = required("h_max");
  r.h_max_d = required("h_max_d");
  r.omega_rpm = optional_number(j, "omega_rpm");
  r.surface_tension = optional_number(j, "surface_tension");
  r.Fr = optional_number(j, "Fr");
  r.Bo = optional_number(j, "Bo");
  r.We = optional_number(j, "We");
  r.We_paper = optional_number(j, "We_paper");
  r.C_E = optional_number(j, "C_E");
  r.alpha = optional_number(j, "alpha");
  r.surface_slope_deg = optional_number(j, "surface_slope_deg");
  if (j.contains("alpha_interval") && j["alpha_interval"].is_array() && j["alpha_interval"].size() == 2 &&
      j["alpha_interval"][0].is_number() && j["alpha_interval"][1].is_number())
    r.alpha_interval =
        std::array<double, 2>{j["alpha_interval"][0].get<double>(), j["alpha_interval"][1].get<double>()};
  if (j.contains("flow_mode") && j["flow_mode"].is_object() && j["flow_mode"].contains("mode") &&
      j["flow_mode"]["mode"].is_string())
    r.flow_mode = j["flow_mode"]["mode"].get<std::string>();
}

RunRecord read_run_record(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open the analysis file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": expected JSON (" + e.what() + ")");
  }
  const auto required = [&](const char* key) {
    const auto v = optional_number(j, key);
    if (!v)
      throw InputError(path.string() + ": key '" + key + "': expected a number (is this an analysis.json?)");
    return *v;
  };
  RunRecord r;
  r.source = path.string();
  try {
    fill_record(j, r, required);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": expected numbers for the report keys (" + e.what() + ")");
  }
  check_ranges(r, path);
  return r;
}

}  // namespace grainbridge::coupling::report
