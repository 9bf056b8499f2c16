#pragma once
// The capillary scales the whole chain shares: the coarse-grained reduced pressure, the calibrated
// kappa_c and the continuum's cohesion all divide by these (docs/calibration.md, "Fits").
// F0 = pi gamma d cos(theta_C) = 2 pi gamma r_p cos(theta_C), the capillary force of a bridge
// between two equal grains at contact in the small-volume limit; sigma* = F0 / d^2.
// SI units; the contact angle in radians.
#include <cmath>
#include <numbers>

namespace grainbridge {

inline double capillary_force_scale(double surface_tension, double diameter, double contact_angle = 0.0) {
  return std::numbers::pi * surface_tension * diameter * std::cos(contact_angle);
}

inline double capillary_stress_scale(double surface_tension, double diameter, double contact_angle = 0.0) {
  return capillary_force_scale(surface_tension, diameter, contact_angle) / (diameter * diameter);
}

}  // namespace grainbridge
