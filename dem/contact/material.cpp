#include "dem/contact/material.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainbridge::dem {

double effective_youngs_modulus(const Material& a, const Material& b) {
  auto compliance = [](const Material& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (compliance(a) + compliance(b));
}

double effective_shear_modulus(const Material& a, const Material& b) {
  auto compliance = [](const Material& m) {
    return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (compliance(a) + compliance(b));
}

double damping_beta(double restitution) {
  const double ln_e = std::log(restitution);
  return ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
}

ContactParameters contact_parameters(const Material& a, const Material& b) {
  ContactParameters p;
  p.y_eff = effective_youngs_modulus(a, b);
  p.g_eff = effective_shear_modulus(a, b);
  p.beta = damping_beta(std::min(a.restitution, b.restitution));
  p.hertz_damping_n = -2.0 * sqrt_5_6 * p.beta * std::sqrt(2.0 * p.y_eff);
  p.hertz_damping_t = -2.0 * sqrt_5_6 * p.beta * std::sqrt(8.0 * p.g_eff);
  p.sliding_friction = std::min(a.sliding_friction, b.sliding_friction);
  p.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
  p.rolling_damping = std::min(a.rolling_damping, b.rolling_damping);
  return p;
}

double rayleigh_time(double radius, const Material& m) {
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(m.density / shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

HertzImpact hertz_impact(double r_eff, double m_eff, double y_eff, double approach_speed) {
  HertzImpact h;
  h.max_overlap =
      std::pow(15.0 * m_eff * approach_speed * approach_speed / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
  h.max_force = 4.0 / 3.0 * y_eff * std::sqrt(r_eff) * std::pow(h.max_overlap, 1.5);
  h.duration = 2.9432 * h.max_overlap / approach_speed;
  return h;
}

}  // namespace grainbridge::dem
