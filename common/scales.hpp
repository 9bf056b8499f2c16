#pragma once
// The scales the whole chain shares, in one place: the capillary force and stress scales, rpm to
// rad/s, and the paper's dimensionless groups (docs/analysis.md, "grainbridge numbers"). The DEM,
// coarse-graining, the analysis, calibration and the continuum all take them from here.
//
// F0 = pi gamma d cos(theta_C) = 2 pi gamma r_p cos(theta_C), the capillary force of a bridge
// between two equal grains at contact in the small-volume limit; sigma* = F0 / d^2. The
// coarse-grained reduced pressure, the calibrated kappa_c and the continuum's cohesion all divide
// by these (docs/calibration.md, "Fits"). SI units; angles in radians unless a name says deg.
#include <cmath>
#include <numbers>

#include "common/toml_input.hpp"

namespace grainbridge {

// Every contact angle a user gives, in degrees: a scene's [liquid] and [coarse_grain] keys and every
// command's --contact-angle-deg. 90 degrees is left out: cos(pi / 2) is 6e-17, not 0, and what
// divides by it (We, kappa_c) comes out near 1e16.
inline constexpr Bounds contact_angle_deg_bounds{0.0, 90.0, false, true};

inline double capillary_force_scale(double surface_tension, double diameter, double contact_angle = 0.0) {
  return std::numbers::pi * surface_tension * diameter * std::cos(contact_angle);
}

inline double capillary_stress_scale(double surface_tension, double diameter, double contact_angle = 0.0) {
  return capillary_force_scale(surface_tension, diameter, contact_angle) / (diameter * diameter);
}

inline constexpr double rpm_to_rad_per_s(double omega_rpm) {
  return omega_rpm * 2.0 * std::numbers::pi / 60.0;
}

inline constexpr double standard_gravity = 9.81;  // m/s^2, the paper's value
inline constexpr double paper_lambda = 12.0;      // C_E = Bo^(1/2) + 12 Fr

struct DrumState {
  double omega_rpm = 15.0;
  double surface_tension = 0.0;      // N/m
  double drum_radius = 0.09696;      // m (96 r_p)
  double particle_radius = 1.01e-3;  // m
  double density = 2460.0;           // kg/m^3
  double contact_angle_deg = 0.0;
  double gravity = standard_gravity;
};

// In SI with omega in rad/s, plus the paper's own Weber convention (omega inserted in rpm),
// labelled as such.
struct DimensionlessNumbers {
  double Fr = 0.0;        // sqrt(omega^2 R / g)
  double Bo = 0.0;        // gamma cos(theta_C) / (rho g r_p^2)
  double We = 0.0;        // rho r_p (omega R)^2 / (gamma cos(theta_C)), SI; infinite when dry
  double We_paper = 0.0;  // the paper's convention: omega in rpm, = We * (60 / 2 pi)^2
  double C_E = 0.0;       // Bo^(1/2) + lambda Fr
};

double weber_paper_convention(double we_si);  // 91.19 x We_SI
DimensionlessNumbers dimensionless_numbers(const DrumState& state, double lambda = paper_lambda);

}  // namespace grainbridge
