#include "coupling/calibration/calibration.hpp"

#include <cmath>

#include "common/error.hpp"
#include "coupling/dimensionless_numbers.hpp"

namespace grainbridge::calibration {

namespace {

CaseCalibration select_case(const CaseInput& input, const CalibrationOptions& options) {
  FieldsCellsOptions read;
  read.omega = coupling::rpm_to_rad_per_s(input.omega_rpm);
  read.interface_factor = options.selection.interface_factor;
  read.shear_frame = options.shear_frame;
  read.particle_diameter = options.particle_diameter;
  read.particle_density = options.particle_density;
  read.drum_radius = options.drum.radius;
  read.lifter_diameter = options.drum.lifter_diameter;
  auto fields = read_fields_cells(input.fields, read);
  SelectionCriteria criteria = options.selection;
  criteria.omega = read.omega;
  criteria.particle_diameter = fields.particle_diameter;
  criteria.phi_bed = fields.phi_bed;
  criteria.wall_distance = options.wall_distance_widths * (fields.width > 0.0 ? fields.width : fields.particle_diameter);
  auto selection = select_cells(fields.cells, criteria);
  CaseCalibration out;
  out.input = input;
  out.selection = selection.report;
  out.notes = fields.notes;
  if (fields.width <= 0.0) out.notes.push_back("no CG width recorded: wall distance uses 3 d");
  out.particle_diameter = fields.particle_diameter;
  out.particle_density = fields.particle_density;
  out.phi_bed = fields.phi_bed;
  out.phi_layer = fields.phi_layer;
  out.stress_scale = capillary_stress_scale(input.surface_tension, fields.particle_diameter, options.contact_angle_deg);
  out.selected = std::move(selection.cells);
  return out;
}

DryFit fit_dry_cases(const std::vector<CaseCalibration>& cases) {
  Cells pooled;
  for (const auto& c : cases)
    if (c.input.surface_tension == 0.0) pooled.insert(pooled.end(), c.selected.begin(), c.selected.end());
  return fit_mu_i(pooled);
}

void fit_wet_case(CaseCalibration& c, const MuI& law) {
  c.cohesion = fit_cohesion(c.selected, law, c.stress_scale);
  try {
    c.capillary_cohesion = capillary_cohesion(c.selected, law);
  } catch (const RunError& e) {
    c.notes.push_back(e.what());
  }
}

double mean_of(const std::vector<CaseCalibration>& cases, double CaseCalibration::*member) {
  double sum = 0.0;
  int n = 0;
  for (const auto& c : cases)
    if (std::isfinite(c.*member)) {
      sum += c.*member;
      ++n;
    }
  return n > 0 ? sum / n : std::nan("");
}

double c_e_of(const CaseCalibration& c, const DrumDescription& drum) {
  coupling::DrumState state;
  state.omega_rpm = c.input.omega_rpm;
  state.surface_tension = c.input.surface_tension;
  state.drum_radius = drum.radius;
  state.particle_radius = 0.5 * c.particle_diameter;
  state.density = c.particle_density;
  return coupling::dimensionless_numbers(state).C_E;
}

void fit_cases(CalibrationResult& result, const CalibrationOptions& options, bool has_dry) {
  if (has_dry) {
    result.dry = fit_dry_cases(result.cases);
    result.mu_i = result.dry->law;
  } else {
    result.mu_i = *options.held_mu_i;
  }
  std::vector<Estimate> kappas;
  std::vector<std::pair<double, double>> angles;
  for (auto& c : result.cases) {
    if (c.input.surface_tension > 0.0) {
      fit_wet_case(c, result.mu_i);
      kappas.push_back(c.cohesion->kappa_c);
    }
    if (c.input.theta_deg) angles.emplace_back(c_e_of(c, options.drum), *c.input.theta_deg);
  }
  result.cohesive = !kappas.empty();
  result.kappa_c = combine(kappas);
  result.theta = fit_theta_line(angles, options.unmeasured.theta);
}

}  // namespace

Estimate combine(const std::vector<Estimate>& estimates) {
  if (estimates.empty()) return {0.0, 0.0};
  bool any_zero = false;
  for (const auto& e : estimates) any_zero = any_zero || !(e.half_width_95 > 0.0);
  double sum_w = 0.0, sum = 0.0;
  for (const auto& e : estimates) {
    const double w = any_zero ? 1.0 : 1.0 / (e.half_width_95 * e.half_width_95);
    sum_w += w;
    sum += w * e.value;
  }
  if (any_zero) return {sum / sum_w, 0.0};
  return {sum / sum_w, 1.0 / std::sqrt(sum_w)};
}

ThetaLine fit_theta_line(const std::vector<std::pair<double, double>>& points, ThetaLine fallback) {
  ThetaLine line = fallback;
  line.fitted = false;
  line.cases = static_cast<int>(points.size());
  if (points.size() < 2) return line;
  double mx = 0.0, my = 0.0;
  for (const auto& [x, y] : points) {
    mx += x / static_cast<double>(points.size());
    my += y / static_cast<double>(points.size());
  }
  double sxx = 0.0, sxy = 0.0;
  for (const auto& [x, y] : points) {
    sxx += (x - mx) * (x - mx);
    sxy += (x - mx) * (y - my);
  }
  if (!(sxx > 1e-12)) return line;
  line.slope_deg = sxy / sxx;
  line.intercept_deg = my - line.slope_deg * mx;
  line.fitted = true;
  return line;
}

CalibrationResult calibrate(const std::vector<CaseInput>& inputs, const CalibrationOptions& options) {
  if (inputs.empty()) throw InputError("calibrate: no fields files given");
  CalibrationResult result;
  for (const auto& input : inputs) result.cases.push_back(select_case(input, options));
  const bool has_dry = std::any_of(inputs.begin(), inputs.end(), [](const CaseInput& c) { return c.surface_tension == 0.0; });
  if (!has_dry && !options.held_mu_i)
    throw InputError("calibrate: no dry case (surface tension 0) to fit mu(I): give --dry FIELDS_DRY.h5 or --mu-from RHEOLOGY.toml");
  result.particle_diameter = result.cases.front().particle_diameter;
  result.particle_density = result.cases.front().particle_density;
  result.drum = options.drum;
  result.unmeasured = options.unmeasured;
  result.phi_bed = mean_of(result.cases, &CaseCalibration::phi_bed);
  result.phi_layer = mean_of(result.cases, &CaseCalibration::phi_layer);
  try {
    fit_cases(result, options, has_dry);
  } catch (const RunError& e) {
    result.failure = e.what();
  }
  return result;
}

}  // namespace grainbridge::calibration
