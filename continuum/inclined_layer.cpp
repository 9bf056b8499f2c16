#include "continuum/inclined_layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

// 16-point Gauss-Legendre rule on [-1, 1] (positive half; the rule is symmetric).
constexpr std::array<double, 8> gl16_nodes = {0.0950125098376375, 0.2816035507792589, 0.4580167776572274,
                                              0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                              0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> gl16_weights = {0.1894506104550686, 0.1826034150449236, 0.1691565193950026,
                                                0.1495959888165768, 0.1246289712555340, 0.0951585116824926,
                                                0.0622535239386477, 0.0271524594117540};
// 8-point Gauss-Legendre rule on [-1, 1] (positive half).
constexpr std::array<double, 4> gl8_nodes = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                             0.9602898564975363};
constexpr std::array<double, 4> gl8_weights = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                               0.1012285362903763};

// A node of the rule over the sheared part in y (zeta = a + (h - a) y^2, y in [0, 1], y = 1 at
// the base): y, its distance from the base c = 1 - y (exact where c is small) and its weight.
struct ShearedNode {
  double y, c, weight;
};

// Near the limit ratio a cohesive layer's shear rate peaks at the base alone, over a distance that
// shrinks with the gap to the limit (its flux diverges only as the logarithm of that gap). The upper
// half y in [0, 1/2] takes the 16-point rule; the lower half is graded towards the base, c = e^-s / 2
// for s in [0, 36] (c down to 1e-16, the precision of a depth), in 12 panels of 8 points: a peak of
// any width above that is resolved, as the 16 points alone resolve it only down to c ~ 5e-3.
std::vector<ShearedNode> make_sheared_nodes() {
  std::vector<ShearedNode> nodes;
  for (std::size_t k = 0; k < gl16_nodes.size(); ++k)
    for (const double x : {-gl16_nodes[k], gl16_nodes[k]}) {
      const double y = 0.25 * (1.0 + x);
      nodes.push_back({y, 1.0 - y, 0.25 * gl16_weights[k]});
    }
  constexpr int panels = 12;
  constexpr double panel_width = 3.0;
  for (int m = 0; m < panels; ++m)
    for (std::size_t k = 0; k < gl8_nodes.size(); ++k)
      for (const double x : {-gl8_nodes[k], gl8_nodes[k]}) {
        const double s = panel_width * (m + 0.5 * (1.0 + x));
        const double c = 0.5 * std::exp(-s);
        nodes.push_back({1.0 - c, c, 0.5 * panel_width * gl8_weights[k] * c});  // dy = c ds
      }
  return nodes;
}

const std::vector<ShearedNode>& sheared_nodes() {
  static const std::vector<ShearedNode> nodes = make_sheared_nodes();
  return nodes;
}

// zeta at a node over [a, h]: from the surface side in the upper half, from the base in the lower,
// so that a depth a few 1e-16 above the base stays apart from it.
double node_depth(const ShearedNode& n, double a, double h) {
  const double span = h - a;
  return n.y <= 0.5 ? a + span * n.y * n.y : h - span * n.c * (2.0 - n.c);
}

}  // namespace

InclinedLayer::InclinedLayer(const Rheology& rheology, double solid_fraction, double particle_density,
                             double normal_gravity)
    : rheology_(rheology), pressure_gradient_(solid_fraction * particle_density * normal_gravity) {
  if (!(pressure_gradient_ > 0.0))
    throw InputError("inclined layer: expected phi, rho_p and g cos(theta) > 0");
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
  double sum = 0.0;
  for (const ShearedNode& n : sheared_nodes())
    sum += n.weight * 2.0 * span * n.y * integrand(node_depth(n, a, h));
  return sum;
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

InclinedLayer::FluxAndSlope InclinedLayer::flux_and_slope(double h, double t) const {
  const double a = std::min(plug_depth(t), h);
  if (!(a < h)) return {0.0, 0.0};
  const double span = h - a;
  double q = 0.0, dq = 0.0;
  for (const ShearedNode& n : sheared_nodes()) {
    const double z = node_depth(n, a, h), p = pressure(z), w = n.weight * 2.0 * span * n.y * z;
    const auto [rate, rate_dtau] = rheology_.shear_rate_and_dtau(p, t * p);
    q += w * rate;
    dq += w * rate_dtau * p;
  }
  return {q, dq};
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
// limit ratio; the bracket ends at the resolved limit, where Q is finite.
double InclinedLayer::friction_for_flux(double q, double h) const {
  double lo = stop_ratio(h);
  double hi = resolved_limit_ratio(h);
  if (q <= 0.0) return lo;
  // First guess: the base carries the Bagnold shear rate (5/2) q / h^2, exact for a dry layer.
  double t = rheology_.stress_ratio_for_shear_rate(pressure(h), 2.5 * q / (h * h));
  if (!(t > lo && t < hi)) t = lo + 0.5 * (hi - lo);
  const double limit = hi;
  bool limit_probed = false;
  for (int k = 0; k < 200; ++k) {
    const auto [flux_t, slope] = flux_and_slope(h, t);
    const double f = flux_t - q;
    if (f > 0.0)
      hi = t;
    else
      lo = t;
    const bool newton = std::isfinite(f) && std::isfinite(slope) && slope > 0.0;
    double next = newton ? t - f / slope : 0.5 * (lo + hi);
    // Newton converges quadratically: a step below 1e-13 t leaves t within round-off of the root.
    // Test it before the bracket safeguard, which would otherwise answer the round-off noise of
    // the quadrature (about 1e-15 relative) with bisection steps from the far end of the bracket.
    if (newton && std::abs(next - t) <= 1e-13 * std::abs(t)) return std::clamp(next, lo, hi);
    // A Newton step past the resolved limit while Q is still short of q: when Q there is below q
    // (a cohesive layer whose root lies closer to the limit than 1e-13) the bisection would only
    // creep up to it; answer it at once.
    if (!(next < hi) && hi == limit && !limit_probed) {
      limit_probed = true;
      const double q_limit = flux_and_slope(h, limit).flux;
      if (std::isfinite(q_limit) && q_limit <= q) return limit;
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - t) <= 4e-16 * std::abs(t) || hi - lo <= 4e-16 * std::abs(hi);
    t = next;
    if (done) break;
  }
  return t;
}

}  // namespace grainbridge::continuum
