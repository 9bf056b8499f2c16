#include "continuum/inclined_layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

// 24-point Gauss-Legendre rule on [-1, 1] (positive half; the rule is symmetric).
constexpr std::array<double, 12> gl_nodes = {
    0.0640568928626056, 0.1911188674736163, 0.3150426796961634, 0.4337935076260451,
    0.5454214713888396, 0.6480936519369755, 0.7401241915785544, 0.8200019859739029,
    0.8864155270044010, 0.9382745520027328, 0.9747285559713095, 0.9951872199970213};
constexpr std::array<double, 12> gl_weights = {
    0.1279381953467522, 0.1258374563468283, 0.1216704729278034, 0.1155056680537256,
    0.1074442701159656, 0.0976186521041141, 0.0861901615319533, 0.0733464814110804,
    0.0592985849154367, 0.0442774388174196, 0.0285313886289337, 0.0123412297999871};

template <class F>
double gauss_legendre_unit(F f) {  // integral of f(y) over y in [0, 1]
  double sum = 0.0;
  for (std::size_t k = 0; k < gl_nodes.size(); ++k)
    sum += gl_weights[k] * (f(0.5 * (1.0 - gl_nodes[k])) + f(0.5 * (1.0 + gl_nodes[k])));
  return 0.5 * sum;
}

}  // namespace

InclinedLayer::InclinedLayer(const Rheology& rheology, double solid_fraction, double particle_density,
                             double normal_gravity)
    : rheology_(rheology), pressure_gradient_(solid_fraction * particle_density * normal_gravity) {
  if (!(pressure_gradient_ > 0.0)) throw InputError("inclined layer: expected phi, rho_p and g cos(theta) > 0");
}

double InclinedLayer::plug_depth(double t) const { return rheology_.yield_pressure(t) / pressure_gradient_; }

double InclinedLayer::shear_rate(double depth, double t) const {
  const double p = pressure(depth);
  return p > 0.0 ? rheology_.shear_rate(p, t * p) : 0.0;
}

// Integral over the sheared part of [from, h]. The substitution zeta = a + (h - a) y^2 removes the
// square-root behaviour of the Bagnold shear rate at a plug-free surface (section 3.2).
template <class F>
double InclinedLayer::integrate_sheared(double from, double h, double t, F integrand) const {
  const double a = std::max(from, std::min(plug_depth(t), h));
  if (a >= h) return 0.0;
  const double span = h - a;
  return gauss_legendre_unit([&](double y) {
    const double depth = a + span * y * y;
    return integrand(depth) * 2.0 * span * y;
  });
}

double InclinedLayer::velocity(double depth, double h, double t) const {
  return integrate_sheared(depth, h, t, [&](double z) { return shear_rate(z, t); });
}

double InclinedLayer::flux(double h, double t) const {
  return integrate_sheared(0.0, h, t, [&](double z) { return z * shear_rate(z, t); });
}

// dQ/dt: the plug boundary adds nothing because the shear rate vanishes there.
double InclinedLayer::flux_dt(double h, double t) const {
  return integrate_sheared(0.0, h, t, [&](double z) {
    const double p = pressure(z);
    return z * rheology_.shear_rate_dtau(p, t * p) * p;
  });
}

double InclinedLayer::shape_factor(double h, double t) const {
  const double u_mean = flux(h, t) / h;
  const double plug = std::min(plug_depth(t), h);
  const double u_plug = velocity(plug, h, t);
  const double sheared = integrate_sheared(0.0, h, t, [&](double z) {
    const double u = velocity(z, h, t);
    return u * u;
  });
  return (plug * u_plug * u_plug + sheared) / (h * u_mean * u_mean);
}

// Safeguarded Newton on Q(h, t) - q: Q rises monotonically from 0 at the stop ratio to +inf at the
// limit ratio, so the bracket never empties.
double InclinedLayer::friction_for_flux(double q, double h) const {
  double lo = stop_ratio(h);
  double hi = limit_ratio(h);
  if (q <= 0.0) return lo;
  double t = lo + 0.5 * (hi - lo);
  for (int k = 0; k < 200; ++k) {
    const double f = flux(h, t) - q;
    if (f > 0.0) hi = t; else lo = t;
    const double slope = flux_dt(h, t);
    double next = (std::isfinite(f) && std::isfinite(slope) && slope > 0.0) ? t - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - t) <= 4e-16 * std::abs(t) || hi - lo <= 4e-16 * std::abs(hi);
    t = next;
    if (done) break;
  }
  return t;
}

}  // namespace grainbridge::continuum
