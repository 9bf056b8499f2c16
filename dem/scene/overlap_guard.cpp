#include "dem/scene/overlap_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/scales.hpp"
#include "dem/contact/hertz_mindlin.hpp"
#include "dem/contact/material.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::dem {

namespace {

// The fastest approach the scene can make without going unstable.
double impact_speed(const Scene& s) {
  const double g = s.gravity.norm();
  double height = 0.0, wall_speed = 0.0, given = 0.0;
  if (s.drum) {
    height = 2.0 * s.drum->walls.radius;
    wall_speed = std::abs(s.drum_omega()) * s.drum->walls.radius;
  } else if (!s.particles.empty() && g > 0.0) {
    const Vec3 down = s.gravity / g;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : s.particles)
      lo = std::min(lo, p.position.dot(down)), hi = std::max(hi, p.position.dot(down));
    height = hi - lo;
  }
  for (const auto& p : s.particles) given = std::max(given, 2.0 * p.velocity.norm());
  return std::max(std::sqrt(2.0 * g * height) + wall_speed, given);
}

// Largest overlap of an undamped impact at speed v: Hertz, or v sqrt(m*/k_n) for Hooke.
double impact_overlap(const Scene& s, const Material& other, double r_eff, double m_eff, double v) {
  if (s.contact.normal == NormalModel::hooke)
    return v * std::sqrt(m_eff / hooke_stiffness(r_eff, m_eff, s.contact_parameters_with(other)));
  return hertz_impact(r_eff, m_eff, effective_youngs_modulus(s.material, other), v).max_overlap;
}

// Overlap under a static pull F between two grains of radius r.
double static_overlap(const Scene& s, double r, double m, double pull) {
  if (s.contact.normal == NormalModel::hooke)
    return pull / hooke_stiffness(0.5 * r, 0.5 * m, s.contact_parameters_with(s.material));
  const double y_pair = effective_youngs_modulus(s.material, s.material);
  return std::pow(3.0 * pull / (4.0 * y_pair * std::sqrt(0.5 * r)),
                  2.0 / 3.0);  // Hertz: F = 4/3 Y* sqrt(R*) delta^(3/2)
}

}  // namespace

OverlapEstimate expected_overlap(const Scene& s) {
  OverlapEstimate e;
  const double r = s.min_radius();
  const double mass = s.material.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  e.impact_speed = impact_speed(s);
  if (e.impact_speed > 0.0) {
    const double pair = impact_overlap(s, s.material, 0.5 * r, 0.5 * mass, e.impact_speed);
    const double wall = impact_overlap(s, s.wall_material(), r, mass, e.impact_speed);
    e.impact_ratio = std::max(pair, wall) / r;
  }
  if (s.liquid && s.liquid->properties.surface_tension > 0.0) {
    const double pull = capillary_force_scale(s.liquid->properties.surface_tension, 2.0 * r,
                                              s.liquid->properties.contact_angle);
    e.bridge_ratio = static_overlap(s, r, mass, pull) / r;
  }
  e.limit = std::clamp(OverlapEstimate::factor * (e.impact_ratio + e.bridge_ratio), OverlapEstimate::floor,
                       OverlapEstimate::cap);
  return e;
}

namespace {

// "Hertz impact at 0.9173 m/s: 1.184 + one bridge's pull: 0", the parts of the estimate.
std::string estimate_parts(const Scene& s, const OverlapEstimate& e) {
  std::ostringstream out;
  out.precision(4);
  out << (s.contact.normal == NormalModel::hooke ? "Hooke" : "Hertz") << " impact at " << e.impact_speed
      << " m/s: " << e.impact_ratio << " + one bridge's pull: " << e.bridge_ratio;
  return out.str();
}

}  // namespace

std::optional<std::string> capped_overlap_guard(const Scene& s) {
  if (s.max_overlap_ratio_given) return std::nullopt;
  const auto e = expected_overlap(s);
  if (!e.capped() || s.max_overlap_ratio != e.limit) return std::nullopt;
  std::ostringstream out;
  out.precision(4);
  out << "the grains are too soft for the small-strain contact law "
      << (e.bridge_ratio == 0.0   ? "at this impact speed"
          : e.impact_ratio == 0.0 ? "under this bridge pull"
                                  : "at this impact speed and bridge pull")
      << ": expected overlap " << e.expected() << " r (" << estimate_parts(s, e)
      << "), so the derived [guard] max_overlap_ratio, " << OverlapEstimate::factor
      << " x that, is held at its cap " << OverlapEstimate::cap
      << " and can stop the run on physics, not instability; set [guard] "
      << "max_overlap_ratio (at most 1) to run anyway, or stiffen the grains (youngs_modulus)";
  return out.str();
}

std::string describe_overlap_guard(const Scene& s, bool derived) {
  std::ostringstream out;
  out.precision(4);
  if (!derived) {
    out << "max_overlap_ratio = " << s.max_overlap_ratio << "  # given in [guard]";
    return out.str();
  }
  const auto e = expected_overlap(s);
  out << "max_overlap_ratio = " << e.limit << "  # derived: " << OverlapEstimate::factor << " x ("
      << estimate_parts(s, e) << "), within [" << OverlapEstimate::floor << ", " << OverlapEstimate::cap
      << "]";
  if (e.capped()) out << ": held at the cap (see the warning)";
  return out.str();
}

}  // namespace grainbridge::dem
