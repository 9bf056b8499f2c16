#pragma once
// Capillary (liquid) bridge between two grains or a grain and a wall: the Soulie et al. (2006) or
// the Willett et al. (2000) force law with the paper's volume, birth and rupture rules
// (docs/wet-physics.md).
// Everything that depends on the bridge volume is computed once, when the bridge forms, and kept
// in CapillaryBridge; force() is the only part evaluated every step.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "dem/contact/bridge_constants.hpp"
#include "dem/contact/contact_models.hpp"

namespace grainbridge::dem {

using Vec3 = Eigen::Vector3d;

// How much liquid one bridge holds. share: bridge_share of each partner's liquid (the paper's
// rule). geometric: LIGGGHTS' easo split, each grain giving the liquid on the cap its partner
// subtends, 1/2 (1 - sqrt(1 - (r_j / (r_i + r_j))^2)) V_liq_i (0.0670 for equal spheres; a wall,
// r_j -> infinity, takes half the grain's liquid).
enum class BridgeVolume { share, geometric };

// The least liquid a wet scene may give its grains (volume_fraction while surface_tension > 0). A
// film of thickness h on a grain of radius r is a volume fraction of 3 h / r: 1e-9 is less than one
// molecular layer of water (0.3 nm) even on the largest plausible grain (d = 1 m), so there is no
// bridge to speak of below it. Near the floor of doubles V_b rounds to 0 or R / V_b overflows, and
// the laws' constants are not finite (Willett's sqrt(R / V_b), Soulie's log V_b); at this fraction
// they are, and Soulie's c stays positive, for every plausible radius and bridge_share.
inline constexpr double min_volume_fraction = 1e-9;
// The least share of a grain's liquid a bridge may take (bridge_share): the constants stay finite
// down to it at min_volume_fraction, and a subnormal share (1e-320) left V_b = 0 as above.
inline constexpr double min_bridge_share = 1e-6;

struct LiquidProperties {
  double surface_tension = 0;     // N/m
  double contact_angle = 0;       // rad
  double volume_fraction = 0.02;  // liquid volume / grain volume
  double bridge_share = 0.05;     // share of each partner's liquid held by one bridge
  BridgeVolume bridge_volume = BridgeVolume::share;
  double film_thickness_ratio = 0.007;        // film thickness / radius
  double viscosity = 0;                       // Pa s; 0: no lubrication force
  double min_separation_ratio = 1e-3;         // s_min / R* of the lubrication force
  CohesionModel law = CohesionModel::soulie;  // [contact] cohesion: soulie or willett
};

// Attractive magnitude (N) of a bridge at `gap`. The gap is clamped at 0: an overlapping pair feels
// the contact value.
template <CohesionModel Law>
double capillary_force(const CapillaryBridge& b, double gap) {
  const double s = std::max(gap, 0.0);
  if constexpr (Law == CohesionModel::willett) {
    const double scaled = b.gap_scale * s;
    return b.prefactor / (1.0 + (1.05 + 2.5 * scaled) * scaled);
  } else {
    return b.prefactor * (b.c + b.exp_b * std::exp(b.gap_scale * s));
  }
}

inline double capillary_force(const CapillaryBridge& b, CohesionModel law, double gap) {
  return law == CohesionModel::willett ? capillary_force<CohesionModel::willett>(b, gap)
                                       : capillary_force<CohesionModel::soulie>(b, gap);
}

// Work needed to pull the pair from `gap` to rupture (J): the integral of capillary_force from gap
// to D_rupt. While overlapping the force is constant, so the overlap adds the contact force times
// the overlap; this keeps -capillary_energy a potential of the force over the whole life of the bridge.
double capillary_energy(const CapillaryBridge& b, CohesionModel law, double gap);

// V_b by the bridge_volume rule (share: share (V_liq_i + V_liq_j)) and the constants of the
// liquid's law (Soulie: R_2 = the larger radius; Willett: R = 2 r_i r_j / (r_i + r_j)).
double bridge_volume(double r_i, double r_j, const LiquidProperties& liquid);
CapillaryBridge form_bridge(double r_i, double r_j, const LiquidProperties& liquid);
// Wall variant: the wall holds no liquid; V_b = share V_liq_i, or V_liq_i / 2 by the geometric rule.
// Soulie takes r_j := r_i; Willett takes the sphere-plane R = 2 r_i, as MercuryDPM does.
double wall_bridge_volume(double r_i, const LiquidProperties& liquid);
CapillaryBridge form_wall_bridge(double r_i, const LiquidProperties& liquid);

// Gap at or below which a bridge forms: h_i + h_j = film_thickness_ratio (r_i + r_j). Inline: the
// pair loop asks it of every wet pair at every step.
inline double birth_distance(double r_i, double r_j, const LiquidProperties& liquid) {
  return liquid.film_thickness_ratio * (r_i + r_j);
}
// A dry wall has no film: only the grain's h_i.
inline double wall_birth_distance(double r_i, const LiquidProperties& liquid) {
  return liquid.film_thickness_ratio * r_i;
}
// Largest D_rupt among pairs whose radii are at most r_max (the pair r_max, r_max); the neighbour
// cut-off must reach 2 r_max + this (section 11).
double max_rupture_distance(double r_max, const LiquidProperties& liquid);

enum class BridgeEvent { none, formed, ruptured };

// The hysteresis rule of section 6.2 for one step: the new state given the old one and the gap
// (an overlap is a negative gap).
inline bool bridge_present_after(bool present, double gap, double birth, double rupture) {
  return present ? gap <= rupture : gap <= birth;
}

// One step of a pair's bridge at `gap`: the rule above, except that a bridge forms only within
// the rupture distance of the constants form() gives it. With little liquid (volume_fraction below
// about 6e-6 at the default film) the films meet before the bridge could span the gap; such a
// bridge would pull from beyond its own rupture and reach past the neighbour list's cut-off.
// Returns whether a bridge formed; `bridged` and, if one formed, `bridge` are updated.
template <class Form>
inline bool step_bridge(bool& bridged, CapillaryBridge& bridge, double gap, double birth, Form&& form) {
  const bool present = bridge_present_after(bridged, gap, birth, bridge.rupture_distance);
  if (bridged || !present) {
    bridged = present;
    return false;
  }
  const CapillaryBridge formed = form();
  if (gap > formed.rupture_distance) return false;
  bridge = formed;
  bridged = true;
  return true;
}

inline BridgeEvent bridge_event(bool present_before, bool present_after) {
  if (present_before == present_after) return BridgeEvent::none;
  return present_after ? BridgeEvent::formed : BridgeEvent::ruptured;
}

}  // namespace grainbridge::dem
