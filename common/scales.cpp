#include "common/scales.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace grainbridge {

double weber_paper_convention(double we_si) {
  const double rpm_per_rad_s = 60.0 / (2.0 * std::numbers::pi);
  return we_si * rpm_per_rad_s * rpm_per_rad_s;
}

DimensionlessNumbers dimensionless_numbers(const DrumState& s, double lambda) {
  const double omega = rpm_to_rad_per_s(s.omega_rpm);
  const double wetting = s.surface_tension * std::cos(s.contact_angle_deg * std::numbers::pi / 180.0);
  DimensionlessNumbers n;
  n.Fr = std::sqrt(omega * omega * s.drum_radius / s.gravity);
  n.Bo = wetting / (s.density * s.gravity * s.particle_radius * s.particle_radius);
  const double wall_speed = omega * s.drum_radius;
  n.We = wetting > 0.0 ? s.density * s.particle_radius * wall_speed * wall_speed / wetting
                       : std::numeric_limits<double>::infinity();
  n.We_paper = weber_paper_convention(n.We);
  n.C_E = std::sqrt(n.Bo) + lambda * n.Fr;
  return n;
}

}  // namespace grainbridge
