#include "continuum/drum_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace grainbridge::continuum {

DrumGeometry DrumGeometry::from_fill(double radius, double f) {
  if (!(radius > 0.0)) throw InputError("drum radius: expected a number > 0, got " + std::to_string(radius));
  if (f > 0.5)
    throw InputError(
        "fill fraction " + std::to_string(f) +
        " is above one half: the flat-surface layer model needs f <= 0.5 (docs/continuum.md, Rheology file)");
  if (!(f > 0.0)) throw InputError("fill fraction: expected a number in (0, 0.5], got " + std::to_string(f));
  // (alpha - sin alpha) / (2 pi) increases monotonically on (0, 2 pi): bisection.
  double lo = 0.0, hi = 2.0 * std::numbers::pi;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((mid - std::sin(mid)) / (2.0 * std::numbers::pi) < f ? lo : hi) = mid;
  }
  const double alpha = 0.5 * (lo + hi);
  return {radius, f, alpha, radius * std::cos(0.5 * alpha), radius * std::sin(0.5 * alpha)};
}

double BedKinematics::layer_flux(double s, double h) const {
  const double L = geometry.half_length, a = geometry.centre_offset;
  return phi_bed * omega * (L * L - s * s - 2.0 * a * h - h * h) / (2.0 * phi_layer);
}

double BedKinematics::layer_flux_dh(double, double h) const {
  return -phi_bed * omega * (geometry.centre_offset + h) / phi_layer;
}

double BedKinematics::exchange_rate(double s, double h, double dh_ds) const {
  return phi_bed / phi_layer * omega * (-s - (geometry.centre_offset + h) * dh_ds);
}

double BedKinematics::closing_thickness(double s) const {
  const double a = geometry.centre_offset, L = geometry.half_length;
  const double discriminant = a * a + L * L - s * s;
  return discriminant > 0.0 ? std::max(0.0, -a + std::sqrt(discriminant)) : 0.0;
}

}  // namespace grainbridge::continuum
