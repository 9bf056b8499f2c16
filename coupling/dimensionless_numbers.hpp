#pragma once
// The paper's dimensionless groups (docs/analysis.md, "grainbridge numbers"), in SI with omega in rad/s, plus the
// paper's own Weber convention (omega inserted in rpm), labelled as such.
#include "common/units.hpp"

namespace grainbridge::coupling {

inline constexpr double standard_gravity = 9.81;  // m/s^2, the paper's value
inline constexpr double paper_lambda = 12.0;       // C_E = Bo^(1/2) + 12 Fr

struct DrumState {
  double omega_rpm = 15.0;
  double surface_tension = 0.0;     // N/m
  double drum_radius = 0.09696;     // m (96 r_p)
  double particle_radius = 1.01e-3; // m
  double density = 2460.0;          // kg/m^3
  double contact_angle_deg = 0.0;
  double gravity = standard_gravity;
};

struct DimensionlessNumbers {
  double Fr = 0.0;        // sqrt(omega^2 R / g)
  double Bo = 0.0;        // gamma cos(theta_C) / (rho g r_p^2)
  double We = 0.0;        // rho r_p (omega R)^2 / (gamma cos(theta_C)), SI; infinite when dry
  double We_paper = 0.0;  // the paper's convention: omega in rpm, = We * (60 / 2 pi)^2
  double C_E = 0.0;       // Bo^(1/2) + lambda Fr
};

using grainbridge::rpm_to_rad_per_s;
double weber_paper_convention(double we_si);  // 91.19 x We_SI
DimensionlessNumbers dimensionless_numbers(const DrumState& state, double lambda = paper_lambda);

}  // namespace grainbridge::coupling
