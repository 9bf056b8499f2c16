#include "dem/contact/capillary_bridge.hpp"

#include <numbers>

namespace grainbridge::dem {
namespace {

double liquid_volume(double r, const LiquidProperties& liquid) {
  return liquid.volume_fraction * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Soulie et al. (2006) coefficients for bridge volume v_bridge, larger radius r_2 and
// geometric-mean radius r_mean = sqrt(r_i r_j); rupture after Lian et al. (1993).
CapillaryBridge soulie_bridge(double v_bridge, double r_2, double r_mean, const LiquidProperties& liquid) {
  const double theta = liquid.contact_angle;
  const double log_v = std::log(v_bridge / (r_2 * r_2 * r_2));
  const double a = -1.1 * std::exp(-0.53 * log_v);
  const double b = (-0.148 * log_v - 0.96) * theta * theta - 0.0082 * log_v + 0.48;
  CapillaryBridge bridge;
  bridge.prefactor = std::numbers::pi * liquid.surface_tension * r_mean;
  bridge.gap_scale = a / r_2;
  bridge.exp_b = std::exp(b);
  bridge.c = 0.0018 * log_v + 0.078;
  bridge.rupture_distance = (1.0 + theta / 2.0) * std::cbrt(v_bridge);
  return bridge;
}

// Willett et al. (2000), eq. 16 in the form MercuryDPM uses, for bridge volume v_bridge and the
// harmonic radius 2 r_i r_j / (r_i + r_j); rupture after Lian et al. (1993), as for Soulie.
CapillaryBridge willett_bridge(double v_bridge, double r_harmonic, const LiquidProperties& liquid) {
  CapillaryBridge bridge;
  bridge.prefactor =
      2.0 * std::numbers::pi * r_harmonic * liquid.surface_tension * std::cos(liquid.contact_angle);
  bridge.gap_scale = std::sqrt(r_harmonic / v_bridge);
  bridge.rupture_distance = (1.0 + liquid.contact_angle / 2.0) * std::cbrt(v_bridge);
  return bridge;
}

CapillaryBridge law_bridge(double v_bridge, double r_soulie_2, double r_soulie_mean, double r_willett,
                           const LiquidProperties& liquid) {
  if (liquid.law == CohesionModel::willett) return willett_bridge(v_bridge, r_willett, liquid);
  return soulie_bridge(v_bridge, r_soulie_2, r_soulie_mean, liquid);
}

// The integral of 1 / (1 + 1.05 S + 2.5 S^2) dS: the quadratic has no real root (1.05^2 < 10).
double willett_primitive(double scaled) {
  const double q = std::sqrt(4.0 * 2.5 - 1.05 * 1.05);
  return 2.0 / q * std::atan((2.0 * 2.5 * scaled + 1.05) / q);
}

}  // namespace

double capillary_energy(const CapillaryBridge& b, CohesionModel law, double gap) {
  const double s = std::max(gap, 0.0);
  const double d = b.rupture_distance;
  const double k = b.gap_scale;
  const double pulled_apart =
      law == CohesionModel::willett
          ? b.prefactor / k * (willett_primitive(k * d) - willett_primitive(k * s))
          : b.prefactor * (b.c * (d - s) + b.exp_b * (std::exp(k * d) - std::exp(k * s)) / k);
  return pulled_apart + capillary_force(b, law, 0.0) * std::max(-gap, 0.0);
}

double bridge_volume(double r_i, double r_j, const LiquidProperties& liquid) {
  const double v_i = liquid_volume(r_i, liquid), v_j = liquid_volume(r_j, liquid);
  if (liquid.bridge_volume == BridgeVolume::share) return liquid.bridge_share * (v_i + v_j);
  const auto cap_share = [&](double partner) {
    const double s = partner / (r_i + r_j);
    return 0.5 * (1.0 - std::sqrt(1.0 - s * s));
  };
  return cap_share(r_j) * v_i + cap_share(r_i) * v_j;
}

CapillaryBridge form_bridge(double r_i, double r_j, const LiquidProperties& liquid) {
  return law_bridge(bridge_volume(r_i, r_j, liquid), std::max(r_i, r_j), std::sqrt(r_i * r_j),
                    2.0 * r_i * r_j / (r_i + r_j), liquid);
}

double wall_bridge_volume(double r_i, const LiquidProperties& liquid) {
  return (liquid.bridge_volume == BridgeVolume::share ? liquid.bridge_share : 0.5) *
         liquid_volume(r_i, liquid);
}

CapillaryBridge form_wall_bridge(double r_i, const LiquidProperties& liquid) {
  return law_bridge(wall_bridge_volume(r_i, liquid), r_i, r_i, 2.0 * r_i, liquid);
}

double max_rupture_distance(double r_max, const LiquidProperties& liquid) {
  return form_bridge(r_max, r_max, liquid).rupture_distance;
}

}  // namespace grainbridge::dem
