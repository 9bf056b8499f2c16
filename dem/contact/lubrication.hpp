#pragma once
// Viscous (lubrication) force of a liquid bridge, as LIGGGHTS easo/capillary/viscous computes it
// (docs/wet-physics.md, "Lubrication"). Acts only while a bridge is present.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/contact/capillary_bridge.hpp"

namespace grainbridge::dem {

// s_eff = max(gap, s_min) with s_min = min_separation_ratio R*; an overlap (gap < 0) gives s_min.
inline double lubrication_gap(double r_eff, double gap, const LiquidProperties& liquid) {
  return std::max(gap, liquid.min_separation_ratio * r_eff);
}

// Scalar along n, positive = repulsive: -6 pi mu R*^2 v_n / s_eff (v_n < 0 while approaching).
inline double lubrication_normal(double r_eff, double gap, double v_n, const LiquidProperties& liquid) {
  const double s_eff = lubrication_gap(r_eff, gap, liquid);
  return -6.0 * std::numbers::pi * liquid.viscosity * r_eff * r_eff * v_n / s_eff;
}

// Damping coefficient of the tangential force (N s/m): 6 pi mu R* [(8/15) ln(R*/s_eff) + 0.9588].
inline double lubrication_tangential_coefficient(double r_eff, double gap, const LiquidProperties& liquid) {
  const double s_eff = lubrication_gap(r_eff, gap, liquid);
  return 6.0 * std::numbers::pi * liquid.viscosity * r_eff * (8.0 / 15.0 * std::log(r_eff / s_eff) + 0.9588);
}

// Force on i from the relative tangential velocity of the contact points v_tc (section 1).
inline Vec3 lubrication_tangential(double r_eff, double gap, const Vec3& v_tc,
                                   const LiquidProperties& liquid) {
  return -lubrication_tangential_coefficient(r_eff, gap, liquid) * v_tc;
}

// Largest step at which the explicit (velocity Verlet) integration of the lubrication force stays
// stable for a pair of reduced mass m_eff: a damper c kicks the relative velocity by the factor
// (1 - c dt / m) per step, so dt <= 2 m / c, with c at its cap s_min. Tangentially the contact
// points of two solid spheres respond with mass m_eff / 3.5 (translation plus both rotations).
// The Rayleigh-time step ignores this; for viscous liquids on soft grains it is the tighter bound.
inline double lubrication_critical_time_step(double r_eff, double m_eff, const LiquidProperties& liquid) {
  const double s_min = liquid.min_separation_ratio * r_eff;
  const double normal = 6.0 * std::numbers::pi * liquid.viscosity * r_eff * r_eff / s_min;
  const double tangential = 3.5 * lubrication_tangential_coefficient(r_eff, s_min, liquid);
  return 2.0 * m_eff / std::max(normal, tangential);
}

}  // namespace grainbridge::dem
