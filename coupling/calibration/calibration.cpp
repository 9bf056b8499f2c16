#include "coupling/calibration/calibration.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "coarse_grain/fields/derived_fields.hpp"
#include "common/error.hpp"
#include "common/scales.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/calibration/calibration_output.hpp"
#include "coupling/calibration/layer_deficit.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"
#include "coupling/report/fits.hpp"

namespace grainbridge::calibration {

namespace {

namespace fs = std::filesystem;

// The contact angle of F0 (rad): the one given, else the one the fields were coarse-grained with,
// so that kappa_c and the fields' reduced pressure share one scale. Both, and different: an error.
double capillary_contact_angle(const CalibrationOptions& options, const FieldsCells& fields,
                               const fs::path& path) {
  const auto given = options.contact_angle_deg
                         ? std::optional(*options.contact_angle_deg * std::numbers::pi / 180.0)
                         : std::nullopt;
  if (given && fields.contact_angle && std::abs(*given - *fields.contact_angle) > 1e-9)
    throw InputError(path.string() + ": coarse-grained with contact angle " +
                     std::to_string(*fields.contact_angle * 180.0 / std::numbers::pi) +
                     " deg, --contact-angle-deg gives " + std::to_string(*options.contact_angle_deg) +
                     ": the capillary scales would differ");
  return given.value_or(fields.contact_angle.value_or(0.0));
}

// The surface tension given for a case, and the F0 it makes with the contact angle and the
// grain, must be those the fields were coarse-grained with: the fields' reduced pressure and the
// fitted kappa_c share that scale. A file that records neither is taken as given.
void check_capillary_scale(const CaseInput& input, const FieldsCells& fields, double contact_angle) {
  const auto differ = [](double a, double b) {
    return std::abs(a - b) > 1e-6 * std::max(std::abs(a), std::abs(b));
  };
  coarse_grain::check_recorded_surface_tension(input.fields.string(), fields.surface_tension,
                                               input.surface_tension, input.surface_tension_given_by);
  std::ostringstream what;
  what << input.fields.string() << ": ";
  if (!fields.capillary_force_scale || input.surface_tension <= 0.0) return;
  const double f0 = capillary_force_scale(input.surface_tension, fields.particle_diameter, contact_angle);
  if (differ(f0, *fields.capillary_force_scale)) {
    what << "coarse-grained with the capillary force scale F0 = " << *fields.capillary_force_scale
         << " N; gamma = " << input.surface_tension << " N/m, contact angle "
         << contact_angle * 180.0 / std::numbers::pi << " deg and d = " << fields.particle_diameter
         << " m give " << f0
         << " N: the capillary scales would differ (--contact-angle-deg, --particle-diameter)";
    throw InputError(what.str());
  }
}

CaseCalibration select_case(const CaseInput& input, const CalibrationOptions& options) {
  FieldsCellsOptions read;
  read.omega = grainbridge::rpm_to_rad_per_s(input.omega_rpm);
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
  criteria.wall_distance =
      options.wall_distance_widths * (fields.width > 0.0 ? fields.width : fields.particle_diameter);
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
  out.contact_angle = capillary_contact_angle(options, fields, input.fields);
  check_capillary_scale(input, fields, out.contact_angle);
  out.stress_scale =
      capillary_stress_scale(input.surface_tension, fields.particle_diameter, out.contact_angle);
  out.layer = measure_layer(
      fields.cells, {options.drum.depth, read.omega, criteria.wall_distance, fields.particle_diameter});
  out.selected = std::move(selection.cells);
  return out;
}

DryFit fit_dry_cases(const std::vector<CaseCalibration>& cases, int max_iterations) {
  Cells pooled;
  for (const auto& c : cases)
    if (c.input.surface_tension == 0.0) pooled.insert(pooled.end(), c.selected.begin(), c.selected.end());
  return fit_mu_i(pooled, max_iterations);
}

void fit_wet_case(CaseCalibration& c, const MuI& law) {
  c.cohesion = fit_cohesion(c.selected, law, c.stress_scale);
  try {
    c.capillary_cohesion = capillary_cohesion(c.selected, law);
  } catch (const RunError& e) {
    c.notes.push_back(e.what());
  }
}

// Mean over the cases with a finite value, with Student's 95 % interval of the mean (NaN half
// width from a single case); absent when no case has one.
std::optional<Estimate> mean_of(const std::vector<CaseCalibration>& cases, double CaseCalibration::*member) {
  std::vector<double> v;
  for (const auto& c : cases)
    if (std::isfinite(c.*member)) v.push_back(c.*member);
  if (v.empty()) return std::nullopt;
  const double n = static_cast<double>(v.size());
  double mean = 0.0, square = 0.0;
  for (double x : v) mean += x / n;
  for (double x : v) square += (x - mean) * (x - mean);
  if (v.size() == 1) return Estimate{mean, std::nan("")};
  const int dof = static_cast<int>(v.size()) - 1;
  return Estimate{mean, student_t_95(dof) * std::sqrt(square / dof / n)};
}

ThetaPoint theta_point(const CaseCalibration& c, const DrumDescription& drum, double theta_deg) {
  grainbridge::DrumState state;
  state.omega_rpm = c.input.omega_rpm;
  state.surface_tension = c.input.surface_tension;
  state.drum_radius = drum.radius;
  state.particle_radius = 0.5 * c.particle_diameter;
  state.density = c.particle_density;
  const auto numbers = grainbridge::dimensionless_numbers(state);
  return {numbers.Bo, numbers.Fr, theta_deg};
}

void fit_cases(CalibrationResult& result, const CalibrationOptions& options, bool has_dry) {
  static const std::string narrow_range_hint =
      ": the cells' inertial numbers span too narrow a range to fix mu_s, mu_2 and I_0 together; calibrate "
      "on dry "
      "cases at two or more rotation rates, or hold mu(I) with --mu-from";
  if (has_dry) {
    result.dry = fit_dry_cases(result.cases, options.max_fit_iterations);
    result.mu_i = result.dry->law;
    if (!result.dry->converged)
      throw RunError("the dry mu(I) fit did not converge in " + std::to_string(result.dry->iterations) +
                     " Levenberg-Marquardt iterations over " + std::to_string(result.dry->cells) + " cells" +
                     narrow_range_hint);
    // mu_s and I_0 are fitted as logarithms, so a law the cells do not constrain runs towards zero
    // or, when the cells see no saturation (one rotation rate), mu_2 and I_0 run off together to
    // a straight mu(I): say so rather than write a rheology file no one can use. A friction of 10
    // (84 deg) or a saturation at I = 10 lies far outside dense granular flow.
    const auto& law = result.dry->law;
    if (law.mu_s < 1e-3 || law.I_0 < 1e-6 || law.mu_2 > 10.0 || law.I_0 > 10.0)
      throw RunError("the dry mu(I) fit ran to a degenerate law (mu_s = " + std::to_string(law.mu_s) +
                     ", mu_2 = " + std::to_string(law.mu_2) + ", I_0 = " + std::to_string(law.I_0) +
                     ") over " + std::to_string(result.dry->cells) + " cells" + narrow_range_hint);
  } else {
    result.mu_i = *options.held_mu_i;
  }
  std::vector<Estimate> kappas;
  std::vector<ThetaPoint> angles;
  for (auto& c : result.cases) {
    if (c.input.surface_tension > 0.0) {
      fit_wet_case(c, result.mu_i);
      kappas.push_back(c.cohesion->kappa_c);
    }
    if (c.input.theta_deg) angles.push_back(theta_point(c, options.drum, *c.input.theta_deg));
  }
  std::vector<Estimate> chis, mu_ws;
  for (const auto& c : result.cases) {
    if (c.layer.chi) chis.push_back(*c.layer.chi);
    if (c.layer.mu_w) mu_ws.push_back(*c.layer.mu_w);
  }
  if (!chis.empty()) result.chi = combine(chis);
  if (!mu_ws.empty()) result.mu_w = combine(mu_ws);
  result.cohesive = !kappas.empty();
  result.kappa_c = combine(kappas);
  result.theta = fit_theta_line(angles, options.unmeasured.theta);
}

// delta fitted with the calibrated layer model, read back through the rheology file's own reader
// so that it is the model `predict` will solve.
// The calibrated parameters read back as the rheology file predict will read. A value outside a
// key's range (a negative mu_w from end-plate forces, a kappa_c that overflowed) is a fit that
// failed on these inputs, not bad syntax in a file the user never wrote.
continuum::RheologyFile calibrated_file(const CalibrationResult& result) {
  try {
    return continuum::parse_rheology_file(rheology_toml(result), "calibrated rheology");
  } catch (const KeyError& e) {
    throw RunError("the calibration gave a rheology outside its ranges: key '" + e.key() + "': expected " +
                   e.expected() + " (do each case's --rpm and --surface-tension belong to its fields file?)");
  } catch (const InputError& e) {  // a check across keys
    throw RunError(std::string("the calibration gave a rheology its reader refuses: ") + e.what());
  }
}

void fit_slope_deficits(CalibrationResult& result) {
  const auto file = calibrated_file(result);
  std::vector<DeficitCase> inputs;
  std::vector<CaseCalibration*> owners;
  for (auto& c : result.cases) {
    if (!c.input.theta_deg || !c.input.h_max) continue;
    DeficitCase d{file.problem, *c.input.h_max};
    d.problem.omega = grainbridge::rpm_to_rad_per_s(c.input.omega_rpm);
    d.problem.surface_tension = c.input.surface_tension;
    d.problem.theta = *c.input.theta_deg * std::numbers::pi / 180.0;
    inputs.push_back(d);
    owners.push_back(&c);
  }
  if (inputs.empty()) return;
  DeficitFit fit;
  try {
    fit = fit_slope_deficit(inputs);
  } catch (const RunError& e) {  // reported, and the file says the deficit is not fitted
    result.cases.front().notes.push_back(e.what());
    return;
  }
  for (std::size_t k = 0; k < owners.size(); ++k) {
    owners[k]->slope_deficit = fit.per_case[k];
    if (!fit.notes[k].empty()) owners[k]->notes.push_back("slope deficit: " + fit.notes[k]);
  }
  result.slope_deficit = fit.constant;
  result.slope_deficit_bond = fit.bond;
  result.slope_deficit_froude = fit.froude;
  result.slope_deficit_cases = fit.cases;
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

ThetaLine fit_theta_line(const std::vector<ThetaPoint>& points, ThetaLine fallback) {
  ThetaLine line = fallback;
  line.fitted = false;
  line.cases = static_cast<int>(points.size());
  std::vector<double> theta, bond, froude;
  for (const auto& p : points) {
    theta.push_back(p.theta_deg);
    bond.push_back(p.bond);
    froude.push_back(p.froude);
  }
  const auto c_e = [&](double lambda) {
    std::vector<double> x;
    for (const auto& p : points) x.push_back(std::sqrt(p.bond) + lambda * p.froude);
    return x;
  };
  const auto paper = coupling::report::fit_line_r2(c_e(grainbridge::paper_lambda), theta);
  if (!paper) return line;
  line.r_squared_paper = paper->r_squared;
  coupling::report::LineWithR2 used = *paper;
  line.lambda = grainbridge::paper_lambda;
  line.lambda_fitted = false;
  const auto free = coupling::report::fit_lambda(theta, bond, froude);
  if (free && free->lambda >= 0.0 && free->lambda <= 100.0) {
    used = free->line;
    line.lambda = free->lambda;
    line.lambda_fitted = true;
  }
  line.slope_deg = used.slope;
  line.intercept_deg = used.intercept;
  line.r_squared = used.r_squared;
  const auto x = c_e(line.lambda);
  double sum = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sum += std::pow(theta[k] - used.intercept - used.slope * x[k], 2);
  line.rms_deg = std::sqrt(sum / static_cast<double>(x.size()));
  line.fitted = true;
  return line;
}

// The wet cases' theta_C: kappa_c is one number only if they share it.
double shared_contact_angle(const std::vector<CaseCalibration>& cases) {
  std::optional<double> angle;
  for (const auto& c : cases) {
    if (c.input.surface_tension == 0.0) continue;
    if (angle && std::abs(*angle - c.contact_angle) > 1e-9)
      throw InputError("calibrate: the wet cases were coarse-grained with different contact angles (" +
                       c.input.fields.string() + "): kappa_c needs one capillary scale");
    angle = c.contact_angle;
  }
  return angle.value_or(0.0);
}

CalibrationResult calibrate(const std::vector<CaseInput>& inputs, const CalibrationOptions& options) {
  if (inputs.empty()) throw InputError("calibrate: no fields files given");
  CalibrationResult result;
  for (const auto& input : inputs) result.cases.push_back(select_case(input, options));
  const bool has_dry =
      std::any_of(inputs.begin(), inputs.end(), [](const CaseInput& c) { return c.surface_tension == 0.0; });
  if (!has_dry && !options.held_mu_i)
    throw InputError(
        "calibrate: no dry case (surface tension 0) to fit mu(I): give --dry FIELDS_DRY.h5 or --mu-from "
        "RHEOLOGY.toml");
  result.particle_diameter = result.cases.front().particle_diameter;
  result.particle_density = result.cases.front().particle_density;
  result.contact_angle = shared_contact_angle(result.cases);
  result.drum = options.drum;
  result.unmeasured = options.unmeasured;
  result.phi_bed = mean_of(result.cases, &CaseCalibration::phi_bed);
  result.phi_layer = mean_of(result.cases, &CaseCalibration::phi_layer);
  try {
    fit_cases(result, options, has_dry);
    fit_slope_deficits(result);
  } catch (const RunError& e) {
    result.failure = e.what();
  }
  return result;
}

}  // namespace grainbridge::calibration
