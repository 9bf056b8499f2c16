#pragma once
// The calibration step of the upscaling pipeline (docs/calibration.md): per case (one FIELDS.h5 at a
// known surface tension and rotation rate) select cells, fit the dry mu(I) on the dry cases,
// the form-A cohesion c per wet case with mu(I) held, the capillary-stress estimate of c, and
// phi_layer, phi_bed; plus the theta-versus-C_E line when the cases' angles are known.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coupling/calibration/cell_selection.hpp"
#include "coupling/calibration/cohesion_fit.hpp"
#include "coupling/calibration/fields_cells.hpp"
#include "coupling/calibration/layer_measures.hpp"
#include "coupling/calibration/mu_i_fit.hpp"

namespace grainbridge::calibration {

struct CaseInput {
  std::filesystem::path fields;
  double surface_tension = 0.0;  // N/m
  double omega_rpm = 15.0;
  std::optional<double> theta_deg;  // surface slope measured on this case (the layer model's theta)
  std::optional<double> h_max;      // the DEM's flow depth h_max (m), for the slope deficit
  std::string surface_tension_given_by = "--surface-tension";  // the option it came from, for messages
};

struct DrumDescription {  // the [drum] table of the rheology file
  double radius = 0.096;
  double depth = 0.030;
  double fill_fraction = 0.30;
  double lifter_diameter = 2.0e-3;
};

// theta = intercept + slope C_E with C_E = Bo^(1/2) + lambda Fr: lambda fitted when the cases can
// separate Bo and Fr (four or more, both varying), else the paper's 12.
struct ThetaLine {
  double intercept_deg = 20.0;
  double slope_deg = 3.0;
  double lambda = 12.0;
  bool lambda_fitted = false;
  double r_squared = 0.0;        // of the line used
  double r_squared_paper = 0.0;  // of the line with lambda = 12
  double rms_deg = 0.0;          // residual RMS of the line used
  bool fitted = false;
  int cases = 0;
};

struct ThetaPoint {
  double bond = 0.0, froude = 0.0, theta_deg = 0.0;
};

// Fallbacks for what a calibration could not measure (chi, mu_w, the theta line), from --mu-from's
// file or defaults; the rheology file says which values are fallbacks.
struct Unmeasured {
  double chi = 1.25;
  double mu_w = 0.3;
  ThetaLine theta;  // used when fewer than two cases give an angle
  std::string source = "defaults";
};

struct CalibrationOptions {
  SelectionCriteria selection;  // omega, d and phi_bed are set per case
  analysis::ShearFrame shear_frame = analysis::ShearFrame::invariant;  // of eps_s
  double wall_distance_widths = 3.0;        // cells kept > this many CG widths from the mantle
  std::optional<double> contact_angle_deg;  // of F0; default: the fields files' own, else 0
  double particle_diameter = 0.0;           // 0: from the fields file
  double particle_density = 0.0;            // 0: from the fields file
  DrumDescription drum;
  std::optional<MuI> held_mu_i;  // mu(I) from a rheology file when no case is dry
  Unmeasured unmeasured;
  int max_fit_iterations = 500;  // Levenberg-Marquardt iterations of the dry mu(I) fit
};

struct CaseCalibration {
  CaseInput input;
  SelectionReport selection;
  std::vector<std::string> notes;
  double particle_diameter = 0.0, particle_density = 0.0;
  double phi_bed = 0.0, phi_layer = 0.0;
  double stress_scale = 0.0;            // sigma* (Pa), 0 when dry
  double contact_angle = 0.0;           // rad, theta_C of sigma*
  std::optional<CohesionFit> cohesion;  // wet cases
  std::optional<Estimate> capillary_cohesion;
  LayerMeasures layer;                  // chi and mu_w of this case
  std::optional<double> slope_deficit;  // delta matching this case's h_max (needs theta_deg and h_max)
  Cells selected;
};

struct CalibrationResult {
  std::vector<CaseCalibration> cases;
  std::optional<DryFit> dry;                   // absent when mu(I) was held from a file
  MuI mu_i;                                    // fitted or held
  Estimate kappa_c;                            // inverse-variance mean over the wet cases (0 when all dry)
  std::optional<Estimate> phi_layer, phi_bed;  // mean over the cases that measured them (interval: 2+ cases)
  ThetaLine theta;
  std::optional<Estimate> chi, mu_w;  // pooled over the cases that measured them
  // delta = delta_0 + delta_1 Bo^(1/2) fitted to the cases' h_max (cases with theta and h_max)
  std::optional<Estimate> slope_deficit, slope_deficit_bond, slope_deficit_froude;
  int slope_deficit_cases = 0;
  Unmeasured unmeasured;
  double contact_angle = 0.0;  // rad, shared by the wet cases: predictions must use the same sigma*
  double particle_diameter = 0.0, particle_density = 0.0;
  DrumDescription drum;
  bool cohesive = false;
  std::string failure;  // why a fit could not run (too few cells...); the selection is still reported
  bool ok() const { return failure.empty(); }
};

// InputError for unreadable fields or a missing dry case; a fit that cannot run leaves
// `failure` set instead, so the selection counts can still be written.
CalibrationResult calibrate(const std::vector<CaseInput>& cases, const CalibrationOptions& options);

// The theta line by least squares over the cases with a known angle (two or more distinct C_E);
// otherwise `fallback`, marked as not fitted.
ThetaLine fit_theta_line(const std::vector<ThetaPoint>& points, ThetaLine fallback = {});

// Inverse-variance weighted mean (plain mean when some interval is zero).
Estimate combine(const std::vector<Estimate>& estimates);

}  // namespace grainbridge::calibration
