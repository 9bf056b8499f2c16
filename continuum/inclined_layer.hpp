#pragma once
// Steady uniform layer of depth h on a slope (docs/continuum.md, "What is solved"): depth zeta below
// the free surface, P = phi rho_p g_n zeta, tau = t P with t = tau/P the imposed stress ratio
// (tan theta on a uniform incline), no slip at the base. Q(h, t) is the flux of that solution and
// T(q, h) its inverse in t, the friction closure T1 of the drum model.
#include "continuum/rheology.hpp"

namespace grainbridge::continuum {

class InclinedLayer {
 public:
  // normal_gravity = g cos(theta): it sets the pressure scale, t sets the driving.
  InclinedLayer(const Rheology& rheology, double solid_fraction, double particle_density,
                double normal_gravity);

  double pressure(double depth) const { return pressure_gradient_ * depth; }
  // Depth of the unsheared surface plug, 0 without cohesion, +inf if the layer never yields.
  double plug_depth(double stress_ratio) const;
  double shear_rate(double depth, double stress_ratio) const;
  // Velocity at depth zeta of a layer of depth h: integral of the shear rate from zeta to h.
  double velocity(double depth, double h, double stress_ratio) const;
  double surface_velocity(double h, double stress_ratio) const { return velocity(0.0, h, stress_ratio); }
  // q = integral of u over the depth = integral of zeta * shear rate (by parts), 0 for h <= zeta_p.
  double flux(double h, double stress_ratio) const;
  double flux_dt(double h, double stress_ratio) const;
  struct FluxAndSlope {
    double flux, flux_dt;
  };
  FluxAndSlope flux_and_slope(double h, double stress_ratio) const;  // both in one quadrature
  // chi = integral u^2 / (h u_mean^2).
  double shape_factor(double h, double stress_ratio) const;

  // Range of stress ratios that carry a flux in (0, inf) for depth h.
  double stop_ratio(double h) const { return rheology_.yield_ratio(pressure(h)); }
  double limit_ratio(double h) const { return rheology_.limit_ratio(pressure(h)); }
  // The largest ratio T(q, h) answers: the limit less 1e-13 of it. At the limit itself a cohesive
  // layer's shear rate is infinite at the base (and its flux and surface velocity with it); 1e-13
  // stays clear of the round-off in the local friction there, 1e-16.
  double resolved_limit_ratio(double h) const { return limit_ratio(h) * (1.0 - 1e-13); }
  // T(q, h): the stress ratio t with Q(h, t) = q; stop_ratio(h) for q <= 0, resolved_limit_ratio(h)
  // where even that carries less than q.
  double friction_for_flux(double q, double h) const;

  const Rheology& rheology() const { return rheology_; }

 private:
  template <class F>
  double integrate_sheared(double from, double h, double stress_ratio, F integrand) const;

  const Rheology& rheology_;
  double pressure_gradient_;  // phi rho_p g_n, Pa/m
};

}  // namespace grainbridge::continuum
